// The assembled equations of a compiled model as integrators see them (assembly/dae.h), with
// its initial state: the one place tests reach them through, so that a change in how the
// model and its data are held is adapted here. And a finite-difference check of the Dae's
// Jacobians at any state.
#pragma once

#include <gtest/gtest.h>

#include "assembly/dae.h"
#include "support/fixture.h"

namespace flexmbd::test {

struct DaeAtStart {
  Dae& dae;
  Eigen::VectorXd q0, v0;  // the model's initial coordinates and velocities
};

inline DaeAtStart daeOf(Simulation& sim) {
  Eigen::VectorXd q, v;
  initialState(sim.compiledModel(), q, v);
  return {sim.system(), q, v};
}

// Checks the assembled K = d(M a + Phi_q^T lambda - Q)/dq, C = -dQ/dv and Phi_q (and its
// transpose) of kkt() against central differences of the residual and of Phi at (t, q, v),
// with a and lambda given. Reference: the residual functions themselves.
inline void checkDaeJacobians(Dae& dae, double t, const Eigen::VectorXd& q,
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
}

}  // namespace flexmbd::test
