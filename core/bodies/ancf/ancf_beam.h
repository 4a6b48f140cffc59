// Fully parameterized ANCF beam (the seed's Eqs. (7)-(8)): nodes k = 0..ne with
// [r, r_x, r_y, r_z] (12 per node), 2-node elements (beam_element.h: elastic line approach,
// Euler-Bernoulli). Constant mass matrix with rotary inertia of the directors, gravity on the
// centreline, Rayleigh damping -(alpha M + beta K) v. Markers at s: centreline position and a
// frame that is a constant combination of the directors [r_x, r_y, r_z] (not normalized): all
// linear in the coordinates.
#pragma once

#include <vector>

#include "bodies/ancf/beam_element.h"
#include "bodies/ancf/element_assembly.h"
#include "bodies/formulation.h"

namespace flexmbd {

struct BeamData {
  Vec3 from = Vec3::Zero(), to = Vec3::UnitX();
  Mat3 frame = Mat3::Identity();  // columns: axis, width, up at t = 0
  int elements = 4;
  double rhoA = 1, rhoIy = 0, rhoIz = 0;  // kg/m, kg m: section mass and its second moments
  BeamSection section;
  double alpha = 0.0, beta = 0.0;
  Vec3 v0 = Vec3::Zero(), omega0 = Vec3::Zero();
};

class AncfBeam final : public ElementBody<BeamElement, 8> {
 public:
  AncfBeam(std::string name, const BeamData& d);

  int size() const override { return 12 * (ne_ + 1); }
  std::string formulation() const override { return "ancf-beam"; }
  bool shearableFrame() const override { return true; }
  void coordinateScale(RefVec s) const override {
    for (int k = 0; k <= ne_; ++k) {
      s.segment<3>(12 * k).setOnes();
      s.segment<9>(12 * k + 3).setConstant(1 / L_);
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
  bool wrenchAt(int marker, const CRefVec& q, const CRefVec& Q, Vec3& F, Vec3& T) const override;


 private:
  // A point at xi of an element; its frame axes are the directors [r_x, r_y, r_z] times C
  // (constant: the marker's frame at t = 0 expressed in the reference directors).
  struct Marker {
    int element;
    double xi;
    Mat3 C;
  };
  Vec24 element(const CRefVec& x, int e) const { return x.segment<24>(12 * e); }
  // Weights of the 8 nodal vectors for the position (-1) or director c (0: r_x, 1: r_y,
  // 2: r_z) at xi.
  void directorWeights(int c, double xi, double w[8]) const;
  // Weights for a marker quantity (frame axes through C).
  void weights(Quantity what, const Marker& mk, double w[8]) const;

  static ElementAssembly<BeamElement, 8> assemble(const BeamData& d);

  BeamData d_;
  int ne_;
  double L_;  // element length (m)
  std::vector<Marker> markers_;
};

}  // namespace flexmbd
