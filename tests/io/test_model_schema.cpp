// core/io/model_schema.cpp: the model format as JSON, checked against itself and against the
// parser it is generated from.
#include "io/model_schema.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "bodies/registry.h"
#include "io/model_io.h"
#include "io/model_io_test_util.h"

namespace flexmbd::io {
namespace {

using namespace flexmbd::io::testing;
// Ordered: kinds and fields are listed in the parser's order.
using json = nlohmann::ordered_json;
using Pointer = json::json_pointer;

json schema() { return json::parse(modelSchema()); }

// The fields of a definition without kinds, or of one kind (common fields first).
json fieldsOf(const json& s, const std::string& definition, const std::string& kind = "") {
  const json& def = s.at("definitions").at(definition);
  if (kind.empty()) return def.at("fields");
  json fields = def.at("common");
  for (const auto& f : def.at("kinds").at(kind).at("fields")) fields.push_back(f);
  return fields;
}

const json* findField(const json& fields, const std::string& key) {
  for (const auto& f : fields) {
    if (f.at("key") == key) return &f;
  }
  return nullptr;
}

std::vector<std::string> kindNames(const json& s, const std::string& definition) {
  std::vector<std::string> names;
  for (const auto& [name, kind] : s.at("definitions").at(definition).at("kinds").items()) {
    names.push_back(name);
  }
  return names;
}

// "one of a, b, c" -> {a, b, c}.
std::vector<std::string> choicesOf(const json& field) {
  const std::string prefix = "one of ";
  const std::string text = field.value("constraint", "");
  if (text.rfind(prefix, 0) != 0) return {};
  std::vector<std::string> choices(1);
  for (std::size_t i = prefix.size(); i < text.size(); ++i) {
    if (text.compare(i, 2, ", ") == 0) {
      choices.emplace_back();
      ++i;
    } else {
      choices.back() += text[i];
    }
  }
  return choices;
}

// Every field of every definition (and kind), with where it is.
std::vector<std::pair<std::string, json>> allFields(const json& s) {
  std::vector<std::pair<std::string, json>> result;
  for (const auto& [name, def] : s.at("definitions").items()) {
    auto add = [&](const json& fields, const std::string& where) {
      for (const auto& f : fields) result.emplace_back(where, f);
    };
    if (def.contains("fields")) add(def.at("fields"), name);
    if (def.contains("common")) add(def.at("common"), name);
    if (def.contains("kinds")) {
      for (const auto& [kind, k] : def.at("kinds").items()) add(k.at("fields"), name + "/" + kind);
    }
  }
  return result;
}

TEST(ModelSchema, IsJsonWithTheDocumentedLayout) {
  const std::string text = modelSchema();
  json s;
  ASSERT_NO_THROW(s = json::parse(text));
  EXPECT_EQ(text, modelSchema());
  EXPECT_EQ(s.at("format"), "flexmbd model");
  EXPECT_EQ(s.at("version"), 1);
  EXPECT_EQ(s.at("root"), "model");
  ASSERT_TRUE(s.at("definitions").is_object());
  for (const auto& [name, def] : s.at("definitions").items()) {
    // Either fields, or a discriminator with common fields and kinds.
    if (def.contains("fields")) {
      EXPECT_FALSE(def.contains("kinds")) << name;
    } else {
      EXPECT_TRUE(def.at("discriminator").is_string()) << name;
      EXPECT_TRUE(def.at("common").is_array()) << name;
      EXPECT_FALSE(def.at("kinds").empty()) << name;
    }
  }
  for (const auto& [where, f] : allFields(s)) {
    const std::string at = where + "." + f.value("key", "?");
    EXPECT_TRUE(f.at("key").is_string() && !f.at("key").get<std::string>().empty()) << at;
    EXPECT_TRUE(f.at("type").is_string()) << at;
    EXPECT_TRUE(f.at("required").is_boolean()) << at;
    // Empty members are left out; a required key has no default.
    for (const char* member : {"constraint", "object"}) {
      if (f.contains(member)) {
        EXPECT_NE(f.at(member), "") << at << " " << member;
      }
    }
    if (f.at("required") == true) {
      EXPECT_FALSE(f.contains("default")) << at;
    }
    for (const auto& [member, value] : f.items()) {
      static const std::set<std::string> known{"key",      "type",    "required",
                                               "constraint", "default", "object"};
      EXPECT_TRUE(known.count(member)) << at << " has " << member;
    }
  }
}

TEST(ModelSchema, EveryObjectReferenceResolvesAndEveryDefinitionIsReachable) {
  const json s = schema();
  const json& defs = s.at("definitions");
  ASSERT_TRUE(defs.contains(s.at("root").get<std::string>()));
  std::set<std::string> referenced{s.at("root").get<std::string>()};
  int references = 0;
  for (const auto& [where, f] : allFields(s)) {
    const std::string type = f.at("type");
    if (type == "object" || type == "array") {
      EXPECT_TRUE(f.contains("object")) << where << "." << f.at("key") << " names no definition";
    }
    if (!f.contains("object")) continue;
    ++references;
    const std::string name = f.at("object");
    EXPECT_TRUE(defs.contains(name)) << where << "." << f.at("key") << " refers to '" << name
                                     << "', which is not defined";
    referenced.insert(name);
  }
  EXPECT_GE(references, 10);
  for (const auto& [name, def] : defs.items()) {
    EXPECT_TRUE(referenced.count(name)) << "'" << name << "' is defined but never used";
  }
}

TEST(ModelSchema, KindsAreThoseOfTheParser) {
  const json s = schema();
  EXPECT_EQ(kindNames(s, "body"), (std::vector<std::string>{"rigid", "beam", "plate"}));
  EXPECT_EQ(s["definitions"]["body"]["discriminator"], "type");
  EXPECT_EQ(kindNames(s, "shape"), (std::vector<std::string>{"sphere", "box", "cylinder"}));
  EXPECT_EQ(kindNames(s, "joint"),
            (std::vector<std::string>{"spherical", "revolute", "prismatic", "cylindrical", "fixed",
                                      "motion", "universal", "planar", "distance", "screw",
                                      "inline", "inplane", "orientation", "parallel_axes",
                                      "perpendicular", "gear", "coupler"}));
  EXPECT_EQ(kindNames(s, "force"),
            (std::vector<std::string>{"point_force", "torque", "spring_damper",
                                      "rotational_spring_damper", "bushing", "contact"}));
  EXPECT_EQ(kindNames(s, "sensor").size(), 7u);
  // Sections: chosen by "shape"; "area" without "shape" is explicit.
  const json& section = s["definitions"]["section"];
  EXPECT_EQ(section["discriminator"], "shape");
  EXPECT_EQ(section["implicit_kind"], "explicit");
  EXPECT_EQ(section["implicit_when"], "area");
  EXPECT_FALSE(s["definitions"]["body"].contains("implicit_kind"));
}

TEST(ModelSchema, FormulationTypes) {
  const json s = schema();
  const json beam_fields = fieldsOf(s, "beam formulation");
  const json plate_fields = fieldsOf(s, "plate formulation");
  const json* beam = findField(beam_fields, "type");
  ASSERT_NE(beam, nullptr);
  EXPECT_TRUE(beam->at("required").get<bool>());
  const auto types = choicesOf(*beam);
  for (const char* type : {"rigid", "modal", "ancf-beam", "ancf-cable"}) {
    EXPECT_NE(std::find(types.begin(), types.end(), type), types.end()) << type;
  }
  const json* plate = findField(plate_fields, "type");
  ASSERT_NE(plate, nullptr);
  EXPECT_EQ(choicesOf(*plate), (std::vector<std::string>{"rigid", "modal", "ancf-plate"}));
  // Each body kind refers to its own formulation.
  const json beam_body = fieldsOf(s, "body", "beam");
  const json plate_body = fieldsOf(s, "body", "plate");
  ASSERT_NE(findField(beam_body, "formulation"), nullptr);
  ASSERT_NE(findField(plate_body, "formulation"), nullptr);
  EXPECT_EQ(findField(beam_body, "formulation")->at("object"), "beam formulation");
  EXPECT_EQ(findField(plate_body, "formulation")->at("object"), "plate formulation");
}

TEST(ModelSchema, FormulationsAreTheRegistrysAndTheirKeysAreTheFormulationDefinitions) {
  // Reference: the registry (core/bodies/registry.h), in its order; the keys each
  // formulation reads are the fields of its body type's formulation definition, and every
  // field there but "type" is read by one of them.
  const json s = schema();
  const json& list = s.at("formulations");
  ASSERT_EQ(list.size(), formulations().size());
  std::map<std::string, std::set<std::string>> read;  // body type -> keys read
  for (std::size_t i = 0; i < list.size(); ++i) {
    const FormulationDescriptor& f = *formulations()[i];
    const json& j = list[i];
    EXPECT_EQ(j.at("name"), f.name);
    EXPECT_EQ(j.at("drawing"), f.drawing);
    EXPECT_EQ(j.at("count_size"), f.count.size);
    if (f.count.key.empty()) {
      EXPECT_TRUE(j.at("count_key").is_null()) << f.name;
    } else {
      EXPECT_EQ(j.at("count_key"), f.count.key);
    }
    ASSERT_EQ(j.at("body_types").size(), f.uses.size()) << f.name;
    for (std::size_t k = 0; k < f.uses.size(); ++k) {
      const std::string type = bodyTypeName(f.uses[k].body_type);
      EXPECT_EQ(j.at("body_types")[k], type);
      EXPECT_EQ(j.at("keys").at(type), f.uses[k].keys);
      const json fields = fieldsOf(s, type + " formulation");
      const auto types = choicesOf(*findField(fields, "type"));
      EXPECT_NE(std::find(types.begin(), types.end(), f.name), types.end()) << f.name;
      for (const std::string& key : f.uses[k].keys) {
        EXPECT_NE(findField(fields, key), nullptr) << f.name << " reads " << key;
        read[type].insert(key);
      }
      if (!f.count.key.empty())
        EXPECT_TRUE(f.reads(f.uses[k].body_type, f.count.key)) << f.name;
    }
  }
  for (const std::string type : {"beam", "plate"})
    for (const auto& field : fieldsOf(s, type + " formulation"))
      if (field.at("key") != "type")
        EXPECT_TRUE(read[type].count(field.at("key"))) << type << " " << field.at("key");
}

TEST(ModelSchema, RequiredKeysAndDefaults) {
  const json s = schema();
  for (const char* list : {"body", "joint", "force", "sensor"}) {
    const json* name = findField(s["definitions"][list]["common"], "name");
    ASSERT_NE(name, nullptr) << list;
    EXPECT_TRUE(name->at("required").get<bool>()) << list;
    EXPECT_EQ(name->at("type"), "string") << list;
  }
  const json beam = fieldsOf(s, "body", "beam");
  const json rigid = fieldsOf(s, "body", "rigid");
  const json* from = findField(beam, "from");
  ASSERT_NE(from, nullptr);
  EXPECT_TRUE(from->at("required").get<bool>());
  const json* mass = findField(rigid, "mass");
  ASSERT_NE(mass, nullptr);
  EXPECT_FALSE(mass->at("required").get<bool>());
  EXPECT_FALSE(mass->contains("default"));  // left unset (or computed from the shape)
  EXPECT_EQ(mass->at("constraint"), "> 0");

  // Defaults are JSON values of the field's type.
  const json model = fieldsOf(s, "model");
  EXPECT_EQ(findField(model, "gravity")->at("default"), json::parse("[0, 0, -9.81]"));
  EXPECT_EQ(findField(model, "bodies")->at("default"), json::array());
  EXPECT_EQ(findField(model, "bodies")->at("object"), "body");
  const json solver = fieldsOf(s, "solver");
  EXPECT_EQ(findField(solver, "t_end")->at("default"), 1.0);
  EXPECT_EQ(findField(solver, "integrator")->at("default"), "generalized-alpha");
  EXPECT_EQ(findField(solver, "tolerance")->at("default"), 1e-8);
  EXPECT_EQ(findField(solver, "load_steps")->at("default"), 10);
  EXPECT_FALSE(findField(solver, "rtol")->contains("default"));
  const json beam_formulation = fieldsOf(s, "beam formulation");
  const json plate_formulation = fieldsOf(s, "plate formulation");
  EXPECT_EQ(findField(beam_formulation, "geometric_stiffening")->at("default"), false);
  EXPECT_EQ(findField(plate_formulation, "elements")->at("default"), json::parse("[2, 2]"));
}

// The pendulum of models/pendulum.json, cut down.
const char* kPendulum = R"({
  "bodies": [ { "name": "ball", "type": "rigid", "mass": 1, "inertia": [0.001, 0.001, 0.001],
                "position": [1, 0, 0] } ],
  "joints": [ { "name": "pivot", "type": "revolute", "axis": [0, 1, 0],
                "a": { "body": "ball", "point": [-1, 0, 0] }, "b": { "body": "ground" } } ],
  "solver": { "t_end": 5 }
})";

