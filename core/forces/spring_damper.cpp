#include "forces/force.h"

#include <cmath>

namespace flexmbd {

namespace {

class SpringDamper final : public ForceElement {
 public:
  SpringDamper(const std::string& name, Body* a, int marker_a, Body* b, int marker_b, double k,
               double c, double l0)
      : ForceElement(name, a, marker_a, b, marker_b), k_(k), c_(c), l0_(l0) {}

  // The pair's kinematics at the last evaluate().
  struct Scratch final : Workspace {
    explicit Scratch(int n)
        : Jd(MatX::Zero(3, n)), Jdv(MatX::Zero(3, n)), Jtmp(MatX::Zero(3, n)),
          Jvtmp(MatX::Zero(3, n)), v(VecX::Zero(n)), dl(Eigen::RowVectorXd::Zero(n)),
          dldot(Eigen::RowVectorXd::Zero(n)) {}
    MatX Jd, Jdv, Jtmp, Jvtmp;           // 3 x pairSize: d(p_a - p_b)/dq, d(Jd v)/dq, scratch
    VecX v;                              // pairSize: the markers' velocities
    Eigen::RowVectorXd dl, dldot;        // dl/dq, dl_dot/dq
    Vec3 n = Vec3::UnitX(), ddot = Vec3::Zero();
    double l = 1.0, ldot = 0.0;
  };
  std::unique_ptr<Workspace> makeWorkspace() const override {
    return std::make_unique<Scratch>(pairSize());
  }

  void addForces(double, const PairState& s, RefVec Q, Workspace& w) const override {
    auto& ws = static_cast<Scratch&>(w);
    evaluate(s, ws);
    // Tension f pulls a towards b: Q = -f Jd^T n.
    Q.noalias() -= tension(ws) * (ws.Jd.transpose() * ws.n);
  }

  void addJacobian(double, const PairState& s, double cK, double cC, RefMat out,
                   Workspace& w) const override {
    auto& ws = static_cast<Scratch&>(w);
    evaluate(s, ws);
    const double f = tension(ws);
    const Vec3& n = ws.n;
    const Mat3 P = (Mat3::Identity() - n * n.transpose()) / ws.l;
    if (cK != 0.0) {
      // -dQ/dq = Jd^T [n df/dq + f dn/dq] + d(Jd^T (f n))/dq, with
      // dn/dq = P Jd, dl/dq = n^T Jd, dl_dot/dq = d_dot^T P Jd + n^T d(Jd v)/dq.
      ws.dl.noalias() = n.transpose() * ws.Jd;
      ws.dldot.noalias() = (P * ws.ddot).transpose() * ws.Jd;
      ws.dldot.noalias() += n.transpose() * ws.Jdv;
      ws.dldot = k_ * ws.dl + c_ * ws.dldot;  // df/dq
      ws.Jtmp.noalias() = n * ws.dldot;
      ws.Jtmp.noalias() += f * P * ws.Jd;
      out.noalias() += cK * ws.Jd.transpose() * ws.Jtmp;
      addPairHessian(s, cK * f * n, out);
    }
    // -dQ/dv = c Jd^T n n^T Jd.
    if (cC != 0.0) {
      ws.dl.noalias() = n.transpose() * ws.Jd;
      out.noalias() += (cC * c_) * ws.dl.transpose() * ws.dl;
    }
  }

  double potentialEnergy(const PairState& s, Workspace& w) const override {
    auto& ws = static_cast<Scratch&>(w);
    evaluate(s, ws);
    return 0.5 * k_ * (ws.l - l0_) * (ws.l - l0_);
  }

 private:
  double tension(const Scratch& ws) const { return k_ * (ws.l - l0_) + c_ * ws.ldot; }

  // d = p_a - p_b and its Jacobians over [q_a, q_b].
  void evaluate(const PairState& s, Scratch& ws) const {
    const int na = sizeA(), nb = sizeB();
    Vec3 pa, pb;
    a_->kinematics(Quantity::Position, ma_, s.qa, s.va, pa, ws.Jd.leftCols(na),
                   ws.Jdv.leftCols(na));
    b_->kinematics(Quantity::Position, mb_, s.qb, s.vb, pb, ws.Jtmp.rightCols(nb),
                   ws.Jvtmp.rightCols(nb));
    ws.Jd.rightCols(nb) = -ws.Jtmp.rightCols(nb);
    ws.Jdv.rightCols(nb) = -ws.Jvtmp.rightCols(nb);
    gather(s.va, depsA(), ws.v.head(na));
    gather(s.vb, depsB(), ws.v.tail(nb));
    const Vec3 d = pa - pb;
    ws.l = std::max(d.norm(), 1e-12);
    ws.n = d / ws.l;
    ws.ddot.noalias() = ws.Jd * ws.v;
    ws.ldot = ws.n.dot(ws.ddot);
  }

  void addPairHessian(const PairState& s, const Vec3& f, RefMat out) const {
    const int na = sizeA(), nb = sizeB();
    a_->addKinematicsHessian(Quantity::Position, ma_, s.qa, f, out.topLeftCorner(na, na));
    b_->addKinematicsHessian(Quantity::Position, mb_, s.qb, -f, out.bottomRightCorner(nb, nb));
  }

  double k_, c_, l0_;
};

}  // namespace

std::unique_ptr<ForceElement> makeSpringDamper(const std::string& name, Body* a, int marker_a,
                                               Body* b, int marker_b, double stiffness,
                                               double damping, double free_length) {
  return std::make_unique<SpringDamper>(name, a, marker_a, b, marker_b, stiffness, damping,
                                        free_length);
}

}  // namespace flexmbd
