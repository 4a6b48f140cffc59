#include "bodies/ancf/ancf_beam.h"

#include <cmath>
#include <stdexcept>

#include "bodies/ancf/hermite.h"
#include "math/gauss_legendre.h"

namespace flexmbd {

namespace {
const int kCentre[4] = {0, 1, 4, 5};  // nodal vectors of the centreline: r1, r1_x, r2, r2_x
}

// Centreline mass and gravity (Hermite, 4-point Gauss: exact), directors' rotary inertia
// (linear).
ElementAssembly<BeamElement, 8> AncfBeam::assemble(const BeamData& d) {
  const double L = (d.to - d.from).norm() / d.elements;
  double x[4], w[4];
  gauss::onUnit(4, x, w);
  Eigen::Matrix<double, 8, 8> m = Eigen::Matrix<double, 8, 8>::Zero();
  Eigen::Matrix<double, 8, 1> gravity = Eigen::Matrix<double, 8, 1>::Zero();
  for (int g = 0; g < 4; ++g) {
    double s[4];
    hermite::values(x[g], L, s);
    for (int i = 0; i < 4; ++i) {
      gravity[kCentre[i]] += d.rhoA * L * w[g] * s[i];
      for (int j = 0; j < 4; ++j) m(kCentre[i], kCentre[j]) += d.rhoA * L * w[g] * s[i] * s[j];
    }
  }
  const double lin[2][2] = {{L / 3, L / 6}, {L / 6, L / 3}};
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      m(2 + 4 * i, 2 + 4 * j) = d.rhoIz * lin[i][j];  // d1 = r_y: int y^2 dA = Iz
      m(3 + 4 * i, 3 + 4 * j) = d.rhoIy * lin[i][j];  // d2 = r_z: int z^2 dA = Iy
    }
  std::vector<std::vector<int>> coords;
  for (int e = 0; e < d.elements; ++e) {
    coords.push_back(allCoordinates(24));
    for (int& i : coords.back()) i += 12 * e;
  }
  return {BeamElement(L, d.section), coords, m, gravity, d.alpha, d.beta};
}

AncfBeam::AncfBeam(std::string name, const BeamData& d)
    : ElementBody(std::move(name), assemble(d)), d_(d), ne_(d.elements),
      L_((d.to - d.from).norm() / d.elements) {}

void AncfBeam::initialState(RefVec q, RefVec v) const {
  const Vec3 axis = d_.to - d_.from, mid = 0.5 * (d_.from + d_.to);
  for (int k = 0; k <= ne_; ++k) {
    const Vec3 r = d_.from + axis * (static_cast<double>(k) / ne_);
    q.segment<3>(12 * k) = r;
    v.segment<3>(12 * k) = d_.v0 + d_.omega0.cross(r - mid);
    for (int c = 0; c < 3; ++c) {
      q.segment<3>(12 * k + 3 + 3 * c) = d_.frame.col(c);
      v.segment<3>(12 * k + 3 + 3 * c) = d_.omega0.cross(d_.frame.col(c));
    }
  }
}

int AncfBeam::addMarker(const MarkerSpec& m) {
  if (m.s < 0 || m.s > 1) throw std::invalid_argument("a point on a beam needs s in [0, 1]");
  const double x = m.s * ne_;
  const int e = std::min(static_cast<int>(std::floor(x)), ne_ - 1);
  markers_.push_back({e, x - e, d_.frame.transpose() * m.R_W});
  return static_cast<int>(markers_.size()) - 1;
}

const std::vector<int>& AncfBeam::markerCoordinates(int marker) const {
  return elements_.coordinates()[markers_[marker].element];
}

void AncfBeam::directorWeights(int c, double xi, double w[8]) const {
  for (int i = 0; i < 8; ++i) w[i] = 0;
  double s[4];
  if (c < 1) {
    if (c < 0)
      hermite::values(xi, L_, s);
    else
      hermite::firstDerivatives(xi, L_, s);
    for (int i = 0; i < 4; ++i) w[kCentre[i]] = s[i];
  } else {
    w[c + 1] = 1 - xi;  // r_y: vectors 2, 6; r_z: 3, 7
    w[c + 5] = xi;
  }
}

void AncfBeam::weights(Quantity what, const Marker& mk, double w[8]) const {
  if (what == Quantity::Position) return directorWeights(-1, mk.xi, w);
  const int k = static_cast<int>(what) - 1;
  for (int i = 0; i < 8; ++i) w[i] = 0;
  for (int c = 0; c < 3; ++c) {
    if (mk.C(c, k) == 0.0) continue;
    double wc[8];
    directorWeights(c, mk.xi, wc);
    for (int i = 0; i < 8; ++i) w[i] += mk.C(c, k) * wc[i];
  }
}

void AncfBeam::kinematics(Quantity what, int marker, const CRefVec& q, const CRefVec&, Vec3& x,
                          RefMat J, RefMat Jv) const {
  const Marker& mk = markers_[marker];
  double w[8];
  weights(what, mk, w);
  linearKinematics(w, element(q, mk.element), x, J, Jv);
}

// The frame [r_x, r_y, r_z] turns at omega = sum_k d_k x d_k_dot / 2.
void AncfBeam::angularJacobian(int marker, const CRefVec& q, RefMat Jw) const {
  const Marker& mk = markers_[marker];
  double w[3][8];
  for (int k = 0; k < 3; ++k) directorWeights(k, mk.xi, w[k]);
  directorAngularJacobian(w, element(q, mk.element), Jw);
}

void AncfBeam::addAngularHessian(int marker, const CRefVec&, const Vec3& T, RefMat H) const {
  const Marker& mk = markers_[marker];
  double w[3][8];
  for (int k = 0; k < 3; ++k) directorWeights(k, mk.xi, w[k]);
  addDirectorAngularHessian(w, T, H);
}

bool AncfBeam::wrenchAt(int marker, const CRefVec& q, const CRefVec& Q, Vec3& F, Vec3& T) const {
  // At a node: F on r; virtual rotations of the frame give T = sum_k d_k x Q_dk.
  const Marker& mk = markers_[marker];
  if (mk.xi != 0.0 && mk.xi != 1.0) return false;
  const int i = mk.xi == 0.0 ? 0 : 12;
  F = Q.segment<3>(i);
  T.setZero();
  for (int k = 1; k <= 3; ++k)
    T += Vec3(q.segment<3>(12 * mk.element + i + 3 * k)).cross(Vec3(Q.segment<3>(i + 3 * k)));
  return true;
}

}  // namespace flexmbd
