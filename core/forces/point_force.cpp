#include "forces/force.h"

namespace flexmbd {

namespace {

class PointForce final : public ForceElement {
 public:
  PointForce(const std::string& name, Body* a, int marker, const Vec3& direction,
             const std::string& value, Body* ground)
      : ForceElement(name, a, marker, ground, -1), marker_(marker),
        direction_(direction.normalized()), value_(value) {}

  struct Scratch final : Workspace {
    Scratch(const Expression& value, int n) : value(value), J(3, n), Jv(3, n) {}
    Expression value;  // this Data's evaluator of value(t)
    MatX J, Jv;        // 3 x n_a
  };
  std::unique_ptr<Workspace> makeWorkspace() const override {
    return std::make_unique<Scratch>(value_, sizeA());
  }

  // Q_a = J_P^T F with F = value(t) direction.
  void addForces(double t, const PairState& s, RefVec Q, Workspace& w) const override {
    auto& ws = static_cast<Scratch&>(w);
    Vec3 x;
    a_->kinematics(Quantity::Position, marker_, s.qa, s.va, x, ws.J, ws.Jv);
    Q.head(sizeA()).noalias() += ws.J.transpose() * (ws.value(t) * direction_);
  }
  // The point moves with the body while F stays fixed in world: -dQ/dq = -d(J^T F)/dq.
  bool isLoad() const override { return true; }
  void addJacobian(double t, const PairState& s, double cK, double, RefMat out,
                   Workspace& w) const override {
    if (cK == 0.0) return;
    const int n = sizeA();
    auto& ws = static_cast<Scratch&>(w);
    a_->addKinematicsHessian(Quantity::Position, marker_, s.qa, -cK * ws.value(t) * direction_,
                             out.topLeftCorner(n, n));
  }

 private:
  int marker_;
  Vec3 direction_;
  Expression value_;  // the prototype each Scratch copies
};

}  // namespace

std::unique_ptr<ForceElement> makePointForce(const std::string& name, Body* a, int marker,
                                             const Vec3& direction, const std::string& value,
                                             Body* ground) {
  return std::make_unique<PointForce>(name, a, marker, direction, value, ground);
}

}  // namespace flexmbd
