#include "forces/force.h"

#include <cmath>

namespace flexmbd {

namespace {

class SpringDamper final : public ForceElement {
 public:
  SpringDamper(const std::string& name, Body* a, int marker_a, Body* b, int marker_b, double k,
               double c, double l0)
      : ForceElement(name, a, marker_a, b, marker_b), k_(k), c_(c), l0_(l0) {
    const int n = pairSize();
    Jd_ = MatX::Zero(3, n);
    Jdv_ = MatX::Zero(3, n);
    Jtmp_ = MatX::Zero(3, n);
    Jvtmp_ = MatX::Zero(3, n);
    v_ = VecX::Zero(n);
    dl_ = dldot_ = Eigen::RowVectorXd::Zero(n);
  }

  void addForces(double, const PairState& s, RefVec Q) override {
    evaluate(s);
    // Tension f pulls a towards b: Q = -f Jd^T n.
    Q.noalias() -= tension() * (Jd_.transpose() * n_);
  }

  void addJacobian(double, const PairState& s, double cK, double cC, RefMat out) override {
    evaluate(s);
    const double f = tension();
    const Mat3 P = (Mat3::Identity() - n_ * n_.transpose()) / l_;
    if (cK != 0.0) {
      // -dQ/dq = Jd^T [n df/dq + f dn/dq] + d(Jd^T (f n))/dq, with
      // dn/dq = P Jd, dl/dq = n^T Jd, dl_dot/dq = d_dot^T P Jd + n^T d(Jd v)/dq.
      dl_.noalias() = n_.transpose() * Jd_;
      dldot_.noalias() = (P * ddot_).transpose() * Jd_;
      dldot_.noalias() += n_.transpose() * Jdv_;
      dldot_ = k_ * dl_ + c_ * dldot_;  // df/dq
      Jtmp_.noalias() = n_ * dldot_;
      Jtmp_.noalias() += f * P * Jd_;
      out.noalias() += cK * Jd_.transpose() * Jtmp_;
      addPairHessian(s, cK * f * n_, out);
    }
    // -dQ/dv = c Jd^T n n^T Jd.
    if (cC != 0.0) {
      dl_.noalias() = n_.transpose() * Jd_;
      out.noalias() += (cC * c_) * dl_.transpose() * dl_;
    }
  }

  double potentialEnergy(const PairState& s) override {
    evaluate(s);
    return 0.5 * k_ * (l_ - l0_) * (l_ - l0_);
  }

 private:
  double tension() const { return k_ * (l_ - l0_) + c_ * ldot_; }

  // d = p_a - p_b and its Jacobians over [q_a, q_b].
  void evaluate(const PairState& s) {
    const int na = sizeA(), nb = sizeB();
    Vec3 pa, pb;
    a_->kinematics(Quantity::Position, ma_, s.qa, s.va, pa, Jd_.leftCols(na), Jdv_.leftCols(na));
    b_->kinematics(Quantity::Position, mb_, s.qb, s.vb, pb, Jtmp_.rightCols(nb),
                   Jvtmp_.rightCols(nb));
    Jd_.rightCols(nb) = -Jtmp_.rightCols(nb);
    Jdv_.rightCols(nb) = -Jvtmp_.rightCols(nb);
    gather(s.va, depsA(), v_.head(na));
    gather(s.vb, depsB(), v_.tail(nb));
    const Vec3 d = pa - pb;
    l_ = std::max(d.norm(), 1e-12);
    n_ = d / l_;
    ddot_ = Jd_ * v_;
    ldot_ = n_.dot(ddot_);
  }

  void addPairHessian(const PairState& s, const Vec3& f, RefMat out) {
    const int na = sizeA(), nb = sizeB();
    a_->addKinematicsHessian(Quantity::Position, ma_, s.qa, f, out.topLeftCorner(na, na));
    b_->addKinematicsHessian(Quantity::Position, mb_, s.qb, -f, out.bottomRightCorner(nb, nb));
  }

  double k_, c_, l0_;
  MatX Jd_, Jdv_, Jtmp_, Jvtmp_;
  VecX v_;
  Eigen::RowVectorXd dl_, dldot_;  // dl/dq, dl_dot/dq
  Vec3 n_ = Vec3::UnitX(), ddot_ = Vec3::Zero();
  double l_ = 1.0, ldot_ = 0.0;
};

}  // namespace

std::unique_ptr<ForceElement> makeSpringDamper(const std::string& name, Body* a, int marker_a,
                                               Body* b, int marker_b, double stiffness,
                                               double damping, double free_length) {
  return std::make_unique<SpringDamper>(name, a, marker_a, b, marker_b, stiffness, damping,
                                        free_length);
}

}  // namespace flexmbd
