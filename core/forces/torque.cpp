#include "forces/force.h"

namespace flexmbd {

namespace {

class Torque final : public ForceElement {
 public:
  Torque(const std::string& name, Body* a, int marker, const Vec3& axis, const std::string& value,
         Body* ground)
      : ForceElement(name, a, marker, ground, -1), marker_(marker), axis_(axis.normalized()),
        value_(value), Jw_(3, sizeA()) {}

  // Q_a = Jw^T T with T = value(t) axis (world).
  void addForces(double t, const PairState& s, RefVec Q) override {
    a_->angularJacobian(marker_, s.qa, Jw_);
    Q.head(sizeA()).noalias() += Jw_.transpose() * (value_(t) * axis_);
  }
  bool isLoad() const override { return true; }
  void addJacobian(double t, const PairState& s, double cK, double, RefMat out) override {
    if (cK == 0.0) return;
    const int n = sizeA();
    a_->addAngularHessian(marker_, s.qa, -cK * value_(t) * axis_, out.topLeftCorner(n, n));
  }

 private:
  int marker_;
  Vec3 axis_;
  Expression value_;
  MatX Jw_;
};

}  // namespace

std::unique_ptr<ForceElement> makeTorque(const std::string& name, Body* a, int marker,
                                         const Vec3& axis, const std::string& value,
                                         Body* ground) {
  return std::make_unique<Torque>(name, a, marker, axis, value, ground);
}

}  // namespace flexmbd
