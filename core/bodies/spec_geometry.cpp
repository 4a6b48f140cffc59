#include "bodies/spec_geometry.h"

#include <algorithm>
#include <cmath>

namespace flexmbd {

void sectionProperties(const spec::Section& s, double& A, double& Iy, double& Iz) {
  if (s.shape == "rectangle") {
    A = s.width * s.height;
    Iy = s.width * std::pow(s.height, 3) / 12;
    Iz = s.height * std::pow(s.width, 3) / 12;
  } else if (s.shape == "circle") {
    A = M_PI * s.diameter * s.diameter / 4;
    Iy = Iz = M_PI * std::pow(s.diameter, 4) / 64;
  } else {
    A = s.area;
    Iy = s.Iy;
    Iz = s.Iz;
  }
}

double torsionConstant(const spec::Section& s) {
  if (s.shape == "circle") return M_PI * std::pow(s.diameter, 4) / 32;
  if (s.shape != "rectangle") return s.J;
  const double a = std::max(s.width, s.height), b = std::min(s.width, s.height);
  return a * b * b * b * (1.0 / 3 - 0.21 * b / a * (1 - std::pow(b / a, 4) / 12));
}

Mat3 referenceFrame(const spec::Body& b) {
  Vec3 x, z;
  if (b.type == spec::BodyType::Beam) {
    x = (specVec(b.to) - specVec(b.from)).normalized();
    z = specVec(b.up);
  } else {
    x = specVec(b.u).normalized();
    z = specVec(b.u).cross(specVec(b.v));
  }
  z = (z - z.dot(x) * x).normalized();
  Mat3 R;
  R << x, z.cross(x), z;
  return R;
}

}  // namespace flexmbd
