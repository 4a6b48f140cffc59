#include "bodies/ancf/ancf_cable.h"

#include <cmath>
#include <stdexcept>

#include "bodies/ancf/hermite.h"
#include "math/euler.h"

namespace flexmbd {

AncfCable::AncfCable(std::string name, const CableData& d)
    : Body(std::move(name)), d_(d), ne_(d.elements),
      elem_((d.to - d.from).norm() / d.elements, d.EA, d.EI) {
  const double L = elem_.length();
  // Constant mass and gravity integrals by 4-point Gauss (exact: degree 6 and 3).
  static const double x[4] = {0.0694318442029737, 0.3300094782075719, 0.6699905217924281,
                              0.9305681557970263};
  static const double w[4] = {0.1739274225687269, 0.3260725774312731, 0.3260725774312731,
                              0.1739274225687269};
  m_.setZero();
  gravity_.setZero();
  for (int g = 0; g < 4; ++g) {
    double s[4];
    hermite::values(x[g], L, s);
    const Eigen::Map<Eigen::Vector4d> sv(s);
    m_ += (d.rhoA * L * w[g]) * sv * sv.transpose();
    gravity_ += (d.rhoA * L * w[g]) * sv;
  }
  for (int e = 0; e < ne_; ++e) element_coords_.push_back(allCoordinates(12));
  for (int e = 0; e < ne_; ++e)
    for (int& i : element_coords_[e]) i += 6 * e;
}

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
  return element_coords_[markers_[marker].element];
}

void AncfCable::kinematics(Quantity what, int marker, const CRefVec& q, const CRefVec&, Vec3& x,
                           RefMat J, RefMat Jv) const {
  const Marker& mk = markers_[marker];
  double s[4];
  if (what == Quantity::Position)
    hermite::values(mk.xi, elem_.length(), s);
  else if (what == Quantity::AxisX)
    hermite::firstDerivatives(mk.xi, elem_.length(), s);
  else
    throw std::logic_error("an ANCF cable has no cross-section axes");
  // Linear in the coordinates: x = S e, J = S, d(J v)/dq = 0.
  const Vec12 e = element(q, mk.element);
  x.setZero();
  for (int i = 0; i < 4; ++i) {
    x += s[i] * e.segment<3>(3 * i);
    J.middleCols<3>(3 * i) = s[i] * Mat3::Identity();
  }
  Jv.setZero();
}

// The tangent a = r_x turns at omega = a x a_dot / |a|^2 (its component along a is not
// defined for a cable and taken as zero): Jw = skew(a) / |a|^2 dS/dx.
void AncfCable::angularJacobian(int marker, const CRefVec& q, RefMat Jw) const {
  const Marker& mk = markers_[marker];
  double s[4];
  hermite::firstDerivatives(mk.xi, elem_.length(), s);
  const Vec12 e = element(q, mk.element);
  Vec3 a = Vec3::Zero();
  for (int i = 0; i < 4; ++i) a += s[i] * e.segment<3>(3 * i);
  const Mat3 W = euler::skew(a) / a.squaredNorm();
  for (int i = 0; i < 4; ++i) Jw.middleCols<3>(3 * i) = s[i] * W;
}

// Jw^T T = s_i (T x a) / |a|^2 per node vector; its derivative in a is
// skew(T) / A - (T x a) 2 a^T / A^2.
void AncfCable::addAngularHessian(int marker, const CRefVec& q, const Vec3& T, RefMat H) const {
  const Marker& mk = markers_[marker];
  double s[4];
  hermite::firstDerivatives(mk.xi, elem_.length(), s);
  const Vec12 e = element(q, mk.element);
  Vec3 a = Vec3::Zero();
  for (int i = 0; i < 4; ++i) a += s[i] * e.segment<3>(3 * i);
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

void AncfCable::addForces(const CRefVec& q, const CRefVec& v, const Vec3& g, RefVec Q) const {
  const bool damped = d_.alpha != 0.0 || d_.beta != 0.0;
  Mat12 K;
  for (int e = 0; e < ne_; ++e) {
    const Vec12 qe = element(q, e);
    Vec12 Qe;
    // Gravity and elastic forces.
    for (int i = 0; i < 4; ++i) Qe.segment<3>(3 * i) = gravity_[i] * g;
    if (d_.beta != 0.0) K.setZero();
    elem_.addForce(qe, Qe, d_.beta != 0.0 ? &K : nullptr, 1.0);
    // Rayleigh damping -(alpha M + beta K) v.
    if (damped) {
      const Vec12 ve = element(v, e);
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) Qe.segment<3>(3 * i) -= d_.alpha * m_(i, j) * ve.segment<3>(3 * j);
      if (d_.beta != 0.0) Qe.noalias() -= d_.beta * K * ve;
    }
    Q.segment<12>(6 * e) += Qe;
  }
}

void AncfCable::addMassTimes(const CRefVec&, const CRefVec& a, RefVec out) const {
  for (int e = 0; e < ne_; ++e)
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        out.segment<3>(6 * e + 3 * i) += m_(i, j) * a.segment<3>(6 * e + 3 * j);
}

std::vector<std::vector<int>> AncfCable::matrixBlocks() const { return element_coords_; }

void AncfCable::addIterationMatrix(const CRefVec& q, const CRefVec&, const CRefVec&,
                                   const Vec3&, double cM, double cK, double cC,
                                   std::vector<MatX>& blocks) const {
  // Per element: (cM + cC alpha) M_e + (cK + cC beta) K_e. The q-derivative of the damping
  // force beta K(q) v is left out of the Newton matrix (it changes convergence, not results).
  const double cm = cM + cC * d_.alpha, ck = cK + cC * d_.beta;
  Mat12 K;
  Vec12 dummy = Vec12::Zero();
  for (int e = 0; e < ne_; ++e) {
    Eigen::Ref<MatX> B = blocks[e];
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) B.block<3, 3>(3 * i, 3 * j).diagonal().array() += cm * m_(i, j);
    if (ck == 0.0) continue;
    K.setZero();
    elem_.addForce(element(q, e), dummy, &K, ck);
    B += K;
  }
}

double AncfCable::kineticEnergy(const CRefVec&, const CRefVec& v) const {
  double T = 0;
  for (int e = 0; e < ne_; ++e)
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        T += 0.5 * m_(i, j) * v.segment<3>(6 * e + 3 * i).dot(v.segment<3>(6 * e + 3 * j));
  return T;
}

double AncfCable::potentialEnergy(const CRefVec& q, const Vec3& g) const {
  double V = 0;
  for (int e = 0; e < ne_; ++e)
    for (int i = 0; i < 4; ++i) V -= gravity_[i] * g.dot(q.segment<3>(6 * e + 3 * i));
  return V;
}

double AncfCable::strainEnergy(const CRefVec& q) const {
  double U = 0;
  for (int e = 0; e < ne_; ++e) U += elem_.energy(element(q, e));
  return U;
}

}  // namespace flexmbd
