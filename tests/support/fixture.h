// Test helpers: models from inline JSON, finite-difference Jacobians.
#pragma once

#include <cmath>

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "io/model_files.h"
#include "io/model_io.h"
#include "model_loader.h"
#include "simulation.h"

namespace flexmbd::test {

// Parses and compiles an inline model; throws with every problem if it is invalid.
inline std::unique_ptr<Simulation> build(const std::string& json) {
  LoadedModel loaded = loadModel(json, FLEXMBD_MODELS_DIR);
  if (!loaded.ok()) {
    std::string msg;
    for (const auto& i : loaded.issues) msg += i.path + ": " + i.message + "\n";
    throw std::runtime_error(msg);
  }
  return std::move(loaded.sim);
}

// Central-difference Jacobian of f: R^n -> R^k at x.
inline Eigen::MatrixXd fdJacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                                  const Eigen::VectorXd& x, double h = 1e-6) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd J(f0.size(), x.size());
  for (int j = 0; j < x.size(); ++j) {
    Eigen::VectorXd xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    J.col(j) = (f(xp) - f(xm)) / (2 * h);
  }
  return J;
}

// Max |A - B| relative to max(1, |B|).
inline double relError(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  return (A - B).lpNorm<Eigen::Infinity>() / std::max(1.0, B.lpNorm<Eigen::Infinity>());
}

}  // namespace flexmbd::test

namespace flexmbd::test {

// Text of a model file in models/.
inline std::string readModel(const std::string& name) {
  return io::readFile(std::string(FLEXMBD_MODELS_DIR) + "/" + name);
}

}  // namespace flexmbd::test

#include <gtest/gtest.h>

#include <random>

namespace flexmbd::test {

// Checks the assembled K = d(M a + Phi_q^T lambda - Q)/dq, C = -dQ/dv and Phi_q (and its
// transpose) of kkt() against central differences of the residual and of Phi at (t, q, v),
// with a and lambda given; returns Phi_q by differences. Reference: the residual functions
// themselves.
inline Eigen::MatrixXd checkDaeJacobians(Dae& dae, double t, const Eigen::VectorXd& q,
                                         const Eigen::VectorXd& v, const Eigen::VectorXd& a,
                                         const Eigen::VectorXd& lambda, double tolerance = 1e-6) {
  using VecX = Eigen::VectorXd;
  using MatX = Eigen::MatrixXd;
  const int n = dae.numCoordinates(), m = dae.numConstraints();
  auto residual = [&](const VecX& qq, const VecX& vv) {
    VecX Ma(n), CL(n);
    dae.evaluate(t, qq, vv);
    dae.massTimes(a, Ma);
    dae.constraintForces(lambda, CL);
    return VecX(Ma + CL - dae.Q());
  };
  const MatX K_fd = fdJacobian([&](const VecX& x) { return residual(x, v); }, q);
  const MatX C_fd = fdJacobian([&](const VecX& x) { return residual(q, x); }, v);
  const MatX Phiq_fd =
      fdJacobian([&](const VecX& x) { dae.evaluate(t, x, v); return VecX(dae.phi()); }, q);

  dae.evaluate(t, q, v);
  dae.assembleKkt(a, lambda, {0.0, 1.0, 0.0, 1.0});
  const MatX kkt = MatX(dae.kkt());
  EXPECT_LT(relError(kkt.topLeftCorner(n, n), K_fd), tolerance) << "K";
  EXPECT_LT(relError(kkt.bottomLeftCorner(m, n), Phiq_fd), tolerance) << "Phi_q";
  EXPECT_LT(relError(kkt.topRightCorner(n, m), Phiq_fd.transpose()), tolerance) << "Phi_q^T";
  dae.assembleKkt(a, lambda, {0.0, 0.0, 1.0, 1.0});
  EXPECT_LT(relError(MatX(dae.kkt()).topLeftCorner(n, n), C_fd), tolerance) << "C";
  return Phiq_fd;
}

// Checks Phi_q, Phi_t, gamma, K = d(M a + Phi_q^T lambda - Q)/dq and C = -dQ/dv of the
// assembled system against central finite differences, at a random state off the constraint
// manifold (seed 7), with random a and lambda. Reference: the residual functions themselves.
inline void checkSystemJacobians(SystemDae& sys, double perturbation = 0.05) {
  const int n = sys.numCoordinates(), m = sys.numConstraints();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  VecX q, v;
  initialState(sys.model(), q, v);
  for (int i = 0; i < n; ++i) q[i] += perturbation * u(rng);  // off the manifold, p not unit
  const VecX a = VecX::NullaryExpr(n, [&] { return u(rng); });
  const VecX lambda = VecX::NullaryExpr(m, [&] { return 10 * u(rng); });
  const double t = 0.37;

  const MatX Phiq_fd = checkDaeJacobians(sys, t, q, v, a, lambda);
  sys.assembleKkt(a, lambda, {1.0, 0.0, 0.0, 1.0});
  const MatX M = MatX(sys.kkt()).topLeftCorner(n, n);
  EXPECT_LT(relError(M, M.transpose()), 1e-14) << "M symmetric";

  if (m == 0) return;
  // Phi_t by differences in t at fixed q.
  const double ht = 1e-5;
  auto phiAt = [&](double tt, const VecX& qq) { sys.evaluate(tt, qq, v); return VecX(sys.phi()); };
  const VecX phit_fd = (phiAt(t + ht, q) - phiAt(t - ht, q)) / (2 * ht);
  sys.evaluate(t, q, v);
  EXPECT_LT(relError(sys.phiT(), phit_fd), 1e-6) << "Phi_t";
  // gamma: along q(s) = q + v s + a s^2 / 2, Phi_ddot = Phi_q a - gamma.
  const VecX gamma = sys.gamma();
  const double hs = 1e-4;
  auto phiPath = [&](double s) { return phiAt(t + s, VecX(q + v * s + 0.5 * a * s * s)); };
  const VecX phidd = (phiPath(hs) - 2 * phiPath(0) + phiPath(-hs)) / (hs * hs);
  EXPECT_LT(relError(Phiq_fd * a - gamma, phidd), 1e-5) << "gamma";
}

}  // namespace flexmbd::test

