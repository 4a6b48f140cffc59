#include "forces/force.h"

namespace flexmbd {

namespace {

class PointForce final : public ForceElement {
 public:
  PointForce(const std::string& name, Body* a, int marker, const Vec3& direction,
             const std::string& value, Body* ground)
      : ForceElement(name, a, marker, ground, -1), marker_(marker),
        direction_(direction.normalized()), value_(value), J_(3, sizeA()), Jv_(3, sizeA()) {}

  // Q_a = J_P^T F with F = value(t) direction.
  void addForces(double t, const PairState& s, RefVec Q) override {
    Vec3 x;
    a_->kinematics(Quantity::Position, marker_, s.qa, s.va, x, J_, Jv_);
    Q.head(sizeA()).noalias() += J_.transpose() * (value_(t) * direction_);
  }
  // The point moves with the body while F stays fixed in world: -dQ/dq = -d(J^T F)/dq.
  bool isLoad() const override { return true; }
  void addJacobian(double t, const PairState& s, double cK, double, RefMat out) override {
    if (cK == 0.0) return;
    const int n = sizeA();
    a_->addKinematicsHessian(Quantity::Position, marker_, s.qa, -cK * value_(t) * direction_,
                             out.topLeftCorner(n, n));
  }

 private:
  int marker_;
  Vec3 direction_;
  Expression value_;
  MatX J_, Jv_;
};

}  // namespace

std::unique_ptr<ForceElement> makePointForce(const std::string& name, Body* a, int marker,
                                             const Vec3& direction, const std::string& value,
                                             Body* ground) {
  return std::make_unique<PointForce>(name, a, marker, direction, value, ground);
}

}  // namespace flexmbd
