// The model format as JSON (model_schema.h), built from the parser's definition tables.
#include "io/model_schema.h"

#include "bodies/registry.h"
#include "io/model_io_tables.h"

namespace flexmbd::io {

namespace {

using detail::FieldInfo;
using detail::Json;

// An absent key's default as a JSON value: the text for strings, else the text read as JSON
// ("[0, 0, -9.81]", "1e-08", "true"); the text itself if it does not parse.
Json defaultValue(const FieldInfo& info) {
  if (info.type == "string") return Json(info.default_text);
  Json value = Json::parse(info.default_text, nullptr, false);
  return value.is_discarded() ? Json(info.default_text) : value;
}

Json field(const FieldInfo& info) {
  Json j = Json::object();
  j["key"] = info.key;
  j["type"] = info.type;
  j["required"] = info.required;
  if (!info.constraint.empty()) j["constraint"] = info.constraint;
  if (!info.default_text.empty()) j["default"] = defaultValue(info);
  if (!info.object.empty()) j["object"] = info.object;
  return j;
}

template <class T>
Json fields(const detail::Table<T>& table) {
  Json list = Json::array();
  for (const auto& f : table) list.push_back(field(f.info));
  return list;
}

template <class T>
Json definition(const detail::Table<T>& table) {
  Json j = Json::object();
  j["fields"] = fields(table);
  return j;
}

template <class T>
Json definition(const detail::Kinds<T>& def) {
  Json j = Json::object();
  j["discriminator"] = def.key;
  j["common"] = fields(def.common);
  Json kinds = Json::object();
  for (const auto& kind : def.kinds) {
    Json k = Json::object();
    k["fields"] = fields(kind.fields);
    kinds[kind.name] = std::move(k);
  }
  j["kinds"] = std::move(kinds);
  if (!def.implicit_kind.empty()) {
    j["implicit_kind"] = def.implicit_kind;
    j["implicit_when"] = def.implicit_when;
  }
  return j;
}

// The formulations of beams and plates (bodies/registry.h).
Json formulationList() {
  Json list = Json::array();
  for (const FormulationDescriptor* f : formulations()) {
    Json j = Json::object();
    j["name"] = f->name;
    Json types = Json::array(), keys = Json::object();
    for (const FormulationUse& u : f->uses) {
      types.push_back(bodyTypeName(u.body_type));
      keys[bodyTypeName(u.body_type)] = u.keys;
    }
    j["body_types"] = std::move(types);
    j["count_key"] = f->count.key.empty() ? Json(nullptr) : Json(f->count.key);
    j["count_size"] = f->count.size;
    j["keys"] = std::move(keys);
    j["drawing"] = f->drawing;
    list.push_back(std::move(j));
  }
  return list;
}

Json build() {
  using namespace detail;
  // Named as the tables' FieldInfo::object refers to them.
  Json defs = Json::object();
  defs["model"] = definition(modelTable());
  defs["solver"] = definition(solverTable());
  defs["body"] = definition(bodyKinds());
  defs["shape"] = definition(shapeKinds());
  defs["section"] = definition(sectionKinds());
  defs["material"] = definition(materialTable());
  defs["damping"] = definition(dampingTable());
  defs["beam formulation"] = definition(beamFormulationTable());
  defs["plate formulation"] = definition(plateFormulationTable());
  defs["point"] = definition(pointTable());
  defs["joint"] = definition(jointKinds());
  defs["force"] = definition(forceKinds());
  defs["sensor"] = definition(sensorKinds());

  Json schema = Json::object();
  schema["format"] = "flexmbd model";
  schema["version"] = 1;
  schema["root"] = "model";
  schema["definitions"] = std::move(defs);
  schema["formulations"] = formulationList();
  return schema;
}

}  // namespace

std::string modelSchema() {
  static const std::string text = build().dump(2);
  return text;
}

}  // namespace flexmbd::io
