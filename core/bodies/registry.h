// The one table of body formulations (bodies/descriptor.h): one line per formulation, looked up
// by name, iterated by io, the schema, the trade-off, the server's scene message and the tests.
// Adding a formulation: its folder with a descriptor, one line in registry.cpp, one test file.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "bodies/descriptor.h"
#include "bodies/spec_geometry.h"
#include "model/spec.h"

namespace flexmbd {

// Every formulation, in the order messages and the schema list them.
const std::vector<const FormulationDescriptor*>& formulations();
// The formulation named `name`, or nullptr.
const FormulationDescriptor* findFormulation(const std::string& name);
// The formulation of a spec body ("rigid" for a rigid body), or nullptr when its
// formulation.type names none or does not apply to its type.
const FormulationDescriptor* formulationOf(const spec::Body& b);
// The names of the formulations that apply to bodies of type `t`, in table order.
std::vector<std::string> formulationNames(spec::BodyType t);

// Builds the body, or returns nullptr after adding issues (with paths) to `errors`.
std::unique_ptr<Body> makeBody(const spec::Body& body, const BodyContext& context,
                               std::vector<spec::Issue>& errors);

// A formulation shorthand, as the trade-off's plans and --formulation write it: "rigid",
// "modal:4" (modes), "ancf-beam:8", "ancf-cable:8" (elements), "ancf-plate:4x2" (elements
// along u, v): the name and its count (none, 1 or 2 integers >= 1, as CountKey says).
struct FormulationShorthand {
  const FormulationDescriptor* formulation = nullptr;
  std::vector<int> counts;
};
// Reads a shorthand; throws std::invalid_argument saying what is wrong.
FormulationShorthand parseFormulationShorthand(const std::string& text);
// `base` switched to the shorthand's formulation: its other keys kept when it already has
// that type, defaults otherwise; the count key set.
spec::Formulation applyShorthand(const FormulationShorthand& s, const spec::Formulation& base);
// The shorthand of a formulation: "rigid", "modal:4", "ancf-plate:4x2"; its type alone when
// the table does not know it.
std::string formulationShorthand(const spec::Formulation& f);

}  // namespace flexmbd
