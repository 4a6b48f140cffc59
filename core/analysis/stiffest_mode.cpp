#include "analysis/stiffest_mode.h"

#include <cmath>
#include <stdexcept>

#include "linalg/kkt_solver.h"

namespace flexmbd {

StiffestMode stiffestMode(Dae& dae, const State& s, const std::string& linear_solver,
                          int max_iterations) {
  const int n = dae.numCoordinates(), m = dae.numConstraints();
  dae.evaluate(s.t, s.q, s.v);
  // K alone (cM = 0, cK = 1, cC = 0); its product with [x; 0] is K x in the first n rows.
  dae.assembleKkt(s.a, s.lambda, KktCoefficients{0.0, 1.0, 0.0, 1.0});
  const SparseMatrix K = dae.kkt();
  // The KKT matrix of Eq. (9), factored once: solves M y + Phi_q^T mu = K x, Phi_q y = 0.
  dae.assembleKkt(s.a, s.lambda, KktCoefficients{1.0, 0.0, 0.0, 1.0});
  std::unique_ptr<KktSolver> solver = makeKktSolver(linear_solver);
  solver->analyze(dae.kkt(), dae.heldKktRows());
  if (!solver->factorize(dae.kkt()))
    throw std::runtime_error("singular KKT matrix at t = 0 (redundant constraints?)");
  // Start: a deterministic vector with every coordinate present, scaled per coordinate.
  Eigen::VectorXd x(n + m), y(n + m);
  for (int i = 0; i < n; ++i) x[i] = dae.coordinateScale()[i] * (1.0 + 0.37 * std::sin(1.3 * i + 0.5));
  x.tail(m).setZero();
  StiffestMode out;
  double previous = -1.0;
  int stable = 0;
  for (int it = 0; it < max_iterations; ++it) {
    y = K * x;
    y.tail(m).setZero();
    solver->solve(y);
    y.tail(m).setZero();
    const double nx = x.head(n).norm(), ny = y.head(n).norm();
    out.iterations = it + 1;
    if (!(nx > 0) || !std::isfinite(ny)) break;
    const double lambda = ny / nx;  // |omega^2| estimate
    out.omega = std::sqrt(lambda);
    if (ny == 0.0) break;
    stable = previous > 0 && std::abs(lambda - previous) < 1e-3 * lambda ? stable + 1 : 0;
    previous = lambda;
    x = y / ny;
    if (stable >= 3) {
      out.converged = true;
      break;
    }
  }
  return out;
}

}  // namespace flexmbd