namespace flexmbd::test {

// An element's analytic force Q = -dU/de and tangent K = d2U/de2 at e, with their central
// difference references: grad from the energy, hess from the force.
struct ElementDerivatives {
  Eigen::VectorXd Q, grad;
  Eigen::MatrixXd K, hess;
};

template <class Element, class VecE>
ElementDerivatives elementDerivatives(const Element& el, const VecE& e, double h = 1e-6) {
  using MatE = Eigen::Matrix<double, VecE::RowsAtCompileTime, VecE::RowsAtCompileTime>;
  const int n = static_cast<int>(e.size());
  VecE Q = VecE::Zero();
  MatE K = MatE::Zero();
  el.addForce(e, Q, &K, 1.0);
  ElementDerivatives d{Q, Eigen::VectorXd(n), K, Eigen::MatrixXd(n, n)};
  for (int j = 0; j < n; ++j) {
    VecE ep = e, em = e;
    ep[j] += h, em[j] -= h;
    d.grad[j] = (el.energy(ep) - el.energy(em)) / (2 * h);
    VecE Qp = VecE::Zero(), Qm = VecE::Zero();
    el.addForce(ep, Qp, nullptr, 1.0);
    el.addForce(em, Qm, nullptr, 1.0);
    d.hess.col(j) = -(Qp - Qm) / (2 * h);
  }
  return d;
}

}  // namespace flexmbd::test

namespace flexmbd::test {

// Runs an inline model; returns its rows with t first, and the run's result in r.
inline std::vector<std::vector<double>> runRows(const std::string& json, RunResult& r) {
  auto sim = build(json);
  std::vector<std::vector<double>> rows;
  r = sim->run([&](double t, const std::vector<double>& v) {
    rows.push_back(v);
    rows.back().insert(rows.back().begin(), t);
  });
  return rows;
}

// Complete elliptic integral of the first kind K(k), by the arithmetic-geometric mean (the
// large-amplitude pendulum's period is 4 sqrt(l/g) K(sin(theta0/2))).
inline double ellipticK(double k) {
  double a = 1.0, b = std::sqrt(1 - k * k);
  for (int i = 0; i < 30; ++i) {
    const double an = 0.5 * (a + b);
    b = std::sqrt(a * b);
    a = an;
  }
  return M_PI / (2 * a);
}

}  // namespace flexmbd::test
