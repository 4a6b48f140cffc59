// Trade-off plans from JSON: one table of the plan's keys, read with the model's ObjectReader.
#include "io/tradeoff_plan_io.h"

#include <stdexcept>

#include "bodies/registry.h"
#include "io/model_io_tables.h"

namespace flexmbd::io {

namespace detail {

namespace {

// The formulation object sorted by key, as a JSON value.
using SortedJson = nlohmann::json;

std::string itemPath(const std::string& key, std::size_t i) { return indexPath(key, i); }

SortedJson shorthandObject(const std::string& text) {
  if (!text.empty() && text.front() == '{') {
    const SortedJson j = SortedJson::parse(text, nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("type") || !j["type"].is_string())
      throw std::invalid_argument("'" + text + "' is not a formulation object with a \"type\"");
    return j;
  }
  // "modal:4": the formulation's count key from its descriptor (bodies/registry.h).
  const FormulationShorthand sh = parseFormulationShorthand(text);
  SortedJson f{{"type", sh.formulation->name}};
  if (sh.counts.size() == 1) f[sh.formulation->count.key] = sh.counts[0];
  if (sh.counts.size() == 2) f[sh.formulation->count.key] = {sh.counts[0], sh.counts[1]};
  return f;
}

// "rigid", "modal:4", "ancf-beam:8", "ancf-plate:4x4".
std::string label(const SortedJson& f) {
  const std::string type = f.value("type", "?");
  const FormulationDescriptor* d = findFormulation(type);
  if (!d || d->count.key.empty() || !f.contains(d->count.key)) return type;
  const SortedJson& e = f[d->count.key];
  if (e.is_array() && e.size() == 2) return type + ":" + e[0].dump() + "x" + e[1].dump();
  return type + ":" + e.dump();
}

// Fields of the plan, each reading its key with the messages the plan's docs give.
using Plan = TradeoffPlan;
using Read = std::function<void(ObjectReader&, Plan&)>;

Field<Plan> field(const std::string& key, const std::string& type, Read read) {
  return {FieldInfo{key, type, false, "", "", ""}, std::move(read)};
}

Field<Plan> numbers(const std::string& key, std::vector<double> Plan::*member) {
  return field(key, "array of numbers", [=](ObjectReader& r, Plan& p) {
    const Json* v = r.take(key, kOptional);
    if (!v) return;
    if (!v->is_array()) return r.error(key, "must be an array of numbers > 0");
    for (std::size_t i = 0; i < v->size(); ++i) {
      const Json& e = (*v)[i];
      if (!e.is_number() || !(e.get<double>() > 0))
        r.issues().push_back({itemPath(key, i), "must be a number > 0"});
      else
        (p.*member).push_back(e.get<double>());
    }
  });
}

Field<Plan> strings(const std::string& key, std::vector<std::string> Plan::*member) {
  return field(key, "array of strings", [=](ObjectReader& r, Plan& p) {
    const Json* v = r.take(key, kOptional);
    if (!v) return;
    if (!v->is_array()) return r.error(key, "must be an array of strings");
    for (std::size_t i = 0; i < v->size(); ++i) {
      if (!(*v)[i].is_string() || isOverflow((*v)[i]))
        r.issues().push_back({itemPath(key, i), "must be a string"});
      else
        (p.*member).push_back((*v)[i].get<std::string>());
    }
  });
}

Field<Plan> tolerance() {
  return field("tolerance", "number", [](ObjectReader& r, Plan& p) {
    const Json* v = r.take("tolerance", kOptional);
    if (!v) return;
    if (!v->is_number() || !(v->get<double>() > 0))
      r.error("tolerance", "must be a number > 0 (relative error)");
    else
      p.tolerance = v->get<double>();
  });
}

Field<Plan> repeat() {
  return field("repeat", "integer", [](ObjectReader& r, Plan& p) {
    const Json* v = r.take("repeat", kOptional);
    if (!v) return;
    if (!v->is_number_integer() || v->get<int>() < 1 || v->get<int>() > 20)
      r.error("repeat", "must be an integer from 1 to 20");
    else
      p.repeat = v->get<int>();
  });
}

Field<Plan> formulations() {
  return field("formulations", "object", [](ObjectReader& r, Plan& p) {
    const Json* f = r.take("formulations", kOptional);
    if (!f) return;
    if (!f->is_object()) return r.error("formulations", "must be an object: body -> [formulations]");
    for (const auto& [body, list] : f->items()) {
      const std::string path = joinPath("formulations", body);
      if (!list.is_array() || list.empty()) {
        r.issues().push_back({path, "must be a non-empty array"});
        continue;
      }
      std::vector<FormulationChoice> choices;
      for (std::size_t i = 0; i < list.size(); ++i) {
        const Json& v = list[i];
        try {
          choices.push_back(formulationChoice(v.is_string() ? v.get<std::string>() : v.dump()));
        } catch (const std::invalid_argument& e) {
          r.issues().push_back({itemPath(path, i), e.what()});
        }
      }
      p.formulations.emplace_back(body, std::move(choices));
    }
  });
}

// One key of "reference"; false when the value has the wrong type.
bool referenceKey(const std::string& key, const Json& v, Plan& p) {
  const bool text = v.is_string() && !isOverflow(v);
  const bool positive = v.is_number() && v.get<double>() > 0;
  if (key == "csv" && text) p.reference_csv = v.get<std::string>();
  else if (key == "integrator" && text) p.reference_integrator = v.get<std::string>();
  else if (key == "step" && positive) p.reference_step = v.get<double>();
  else if (key == "rtol" && positive) p.reference_rtol = v.get<double>();
  else return false;
  return true;
}

Field<Plan> reference() {
  return field("reference", "object", [](ObjectReader& r, Plan& p) {
    const Json* ref = r.take("reference", kOptional);
    if (!ref) return;
    if (!ref->is_object()) return r.error("reference", "must be an object");
    for (const auto& [key, v] : ref->items()) {
      const std::string path = joinPath("reference", key);
      if (referenceKey(key, v, p)) continue;
      if (key == "csv" || key == "integrator")
        r.issues().push_back({path, "must be a string"});
      else if (key == "step" || key == "rtol")
        r.issues().push_back({path, "must be a number > 0"});
      else
        r.issues().push_back({path, "unknown key (csv, integrator, step, rtol)"});
    }
  });
}

Field<Plan> sets() {
  return field("set", "object", [](ObjectReader& r, Plan& p) {
    const Json* s = r.take("set", kOptional);
    if (!s) return;
    if (!s->is_object()) return r.error("set", "must be an object: path -> value");
    for (const auto& [path, value] : s->items()) p.sets.emplace_back(path, value.dump());
  });
}

// The model a REST request names: read by the caller.
Field<Plan> model() {
  return field("model", "string or object", [](ObjectReader& r, Plan&) { r.take("model", kOptional); });
}

const Table<Plan>& planTable() {
  static const Table<Plan> table{
      model(),
      strings("integrators", &Plan::integrators),
      numbers("steps", &Plan::steps),
      numbers("rtols", &Plan::rtols),
      strings("sensors", &Plan::sensors),
      tolerance(),
      repeat(),
      formulations(),
      reference(),
      sets(),
  };
  return table;
}

}  // namespace

}  // namespace detail

FormulationChoice formulationChoice(const std::string& text) {
  const detail::SortedJson j = detail::shorthandObject(text);
  FormulationChoice c;
  c.type = j["type"].get<std::string>();
  c.label = detail::label(j);
  c.object = j.dump();
  for (const auto& [key, value] : j.items()) c.keys.emplace_back(key, value.dump());
  return c;
}

bool readTradeoffPlan(const std::string& text, TradeoffPlan& plan,
                      std::vector<spec::Issue>& issues) {
  using namespace detail;
  const std::size_t before = issues.size();
  Json doc;
  if (!parseDocument(text, doc, issues)) return false;
  if (!doc.is_object()) {
    issues.push_back({"", "the plan must be an object"});
    return false;
  }
  ObjectReader r(doc, "", issues);
  // Unknown keys first, in file order; finish() then finds none left.
  const Table<TradeoffPlan>& table = planTable();
  for (const auto& item : doc.items()) {
    bool known = false;
    for (const auto& f : table) known = known || f.info.key == item.key();
    if (known) continue;
    r.error(item.key(), "unknown key");
    r.take(item.key(), kOptional);
  }
  for (const auto& f : table) f.read(r, plan);
  r.finish();
  return issues.size() == before;
}

}  // namespace flexmbd::io
