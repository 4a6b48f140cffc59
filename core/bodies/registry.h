// The one list of body formulations: spec body -> Body.
#pragma once

#include <memory>
#include <vector>

#include "bodies/formulation.h"
#include "model/spec.h"

namespace flexmbd {

// Builds the body, or returns nullptr after adding issues (with paths) to `errors`.
std::unique_ptr<Body> makeBody(const spec::Body& body, std::vector<spec::Issue>& errors);

// Reference frame of a beam (x along the axis, z along `up`) or plate (x along u, z normal).
Mat3 referenceFrame(const spec::Body& body);

}  // namespace flexmbd
