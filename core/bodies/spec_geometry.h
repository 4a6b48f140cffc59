// Geometry of beam and plate specs that the formulations' factories share: section
// properties and the reference frame.
#pragma once

#include "bodies/formulation.h"
#include "model/spec.h"

namespace flexmbd {

inline Vec3 specVec(const spec::Vec3& a) { return Vec3(a[0], a[1], a[2]); }

// Area (m^2) and second moments of area (m^4: Iy about the width direction, Iz about up) of a
// beam section.
void sectionProperties(const spec::Section& s, double& A, double& Iy, double& Iz);

// Torsion constant (m^4) of the section (rectangle: Roark's approximation).
double torsionConstant(const spec::Section& s);

// Reference frame of a beam (x along the axis, z along `up`) or plate (x along u, z normal).
Mat3 referenceFrame(const spec::Body& body);

// World point x in the axes of a frame at r with Euler parameters p (w, x, y, z).
inline Vec3 toBodyAxes(const Vec3& x, const Vec3& r, const Eigen::Vector4d& p) {
  const Eigen::Quaterniond q(p[0], p[1], p[2], p[3]);
  return q.normalized().conjugate() * (x - r);
}

}  // namespace flexmbd