bool mentionsUnknown(const Issues& issues) {
  return std::any_of(issues.begin(), issues.end(), [](const spec::Issue& issue) {
    return issue.message.find("unknown key") != std::string::npos ||
           issue.message.find("not used by") != std::string::npos;
  });
}

TEST(ModelSchema, SolverKeysAreThoseTheParserAccepts) {
  const json s = schema();
  const json base = json::parse(kPendulum);
  ASSERT_TRUE(valid(base.dump()));
  const json fields = fieldsOf(s, "solver");

  // The keys docs/model-format.md documents, in the parser's order.
  std::vector<std::string> keys;
  for (const auto& f : fields) keys.push_back(f.at("key"));
  EXPECT_EQ(keys, (std::vector<std::string>{"analysis", "t_end", "integrator", "step", "rtol",
                                            "atol", "output_step", "load_steps", "alpha",
                                            "rho_infinity", "max_iterations", "tolerance", "linear_solver",
                                            "max_constraint_violation", "threads"}));

  // A key the schema does not list is unknown to the parser.
  json extra = base;
  extra["solver"]["not_a_solver_key"] = 1;
  EXPECT_TRUE(onlyIssue(extra.dump(), "solver.not_a_solver_key", "unknown key"));

  // Every key it lists is known; with its default value the model stays valid.
  int with_default = 0;
  json all = base;
  for (const auto& f : fields) {
    const std::string key = f.at("key");
    if (!f.contains("default")) continue;
    ++with_default;
    json one = base;
    one["solver"][key] = f.at("default");
    EXPECT_TRUE(valid(one.dump())) << "solver." << key << " = " << f.at("default");
    if (key != "t_end") all["solver"][key] = f.at("default");
  }
  EXPECT_GE(with_default, 10);
  EXPECT_TRUE(valid(all.dump()));
  // Keys without a default (rtol, atol, output_step) are known too.
  for (const auto& f : fields) {
    if (f.contains("default")) continue;
    json one = base;
    one["solver"][f.at("key").get<std::string>()] = 1e-3;
    EXPECT_FALSE(mentionsUnknown(parse(one.dump()))) << "solver." << f.at("key");
  }
}

