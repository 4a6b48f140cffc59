// Joint registry: builds a Constraint's rows for each joint type of the model format.
#pragma once

#include <memory>

#include "constraints/constraint.h"
#include "model/spec.h"

namespace flexmbd {

// World frame of a joint at t = 0 for `type` and `axis` (z along the joint axis). For a fixed
// joint on a cable, `tangent` is the cable's tangent at the point: the frame's x follows it.
Mat3 jointFrame(const spec::Joint& joint, const Vec3* tangent = nullptr);

// Builds the joint between markers already added on a and b (frames = jointFrame()).
// c0 is the dot2 offset measured at t = 0 (motion along an axis). Throws
// std::invalid_argument (bad expression, or a joint needing frame axes a body lacks).
std::unique_ptr<Constraint> makeJoint(const spec::Joint& joint, Body* a, int marker_a, Body* b,
                                      int marker_b, double c0);

}  // namespace flexmbd
