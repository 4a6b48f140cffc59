// The rigid formulation: a rigid body, or a beam or plate moving as one (its CM and axes).
#pragma once

#include "bodies/descriptor.h"

namespace flexmbd {

const FormulationDescriptor& rigidFormulation();

// The drawing of a body with a frame (rigid or modal, q = [r (3), p (4), ...]): `kind`, the
// pose offsets and, on beams, `up` in body axes. r and p receive the frame at t = 0.
Drawing frameDrawing(const std::string& kind, const spec::Body& b, const Body& body, Vec3& r,
                     Eigen::Vector4d& p);

}  // namespace flexmbd
