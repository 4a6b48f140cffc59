// The ground: a body with no coordinates whose markers are fixed world frames.
#pragma once

#include <vector>

#include "bodies/formulation.h"

namespace flexmbd {

class Ground final : public Body {
 public:
  Ground() : Body("ground") {}

  int size() const override { return 0; }
  std::string formulation() const override { return "ground"; }
  void initialState(RefVec, RefVec) const override {}
  int addMarker(const MarkerSpec& m) override {
    markers_.push_back(m);
    return static_cast<int>(markers_.size()) - 1;
  }
  const std::vector<int>& markerCoordinates(int) const override { return none_; }
  void kinematics(Quantity what, int marker, const CRefVec&, const CRefVec&, Vec3& x, RefMat,
                  RefMat) const override {
    const MarkerSpec& m = markers_[marker];
    x = what == Quantity::Position ? m.p_W : Vec3(m.R_W.col(static_cast<int>(what) - 1));
  }
  void addKinematicsHessian(Quantity, int, const CRefVec&, const Vec3&, RefMat) const override {}
  void angularJacobian(int, const CRefVec&, RefMat) const override {}
  void addAngularHessian(int, const CRefVec&, const Vec3&, RefMat) const override {}
  using Body::addForces;
  using Body::addIterationMatrix;
  using Body::addMassTimes;
  using Body::kineticEnergy;
  using Body::strainEnergy;
  void addForces(const CRefVec&, const CRefVec&, const Vec3&, RefVec, Workspace&) const override {}
  void addMassTimes(const CRefVec&, const CRefVec&, RefVec, Workspace&) const override {}
  std::vector<std::vector<int>> matrixBlocks() const override { return {}; }
  void addIterationMatrix(const CRefVec&, const CRefVec&, const CRefVec&, const Vec3&, double,
                          double, double, std::vector<MatX>&, Workspace&) const override {}
  double kineticEnergy(const CRefVec&, const CRefVec&, Workspace&) const override { return 0.0; }
  double potentialEnergy(const CRefVec&, const Vec3&) const override { return 0.0; }

 private:
  std::vector<MarkerSpec> markers_;
  std::vector<int> none_;
};

}  // namespace flexmbd
