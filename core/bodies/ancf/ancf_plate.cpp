#include "bodies/ancf/ancf_plate.h"

#include <cmath>
#include <stdexcept>

#include "bodies/ancf/adini.h"
#include "math/gauss_legendre.h"

namespace flexmbd {

// Mass and gravity by 4 x 4 Gauss (exact for the Adini products); element coordinates:
// corners (i, j), (i+1, j), (i+1, j+1), (i, j+1), 12 each.
ElementAssembly<PlateElement, 16> AncfPlate::assemble(const PlateData& d) {
  const auto& p = gauss::kPoints[4];
  const auto& w = gauss::kWeights[4];
  const double dx = d.u.norm() / d.nu, dy = d.v.norm() / d.nv, t = d.thickness;
  Eigen::Matrix<double, 16, 16> m = Eigen::Matrix<double, 16, 16>::Zero();
  Eigen::Matrix<double, 16, 1> gravity = Eigen::Matrix<double, 16, 1>::Zero();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      const double dA = w[i] * w[j] * dx * dy / 4;
      double pos[16], dir[16];
      directorWeights(-1, p[i], p[j], dx, dy, pos);
      directorWeights(2, p[i], p[j], dx, dy, dir);
      for (int k = 0; k < 16; ++k) {
        gravity[k] += d.density * t * dA * pos[k];
        for (int l = 0; l < 16; ++l)
          m(k, l) += d.density * dA * (t * pos[k] * pos[l] + t * t * t / 12 * dir[k] * dir[l]);
      }
    }
  std::vector<std::vector<int>> coords;
  for (int je = 0; je < d.nv; ++je)
    for (int ie = 0; ie < d.nu; ++ie) {
      std::vector<int> c;
      const int nodes[4] = {je * (d.nu + 1) + ie, je * (d.nu + 1) + ie + 1,
                            (je + 1) * (d.nu + 1) + ie + 1, (je + 1) * (d.nu + 1) + ie};
      for (int n : nodes)
        for (int k = 0; k < 12; ++k) c.push_back(12 * n + k);
      coords.push_back(c);
    }
  return {PlateElement(dx, dy, t, d.E, d.nu_poisson), coords, m, gravity, d.alpha, d.beta};
}

AncfPlate::AncfPlate(std::string name, const PlateData& d)
    : ElementBody(std::move(name), assemble(d)), d_(d), dx_(d.u.norm() / d.nu),
      dy_(d.v.norm() / d.nv) {
  frame_ << d.u.normalized(), d.v.normalized(), d.u.cross(d.v).normalized();
}

void AncfPlate::initialState(RefVec q, RefVec v) const {
  const Vec3 mid = d_.origin + 0.5 * (d_.u + d_.v);
  for (int j = 0; j <= d_.nv; ++j)
    for (int i = 0; i <= d_.nu; ++i) {
      const int n = j * (d_.nu + 1) + i;
      const Vec3 r = d_.origin + d_.u * (static_cast<double>(i) / d_.nu) +
                     d_.v * (static_cast<double>(j) / d_.nv);
      q.segment<3>(12 * n) = r;
      v.segment<3>(12 * n) = d_.v0 + d_.omega0.cross(r - mid);
      for (int c = 0; c < 3; ++c) {
        q.segment<3>(12 * n + 3 + 3 * c) = frame_.col(c);
        v.segment<3>(12 * n + 3 + 3 * c) = d_.omega0.cross(frame_.col(c));
      }
    }
}

int AncfPlate::addMarker(const MarkerSpec& m) {
  if (m.u < 0 || m.u > 1 || m.v < 0 || m.v > 1)
    throw std::invalid_argument("a point on a plate needs uv in [0, 1]");
  const double x = m.u * d_.nu, y = m.v * d_.nv;
  const int ie = std::min(static_cast<int>(std::floor(x)), d_.nu - 1);
  const int je = std::min(static_cast<int>(std::floor(y)), d_.nv - 1);
  markers_.push_back(
      {je * d_.nu + ie, 2 * (x - ie) - 1, 2 * (y - je) - 1, frame_.transpose() * m.R_W});
  return static_cast<int>(markers_.size()) - 1;
}

const std::vector<int>& AncfPlate::markerCoordinates(int marker) const {
  return elements_.coordinates()[markers_[marker].element];
}

void AncfPlate::directorWeights(int c, double xi, double eta, double dx, double dy,
                                double w[16]) {
  adini::Derivs s[16];
  adini::midSurface(xi, eta, dx / 2, dy / 2, s);
  for (int k = 0; k < 16; ++k) w[k] = c == -1 ? s[k].v : c == 0 ? s[k].x : c == 1 ? s[k].y : 0.0;
  if (c == 2)
    for (int corner = 0; corner < 4; ++corner) w[4 * corner + 3] = adini::bilinear(corner, xi, eta);
}

void AncfPlate::weights(Quantity what, const Marker& mk, double w[16]) const {
  if (what == Quantity::Position) return directorWeights(-1, mk.xi, mk.eta, w);
  const int k = static_cast<int>(what) - 1;
  for (int i = 0; i < 16; ++i) w[i] = 0;
  for (int c = 0; c < 3; ++c) {
    if (mk.C(c, k) == 0.0) continue;
    double wc[16];
    directorWeights(c, mk.xi, mk.eta, wc);
    for (int i = 0; i < 16; ++i) w[i] += mk.C(c, k) * wc[i];
  }
}

void AncfPlate::kinematics(Quantity what, int marker, const CRefVec& q, const CRefVec&, Vec3& x,
                           RefMat J, RefMat Jv) const {
  const Marker& mk = markers_[marker];
  double w[16];
  weights(what, mk, w);
  linearKinematics(w, elements_.gather(q, mk.element), x, J, Jv);
}

// The frame [r_x, r_y, r_z] turns at omega = sum_k d_k x d_k_dot / 2.
void AncfPlate::angularJacobian(int marker, const CRefVec& q, RefMat Jw) const {
  const Marker& mk = markers_[marker];
  double w[3][16];
  for (int c = 0; c < 3; ++c) directorWeights(c, mk.xi, mk.eta, w[c]);
  directorAngularJacobian(w, elements_.gather(q, mk.element), Jw);
}

void AncfPlate::addAngularHessian(int marker, const CRefVec&, const Vec3& T, RefMat H) const {
  const Marker& mk = markers_[marker];
  double w[3][16];
  for (int c = 0; c < 3; ++c) directorWeights(c, mk.xi, mk.eta, w[c]);
  addDirectorAngularHessian(w, T, H);
}

}  // namespace flexmbd
