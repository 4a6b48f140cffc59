#include "io/model_io.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "integrators/integrator.h"
#include "io/model_io_tables.h"
#include "io/model_json.h"

namespace flexmbd::io {

namespace detail {

const Table<spec::Model>& modelTable() {
  using spec::Model;
  static const Table<Model> table{
      text("name", &Model::name),
      text("description", &Model::description),
      vec3("gravity", &Model::gravity),
      list("bodies", &Model::bodies, bodyKinds, "body"),
      list("joints", &Model::joints, jointKinds, "joint"),
      list("forces", &Model::forces, forceKinds, "force"),
      list("sensors", &Model::sensors, sensorKinds, "sensor"),
      object("solver", &Model::solver, solverTable, "solver"),
  };
  return table;
}

const Table<spec::Solver>& solverTable() {
  using spec::Solver;
  static const Table<Solver> table{
      choice("analysis", &Solver::analysis, {"dynamic", "static"}),
      number("t_end", &Solver::t_end, positive()),
      choice("integrator", &Solver::integrator, registeredIntegrators()),
      number("step", &Solver::step, positive()),
      number("rtol", &Solver::rtol, positive()),
      number("atol", &Solver::atol, positive()),
      number("output_step", &Solver::output_step, positive()),
      integer("load_steps", &Solver::load_steps, atLeast(1)),
      // Extensions (docs/model-format.md).
      number("alpha", &Solver::alpha, Limits{-1.0 / 3.0, 0.0, false, false, "in [-1/3, 0]"}),
      number("rho_infinity", &Solver::rho_infinity, fraction()),
      integer("max_iterations", &Solver::max_iterations, atLeast(1)),
      number("tolerance", &Solver::tolerance, positive()),
      choice("linear_solver", &Solver::linear_solver, {"auto", "klu", "umfpack"}),
      number("max_constraint_violation", &Solver::max_constraint_violation, positive()),
      integer("threads", &Solver::threads, atLeast(0)),
  };
  return table;
}

namespace {

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts(1);
  for (char c : text) {
    if (c == separator)
      parts.emplace_back();
    else
      parts.back() += c;
  }
  return parts;
}

// The element of an object (by key) or of an array (by item name, else by index) named by
// `segment`; nullptr when there is none.
Json* child(Json& node, const std::string& segment) {
  if (node.is_object()) {
    const auto it = node.find(segment);
    return it == node.end() ? nullptr : &*it;
  }
  if (!node.is_array()) return nullptr;
  for (auto& item : node) {
    if (item.is_object() && item.contains("name") && item["name"] == segment) return &item;
  }
  const bool digits =
      !segment.empty() && segment.find_first_not_of("0123456789") == std::string::npos;
  if (!digits || segment.size() > 9) return nullptr;
  const std::size_t index = std::stoul(segment);
  return index < node.size() ? &node[index] : nullptr;
}

// An override's value: JSON when it parses as JSON, else the text as a string.
Json overrideValue(const std::string& text) {
  Json value;
  Issues problems;
  if (parseDocument(text, value, problems) && problems.empty()) return value;
  return Json(text);
}

// Applies one override to `doc`; the path must name an existing element, or a new key of an
// existing object. A missing top-level "solver" object (all defaults) is created.
void applyOverride(Json& doc, const std::string& path, const std::string& value, Issues& issues) {
  const auto segments = split(path, '.');
  Json* node = &doc;
  std::string walked;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const std::string& segment = segments[i];
    const bool last = i + 1 == segments.size();
    Json* next = segment.empty() ? nullptr : child(*node, segment);
    if (!next && !segment.empty() && node->is_object() &&
        (last || (i == 0 && segment == "solver"))) {
      next = &((*node)[segment] = last ? Json() : Json::object());
    }
    if (!next) {
      issues.push_back({path, "names nothing in the model (no '" + segment + "' in " +
                                  (walked.empty() ? std::string("the model") : walked) + ")"});
      return;
    }
    walked = detail::joinPath(walked, segment);
    node = next;
  }
  *node = overrideValue(value);
}

}  // namespace

void applyOverrides(Json& doc, const std::vector<std::pair<std::string, std::string>>& sets,
                    Issues& issues) {
  for (const auto& [path, value] : sets) applyOverride(doc, path, value, issues);
}

Issues readModel(const Json& doc, spec::Model& out) {
  out = spec::Model{};
  Issues issues;
  try {
    if (!doc.is_object()) {
      issues.push_back({"", "the model must be a JSON object"});
      return issues;
    }
    readObject(doc, "", modelTable(), out, issues);
    checkReferences(doc, out, issues);
  } catch (const std::exception& e) {
    issues.push_back({"", std::string("internal error while reading the model: ") + e.what()});
  }
  return issues;
}

}  // namespace detail

namespace {

// Hands the modes read for `from`'s bodies to the bodies of `to` that name the same file.
void keepModesData(const spec::Model& from, spec::Model& to) {
  for (spec::Body& b : to.bodies) {
    for (const spec::Body& old : from.bodies) {
      if (old.name == b.name && old.formulation.modes_file == b.formulation.modes_file &&
          old.formulation.type == b.formulation.type)
        b.formulation.modes_data = old.formulation.modes_data;
    }
  }
}

}  // namespace

std::vector<spec::Issue> parseModel(const std::string& text, spec::Model& out) {
  out = spec::Model{};
  detail::Issues issues;
  detail::Json doc;
  if (!detail::parseDocument(text, doc, issues)) return issues;
  detail::Issues found = detail::readModel(doc, out);
  issues.insert(issues.end(), found.begin(), found.end());
  return issues;
}

std::vector<spec::Issue> applyOverrides(spec::Model& model, const Overrides& sets) {
  using namespace detail;
  Issues issues;
  try {
    Json doc = modelJson(model);
    applyOverrides(doc, sets, issues);
    if (!issues.empty()) return issues;
    spec::Model changed;
    issues = readModel(doc, changed);
    if (!issues.empty()) return issues;
    keepModesData(model, changed);
    model = std::move(changed);
  } catch (const std::exception& e) {
    issues.push_back({"", std::string("internal error while applying overrides: ") + e.what()});
  }
  return issues;
}

std::vector<spec::Issue> applyOverrides(std::string& text, const Overrides& sets) {
  using namespace detail;
  Issues issues;
  try {
    Json doc;
    if (!parseDocument(text, doc, issues) || !issues.empty()) return issues;
    if (!doc.is_object()) {
      issues.push_back({"", "the model must be a JSON object"});
      return issues;
    }
    applyOverrides(doc, sets, issues);
    if (issues.empty()) text = doc.dump(2);
  } catch (const std::exception& e) {
    issues.push_back({"", std::string("internal error while applying overrides: ") + e.what()});
  }
  return issues;
}

std::string readFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw std::runtime_error("cannot read '" + path + "': it is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open '" + path + "': " + std::strerror(errno));
  std::ostringstream content;
  content << in.rdbuf();
  if (in.bad()) throw std::runtime_error("cannot read '" + path + "': " + std::strerror(errno));
  return content.str();
}

}  // namespace flexmbd::io
