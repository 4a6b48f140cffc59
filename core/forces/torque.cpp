#include "forces/force.h"

namespace flexmbd {

namespace {

class Torque final : public ForceElement {
 public:
  Torque(const std::string& name, Body* a, int marker, const Vec3& axis, const std::string& value,
         Body* ground)
      : ForceElement(name, a, marker, ground, -1), marker_(marker), axis_(axis.normalized()),
        value_(value) {}

  struct Scratch final : Workspace {
    Scratch(const Expression& value, int n) : value(value), Jw(3, n) {}
    Expression value;  // this Data's evaluator of value(t)
    MatX Jw;           // 3 x n_a
  };
  std::unique_ptr<Workspace> makeWorkspace() const override {
    return std::make_unique<Scratch>(value_, sizeA());
  }

  // Q_a = Jw^T T with T = value(t) axis (world).
  void addForces(double t, const PairState& s, RefVec Q, Workspace& w) const override {
    auto& ws = static_cast<Scratch&>(w);
    a_->angularJacobian(marker_, s.qa, ws.Jw);
    Q.head(sizeA()).noalias() += ws.Jw.transpose() * (ws.value(t) * axis_);
  }
  bool isLoad() const override { return true; }
  void addJacobian(double t, const PairState& s, double cK, double, RefMat out,
                   Workspace& w) const override {
    if (cK == 0.0) return;
    const int n = sizeA();
    auto& ws = static_cast<Scratch&>(w);
    a_->addAngularHessian(marker_, s.qa, -cK * ws.value(t) * axis_, out.topLeftCorner(n, n));
  }

 private:
  int marker_;
  Vec3 axis_;
  Expression value_;  // the prototype each Scratch copies
};

}  // namespace

std::unique_ptr<ForceElement> makeTorque(const std::string& name, Body* a, int marker,
                                         const Vec3& axis, const std::string& value,
                                         Body* ground) {
  return std::make_unique<Torque>(name, a, marker, axis, value, ground);
}

}  // namespace flexmbd
