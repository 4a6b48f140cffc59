// Rigid body in Cartesian coordinates with Euler parameters (the seed's q_r):
// q = [r (3), p (4)], v = q_dot. Mass matrix diag(m I, 4 G^T J G) and quadratic velocity
// force 8 G_dot^T J G_dot p (Haug 1989, ch. 11, Euler parameter form), with the
// normalization constraint p^T p - 1 = 0 as an intrinsic constraint.
#pragma once

#include <array>
#include <vector>

#include "bodies/formulation.h"
#include "math/euler.h"

namespace flexmbd {

struct RigidBodyData {
  double mass = 1.0;                // kg
  Mat3 inertia = Mat3::Identity();  // kg m^2, about the CM, body axes
  Vec3 r0 = Vec3::Zero();           // m, CM in world at t = 0
  Eigen::Vector4d p0{1, 0, 0, 0};   // orientation at t = 0
  Vec3 v0 = Vec3::Zero();           // m/s, CM velocity at t = 0
  Vec3 omega0 = Vec3::Zero();       // rad/s, world axes, at t = 0
};

class RigidBody final : public Body {
 public:
  RigidBody(std::string name, const RigidBodyData& data, std::string formulation = "rigid");

  int size() const override { return 7; }
  std::string formulation() const override { return formulation_; }
  void initialState(RefVec q, RefVec v) const override;
  int addMarker(const MarkerSpec& m) override;
  const std::vector<int>& markerCoordinates(int) const override { return all_; }

  void kinematics(Quantity what, int marker, const CRefVec& q, const CRefVec& v, Vec3& x,
                  RefMat J, RefMat Jv) const override;
  void addKinematicsHessian(Quantity what, int marker, const CRefVec& q, const Vec3& f,
                            RefMat H) const override;
  void angularJacobian(int marker, const CRefVec& q, RefMat Jw) const override;
  void addAngularHessian(int marker, const CRefVec& q, const Vec3& T, RefMat H) const override;
  bool wrenchAt(int marker, const CRefVec& q, const CRefVec& Q, Vec3& F, Vec3& T) const override;

  using Body::addForces;
  using Body::addIterationMatrix;
  using Body::addMassTimes;
  using Body::kineticEnergy;
  using Body::strainEnergy;
  void addForces(const CRefVec& q, const CRefVec& v, const Vec3& g, RefVec Q,
                 Workspace& ws) const override;
  void addMassTimes(const CRefVec& q, const CRefVec& a, RefVec out, Workspace& ws) const override;
  void addIterationMatrix(const CRefVec& q, const CRefVec& v, const CRefVec& a, const Vec3& g,
                          double cM, double cK, double cC, std::vector<MatX>& blocks,
                          Workspace& ws) const override;

  double kineticEnergy(const CRefVec& q, const CRefVec& v, Workspace& ws) const override;
  double potentialEnergy(const CRefVec& q, const Vec3& g) const override;
  bool framePose(const CRefVec& q, Vec3& r, Eigen::Vector4d& quat) const override;

  int intrinsicRows() const override { return 1; }
  void intrinsicConstraints(const CRefVec& q, const CRefVec& v, RefVec phi, RefMat Phi_q,
                            RefVec gamma) const override;
  void addIntrinsicHessian(const CRefVec& lambda, double c,
                           std::vector<MatX>& blocks) const override;

  const RigidBodyData& data() const { return data_; }

 private:
  // Body-fixed vector of a quantity: the marker's point or one of its frame axes.
  const Vec3& local(Quantity what, int marker) const {
    return local_B_[marker][static_cast<int>(what)];
  }

  RigidBodyData data_;
  std::string formulation_;
  // Per marker, indexed by Quantity: its point (body axes, from the CM), then its frame axes x,
  // y, z (body axes).
  std::vector<std::array<Vec3, 4>> local_B_;
  std::vector<int> all_ = allCoordinates(7);
};

}  // namespace flexmbd
