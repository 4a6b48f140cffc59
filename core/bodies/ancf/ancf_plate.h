// 4-node ANCF plate (the seed's 48-coordinate plate): a grid of (nu + 1) x (nv + 1) nodes with
// [r, r_x, r_y, r_z] (12 per node), elements from plate_element.h. Constant mass matrix with
// the director's rotary inertia, gravity on the mid-surface, Rayleigh damping
// -(alpha M + beta K) v. Markers at uv: mid-surface position and a frame that is a constant
// combination of [r_x, r_y, r_z], all linear in the coordinates.
#pragma once

#include <algorithm>
#include <vector>

#include "bodies/ancf/element_assembly.h"
#include "bodies/ancf/plate_element.h"
#include "bodies/formulation.h"

namespace flexmbd {

struct PlateData {
  Vec3 origin = Vec3::Zero(), u = Vec3::UnitX(), v = Vec3::UnitY();  // u and v orthogonal
  int nu = 2, nv = 2;
  double thickness = 0.01, density = 1.0, E = 1.0, nu_poisson = 0.3;
  double alpha = 0.0, beta = 0.0;
  Vec3 v0 = Vec3::Zero(), omega0 = Vec3::Zero();
};

class AncfPlate final : public ElementBody<PlateElement, 16> {
 public:
  AncfPlate(std::string name, const PlateData& d);

  int size() const override { return 12 * (d_.nu + 1) * (d_.nv + 1); }
  std::string formulation() const override { return "ancf-plate"; }
  bool shearableFrame() const override { return true; }
  void coordinateScale(RefVec s) const override {
    const double g = 1 / std::min(dx_, dy_);
    for (int n = 0; n < (d_.nu + 1) * (d_.nv + 1); ++n) {
      s.segment<3>(12 * n).setOnes();
      s.segment<9>(12 * n + 3).setConstant(g);
    }
  }
  void initialState(RefVec q, RefVec v) const override;
  int addMarker(const MarkerSpec& m) override;
  const std::vector<int>& markerCoordinates(int marker) const override;

  void kinematics(Quantity what, int marker, const CRefVec& q, const CRefVec& v, Vec3& x,
                  RefMat J, RefMat Jv) const override;
  void addKinematicsHessian(Quantity, int, const CRefVec&, const Vec3&, RefMat) const override {}
  void angularJacobian(int marker, const CRefVec& q, RefMat Jw) const override;
  void addAngularHessian(int marker, const CRefVec& q, const Vec3& T, RefMat H) const override;


 private:
  struct Marker {
    int element;
    double xi, eta;
    Mat3 C;  // marker frame in the reference directors
  };
  // Weights of the 16 nodal vectors for the position (-1) or director c (0 r_x, 1 r_y, 2 r_z)
  // on an element of sides dx, dy.
  static void directorWeights(int c, double xi, double eta, double dx, double dy, double w[16]);
  void directorWeights(int c, double xi, double eta, double w[16]) const {
    directorWeights(c, xi, eta, dx_, dy_, w);
  }
  void weights(Quantity what, const Marker& mk, double w[16]) const;
  static ElementAssembly<PlateElement, 16> assemble(const PlateData& d);

  PlateData d_;
  Mat3 frame_;
  double dx_, dy_;
  std::vector<Marker> markers_;
};

}  // namespace flexmbd