// One of every kind of everything, valid. Beams lie along x so that the default up is usable.
const char* kEverything = R"json({
  "name": "everything",
  "bodies": [
    { "name": "ball", "type": "rigid", "mass": 1, "inertia": [1, 1, 1],
      "shape": { "type": "sphere", "radius": 0.1 } },
    { "name": "brick", "type": "rigid", "density": 1000,
      "shape": { "type": "box", "size": [0.1, 0.2, 0.3] } },
    { "name": "can", "type": "rigid", "density": 1000,
      "shape": { "type": "cylinder", "radius": 0.05, "length": 0.2 } },
    { "name": "beam", "type": "beam", "from": [0, 0, 0], "to": [1, 0, 0],
      "section": { "shape": "rectangle", "width": 0.1, "height": 0.01 },
      "material": { "density": 7800, "youngs_modulus": 2e11,
                    "damping": { "mass_proportional": 0.5 } },
      "formulation": { "type": "ancf-beam" } },
    { "name": "rod", "type": "beam", "from": [0, 1, 0], "to": [1, 1, 0],
      "section": { "shape": "circle", "diameter": 0.01 },
      "material": { "density": 7800, "youngs_modulus": 2e11 },
      "formulation": { "type": "modal" } },
    { "name": "cable", "type": "beam", "from": [0, 2, 0], "to": [1, 2, 0],
      "section": { "area": 1e-4, "Iy": 2e-9, "Iz": 3e-9, "J": 4e-9 },
      "material": { "density": 7800, "youngs_modulus": 2e11 },
      "formulation": { "type": "ancf-cable" } },
    { "name": "sheet", "type": "plate", "origin": [0, 0, 1], "u": [1, 0, 0], "v": [0, 1, 0],
      "thickness": 0.001, "material": { "density": 7800, "youngs_modulus": 2e11 },
      "formulation": { "type": "ancf-plate" } }
  ],
  "joints": [
    { "name": "j1", "type": "spherical", "a": { "body": "beam", "s": 0 }, "b": { "body": "ground" } },
    { "name": "j2", "type": "revolute", "a": { "body": "ball", "point": [0, 0, 1] },
      "b": { "body": "ground", "point": [0, 0, 1] } },
    { "name": "j3", "type": "prismatic", "a": { "body": "brick" }, "b": { "body": "ground" } },
    { "name": "j4", "type": "cylindrical", "a": { "body": "can" }, "b": { "body": "ground" } },
    { "name": "j5", "type": "fixed", "a": { "body": "sheet", "uv": [0, 0] },
      "b": { "body": "ground" } },
    { "name": "j6", "type": "motion", "dof": "x", "value": "0.1*sin(t)",
      "a": { "body": "rod", "s": 0 }, "b": { "body": "ground" } },
    { "name": "j7", "type": "universal", "axis_a": [1, 0, 0], "axis_b": [0, 1, 0],
      "a": { "body": "ball" }, "b": { "body": "brick" } },
    { "name": "j8", "type": "planar", "axis": [0, 0, 1], "a": { "body": "can" }, "b": { "body": "ground" } },
    { "name": "j9", "type": "distance", "length": 0.5, "a": { "body": "ball" },
      "b": { "body": "ground", "point": [0, 0, 2] } },
    { "name": "j10", "type": "screw", "axis": [0, 0, 1], "pitch": 0.01, "a": { "body": "can" },
      "b": { "body": "brick" } },
    { "name": "j11", "type": "inline", "axis": [1, 0, 0], "a": { "body": "ball" }, "b": { "body": "ground" } },
    { "name": "j12", "type": "inplane", "axis": [0, 1, 0], "a": { "body": "brick" }, "b": { "body": "ground" } },
    { "name": "j13", "type": "orientation", "a": { "body": "ball" }, "b": { "body": "can" } },
    { "name": "j14", "type": "parallel_axes", "axis": [0, 0, 1], "a": { "body": "ball" }, "b": { "body": "ground" } },
    { "name": "j15", "type": "perpendicular", "axis_a": [0, 0, 1], "axis_b": [1, 0, 0],
      "a": { "body": "brick" }, "b": { "body": "can" } },
    { "name": "j16", "type": "gear", "joints": ["j2", "j3"], "ratio": 2 },
    { "name": "j17", "type": "coupler", "joints": ["j2", "j3"], "coefficients": [1, -0.1] }
  ],
  "forces": [
    { "name": "push", "type": "point_force", "at": { "body": "cable", "s": 1 },
      "direction": [0, 0, 1], "value": 1 },
    { "name": "twist", "type": "torque", "at": { "body": "ball" }, "axis": [0, 0, 1],
      "value": "t" },
    { "name": "spring", "type": "spring_damper", "a": { "body": "ball" },
      "b": { "body": "ground", "point": [0, 0, 2] } },
    { "name": "coil", "type": "rotational_spring_damper", "a": { "body": "ball" },
      "b": { "body": "ground" }, "axis": [0, 0, 1], "stiffness": 2, "damping": 0.1, "free_angle": 0 },
    { "name": "mount", "type": "bushing", "a": { "body": "ball" }, "b": { "body": "ground" },
      "stiffness": [1, 1, 1, 1, 1, 1], "damping": [0, 0, 0, 0, 0, 0], "preload": [0, 0, 0, 0, 0, 0],
      "orientation": [1, 0, 0, 0] },
    { "name": "floor", "type": "contact", "a": { "body": "ball" }, "radius": 0.1,
      "b": { "body": "ground" }, "normal": [0, 0, 1], "stiffness": 1e5, "exponent": 1.5,
      "damping": 0, "friction": 0, "friction_velocity": 0.001 }
  ],
  "sensors": [
    { "name": "p", "type": "position", "at": { "body": "ball" } },
    { "name": "v", "type": "velocity", "at": { "body": "beam", "s": 0.5 } },
    { "name": "o", "type": "orientation", "body": "ball" },
    { "name": "q", "type": "modal_coordinates", "body": "rod" },
    { "name": "r", "type": "reaction", "joint": "j1" },
    { "name": "e", "type": "energy" },
    { "name": "c", "type": "constraint_violation" }
  ],
  "solver": { "t_end": 1 }
})json";

