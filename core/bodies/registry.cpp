#include "bodies/registry.h"

#include <stdexcept>

#include "bodies/ancf/ancf_descriptors.h"
#include "bodies/modal/modal_descriptor.h"
#include "bodies/rigid/rigid_descriptor.h"

namespace flexmbd {

const std::vector<const FormulationDescriptor*>& formulations() {
  static const std::vector<const FormulationDescriptor*> table{
      &rigidFormulation(),
      &modalFormulation(),
      &ancfBeamFormulation(),
      &ancfCableFormulation(),
      &ancfPlateFormulation(),
  };
  return table;
}

const FormulationDescriptor* findFormulation(const std::string& name) {
  for (const FormulationDescriptor* f : formulations())
    if (f->name == name) return f;
  return nullptr;
}

const FormulationDescriptor* formulationOf(const spec::Body& b) {
  if (b.type == spec::BodyType::Rigid) return &rigidFormulation();
  const FormulationDescriptor* f = findFormulation(b.formulation.type);
  return f && f->appliesTo(b.type) ? f : nullptr;
}

std::vector<std::string> formulationNames(spec::BodyType t) {
  std::vector<std::string> names;
  for (const FormulationDescriptor* f : formulations())
    if (f->appliesTo(t)) names.push_back(f->name);
  return names;
}

std::unique_ptr<Body> makeBody(const spec::Body& b, const BodyContext& context,
                               std::vector<spec::Issue>& errors) {
  if (const FormulationDescriptor* f = formulationOf(b)) return f->make(b, context, errors);
  const bool beam = b.type == spec::BodyType::Beam;
  std::string list;
  for (const std::string& name : formulationNames(b.type)) list += (list.empty() ? "" : ", ") + name;
  errors.push_back({b.path + ".formulation.type", "formulation '" + b.formulation.type +
                                                      "' is not available for a " +
                                                      (beam ? "beam (" : "plate (") + list + ")"});
  return nullptr;
}

namespace {

// "rigid, modal:N, ..., ancf-plate:NxM".
std::string shorthandForms() {
  std::string s;
  for (const FormulationDescriptor* f : formulations()) {
    s += (s.empty() ? "" : ", ") + f->name;
    if (f->count.size == 1) s += ":N";
    if (f->count.size == 2) s += ":NxM";
  }
  return s;
}

int countOf(const std::string& text, const std::string& s) {
  size_t used = 0;
  int v = 0;
  try {
    v = std::stoi(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != s.size() || v < 1)
    throw std::invalid_argument("'" + text + "': bad count '" + s + "'");
  return v;
}

}  // namespace

FormulationShorthand parseFormulationShorthand(const std::string& text) {
  const auto colon = text.find(':');
  const std::string name = text.substr(0, colon);
  FormulationShorthand s;
  s.formulation = findFormulation(name);
  if (!s.formulation)
    throw std::invalid_argument("unknown formulation '" + name + "' (" + shorthandForms() + ")");
  const int size = s.formulation->count.size;
  if (colon == std::string::npos) {
    if (size > 0)
      throw std::invalid_argument("'" + text + "' needs a count, e.g. " + name +
                                  (size == 2 ? ":4x4" : ":4"));
    return s;
  }
  if (size == 0) throw std::invalid_argument("'" + name + "' takes no count");
  const std::string n = text.substr(colon + 1);
  if (size == 1) {
    s.counts = {countOf(text, n)};
  } else {
    const auto x = n.find('x');
    if (x == std::string::npos)
      throw std::invalid_argument("'" + text + "': " + name + " needs NxM " +
                                  s.formulation->count.key);
    s.counts = {countOf(text, n.substr(0, x)), countOf(text, n.substr(x + 1))};
  }
  return s;
}

spec::Formulation applyShorthand(const FormulationShorthand& s, const spec::Formulation& base) {
  spec::Formulation f = base.type == s.formulation->name ? base : spec::Formulation{};
  f.type = s.formulation->name;
  const CountKey& c = s.formulation->count;
  if (c.size == 1) f.*c.one = s.counts.at(0);
  if (c.size == 2) f.*c.two = {s.counts.at(0), s.counts.at(1)};
  return f;
}

std::string formulationShorthand(const spec::Formulation& f) {
  const FormulationDescriptor* d = findFormulation(f.type);
  if (!d || d->count.size == 0) return f.type;
  if (d->count.size == 1) return f.type + ":" + std::to_string(f.*d->count.one);
  const auto& n = f.*d->count.two;
  return f.type + ":" + std::to_string(n[0]) + "x" + std::to_string(n[1]);
}

}  // namespace flexmbd
