#include "bodies/ancf/ancf_cable.h"

#include <cmath>
#include <stdexcept>

#include "bodies/ancf/hermite.h"
#include "math/gauss_legendre.h"
#include "math/euler.h"

namespace flexmbd {

// Constant mass and gravity integrals by 4-point Gauss (exact: degree 6 and 3).
ElementAssembly<CableElement, 4> AncfCable::assemble(const CableData& d) {
  const double L = (d.to - d.from).norm() / d.elements;
  double x[4], w[4];
  gauss::onUnit(4, x, w);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  Eigen::Vector4d gravity = Eigen::Vector4d::Zero();
  for (int g = 0; g < 4; ++g) {
    double s[4];
    hermite::values(x[g], L, s);
    const Eigen::Map<Eigen::Vector4d> sv(s);
    m += (d.rhoA * L * w[g]) * sv * sv.transpose();
    gravity += (d.rhoA * L * w[g]) * sv;
  }
  std::vector<std::vector<int>> coords;
  for (int e = 0; e < d.elements; ++e) {
    coords.push_back(allCoordinates(12));
    for (int& i : coords.back()) i += 6 * e;
  }
  return {CableElement(L, d.EA, d.EI), coords, m, gravity, d.alpha, d.beta};
}

AncfCable::AncfCable(std::string name, const CableData& d)
    : ElementBody(std::move(name), assemble(d)), d_(d), ne_(d.elements),
      L_((d.to - d.from).norm() / d.elements) {}

void AncfCable::initialState(RefVec q, RefVec v) const {
  const Vec3 axis = d_.to - d_.from, t = axis.normalized();
  const Vec3 mid = 0.5 * (d_.from + d_.to);
  for (int k = 0; k <= ne_; ++k) {
    const Vec3 r = d_.from + axis * (static_cast<double>(k) / ne_);
    q.segment<3>(6 * k) = r;
    q.segment<3>(6 * k + 3) = t;
    v.segment<3>(6 * k) = d_.v0 + d_.omega0.cross(r - mid);
    v.segment<3>(6 * k + 3) = d_.omega0.cross(t);
  }
}

int AncfCable::addMarker(const MarkerSpec& m) {
  if (m.s < 0 || m.s > 1) throw std::invalid_argument("a point on a cable needs s in [0, 1]");
  const double x = m.s * ne_;
  const int e = std::min(static_cast<int>(std::floor(x)), ne_ - 1);
  markers_.push_back({e, x - e});
  return static_cast<int>(markers_.size()) - 1;
}

const std::vector<int>& AncfCable::markerCoordinates(int marker) const {
  return elements_.coordinates()[markers_[marker].element];
}

void AncfCable::kinematics(Quantity what, int marker, const CRefVec& q, const CRefVec&, Vec3& x,
                           RefMat J, RefMat Jv) const {
  const Marker& mk = markers_[marker];
  double s[4];
  if (what == Quantity::Position)
    hermite::values(mk.xi, L_, s);
  else if (what == Quantity::AxisX)
    hermite::firstDerivatives(mk.xi, L_, s);
  else
    throw std::logic_error("an ANCF cable has no cross-section axes");
  linearKinematics(s, element(q, mk.element), x, J, Jv);
}

Vec3 AncfCable::tangentAt(int marker, const CRefVec& q, double s[4]) const {
  const Marker& mk = markers_[marker];
  hermite::firstDerivatives(mk.xi, L_, s);
  const Vec12 e = element(q, mk.element);
  Vec3 a = Vec3::Zero();
  for (int i = 0; i < 4; ++i) a += s[i] * e.segment<3>(3 * i);
  return a;
}

// The tangent a = r_x turns at omega = a x a_dot / |a|^2 (its component along a is not
// defined for a cable and taken as zero): Jw = skew(a) / |a|^2 dS/dx.
void AncfCable::angularJacobian(int marker, const CRefVec& q, RefMat Jw) const {
  double s[4];
  const Vec3 a = tangentAt(marker, q, s);
  const Mat3 W = euler::skew(a) / a.squaredNorm();
  for (int i = 0; i < 4; ++i) Jw.middleCols<3>(3 * i) = s[i] * W;
}

// Jw^T T = s_i (T x a) / |a|^2 per node vector; its derivative in a is
// skew(T) / A - (T x a) 2 a^T / A^2.
void AncfCable::addAngularHessian(int marker, const CRefVec& q, const Vec3& T, RefMat H) const {
  double s[4];
  const Vec3 a = tangentAt(marker, q, s);
  const double A = a.squaredNorm();
  const Mat3 D = euler::skew(T) / A - (T.cross(a)) * (2 / (A * A)) * a.transpose();
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) H.block<3, 3>(3 * i, 3 * j) += (s[i] * s[j]) * D;
}

bool AncfCable::wrenchAt(int marker, const CRefVec& q, const CRefVec& Q, Vec3& F,
                         Vec3& T) const {
  // At a node, Q on r is the force; Q on r_x acts through rotations of the tangent,
  // delta r_x = delta theta x r_x, so the moment is r_x x Q_rx.
  const Marker& mk = markers_[marker];
  if (mk.xi != 0.0 && mk.xi != 1.0) return false;
  const int i = mk.xi == 0.0 ? 0 : 6;
  F = Q.segment<3>(i);
  T = Vec3(q.segment<3>(6 * mk.element + i + 3)).cross(Vec3(Q.segment<3>(i + 3)));
  return true;
}

}  // namespace flexmbd