// Walks `doc` along the schema from the definition `name` at `at`: for each object met, every
// key it holds is listed, every key the schema lists for it is known to the parser (and valid
// at its default), and a key the schema does not list is unknown. Records each definition (and kind) met in `seen`.
class Walker {
 public:
  Walker(const json& s, const json& doc) : defs_(s.at("definitions")), doc_(doc) {}

  void visit(const std::string& name, const Pointer& at) {
    const json& def = defs_.at(name);
    const json& object = doc_.at(at);
    std::string label = name;
    json fields;
    if (def.contains("discriminator")) {
      const std::string key = def.at("discriminator");
      std::string kind;
      if (object.contains(key)) {
        kind = object.at(key);
      } else if (def.contains("implicit_kind") &&
                 object.contains(def.at("implicit_when").get<std::string>())) {
        kind = def.at("implicit_kind");
      }
      ASSERT_TRUE(def.at("kinds").contains(kind)) << at.to_string() << ": kind '" << kind << "'";
      fields = def.at("common");
      for (const auto& f : def.at("kinds").at(kind).at("fields")) fields.push_back(f);
      label += "/" + kind;
    } else {
      fields = def.at("fields");
    }
    seen.insert(label);
    // Every key of the sample (valid, so accepted by the parser) is listed, or discriminates.
    for (const auto& [key, value] : object.items()) {
      const bool discriminates = def.contains("discriminator") && def.at("discriminator") == key;
      EXPECT_TRUE(discriminates || findField(fields, key))
          << at.to_string() << ": '" << key << "' is accepted but not listed for " << label;
    }
    checkKeys(at, fields, label);
    for (const auto& f : fields) {
      const std::string key = f.at("key");
      if (!f.contains("object") || !object.contains(key)) continue;
      if (f.at("type") == "array") {
        for (std::size_t i = 0; i < object.at(key).size(); ++i) visit(f.at("object"), at / key / i);
      } else {
        visit(f.at("object"), at / key);
      }
    }
  }

