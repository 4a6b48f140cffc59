// Compiles a spec (model/spec.h) once into the frozen system of equations: bodies with their
// coordinate offsets and markers, joints, force elements, the sparse pattern.
#pragma once

#include <memory>
#include <vector>

#include "assembly/system.h"
#include "model/spec.h"

namespace flexmbd {

// Returns the system, or nullptr with every problem (and its path) added to `errors`.
std::unique_ptr<MultibodySystem> compileSystem(const spec::Model& model,
                                               std::vector<spec::Issue>& errors);

// World position at t = 0 of a point named in the model. When the point gives no location it
// is `coincident` if given (a joint's b: the point coinciding with a), else the body's
// reference point (rigid: CM; ground: origin). Frame R_W = `frame`.
MarkerSpec resolvePoint(const spec::Model& model, const spec::PointRef& p, const Mat3& frame,
                        const Vec3* coincident);

// Adds a marker for `p` on its body in `system` (frame: world axes at t = 0).
// Returns the marker id and sets `body`.
int addPointMarker(MultibodySystem& system, const spec::Model& model, const spec::PointRef& p,
                   Body*& body);

}  // namespace flexmbd