  std::set<std::string> seen;
  int keys_checked = 0, defaults_checked = 0;

 private:
  void checkKeys(const Pointer& at, const json& fields, const std::string& label) {
    // A key the schema does not list for this object: "unknown key" at it.
    json extra = doc_;
    extra[at]["not_in_schema"] = 1;
    const Issues issues = parse(extra.dump());
    const bool unknown = std::any_of(issues.begin(), issues.end(), [](const spec::Issue& i) {
      const std::string tail = "not_in_schema";
      return i.message == "unknown key" && i.path.size() >= tail.size() &&
             i.path.compare(i.path.size() - tail.size(), tail.size(), tail) == 0;
    });
    EXPECT_TRUE(unknown) << label << " at " << at.to_string() << ":" << listIssues(issues);

    // Each key it lists: known to the parser (a key already there is, the model being valid).
    for (const auto& f : fields) {
      const std::string key = f.at("key");
      if (doc_.at(at).contains(key)) continue;
      json with = doc_;
      // Its default, else null (then a type error, but not an unknown key).
      with[at][key] = f.contains("default") ? f.at("default") : json();
      const Issues found = parse(with.dump());
      ++keys_checked;
      EXPECT_FALSE(mentionsUnknown(found)) << label << "." << key << ":" << listIssues(found);
      if (f.contains("default")) {
        ++defaults_checked;
        EXPECT_TRUE(found.empty()) << label << "." << key << " = " << f.at("default") << ":"
                                   << listIssues(found);
      }
    }
  }

  const json& defs_;
  const json& doc_;
};

TEST(ModelSchema, EveryListedKeyIsAcceptedByTheParser) {
  const json s = schema();
  const json doc = json::parse(kEverything);
  ASSERT_TRUE(valid(doc.dump()));
  Walker walker(s, doc);
  walker.visit(s.at("root"), Pointer());

  // The sample met every definition and every kind.
  std::set<std::string> all;
  for (const auto& [name, def] : s.at("definitions").items()) {
    if (!def.contains("kinds")) {
      all.insert(name);
      continue;
    }
    for (const auto& [kind, k] : def.at("kinds").items()) all.insert(name + "/" + kind);
  }
  EXPECT_EQ(walker.seen, all);
  EXPECT_GE(walker.keys_checked, 50);
  EXPECT_GE(walker.defaults_checked, 20);
}

}  // namespace
}  // namespace flexmbd::io
