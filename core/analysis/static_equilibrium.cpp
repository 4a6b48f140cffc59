#include "analysis/static_equilibrium.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "linalg/kkt_solver.h"
#include "util/stop.h"

namespace flexmbd {

namespace {

// Largest diagonal magnitude of the top-left n x n block of the assembled KKT matrix.
double maxDiagonal(const SparseMatrix& A, int n) {
  double d = 0.0;
  for (int j = 0; j < n; ++j) d = std::max(d, std::abs(A.coeff(j, j)));
  return d;
}

struct Newton {
  SystemDae& sys;
  State& s;
  const StaticOptions& o;
  KktSolver& solver;
  StaticReport& report;
  VecX R, rhs, zero_a;

  // Smallest regularization tried: 1e-8 of the largest stiffness-to-mass diagonal ratio.
  double regularizationFloor() {
    const int n = sys.numCoordinates();
    sys.evaluate(s.t, s.q, s.v);
    sys.assembleKkt(zero_a, s.lambda, {0.0, 1.0, 0.0, 1.0});
    const double k = maxDiagonal(sys.kkt(), n);
    sys.assembleKkt(zero_a, s.lambda, {1.0, 0.0, 0.0, 1.0});
    const double m = maxDiagonal(sys.kkt(), n);
    return m > 0 ? 1e-8 * std::max(k, 1.0) / m : 0.0;
  }

  // Assembles and factors [K + mu M, Phi_q^T; Phi_q, 0], raising mu while it is singular.
  bool factor(double& mu, double floor) {
    for (int attempt = 0; attempt < 12; ++attempt) {
      sys.assembleKkt(zero_a, s.lambda, {mu, 1.0, 0.0, 1.0});
      ++report.factorizations;
      if (solver.factorize(sys.kkt())) return true;
      mu = mu == 0.0 ? floor : 100 * mu;
    }
    return false;
  }

  // Iterates at the current load factor; returns "" or why it failed. Plain Newton (mu = 0)
  // while the residual falls; where the tangent is singular or the residual grows, mu M is
  // added (Levenberg-Marquardt-like, in the mass metric) and the step is bounded.
  std::string solveLoadStep() {
    const int n = sys.numCoordinates(), m = sys.numConstraints();
    const double floor = regularizationFloor();
    double mu = 0.0, last = std::numeric_limits<double>::infinity();
    const int limit = 10 * o.max_iterations;
    for (int it = 0; it < limit; ++it) {
      checkStop();
      ++report.iterations;
      sys.evaluate(s.t, s.q, s.v);
      sys.constraintForces(s.lambda, R);
      rhs.head(n) = -(R - sys.Q());
      rhs.tail(m) = -sys.phi();
      if (!rhs.allFinite()) return "the residual became non-finite";
      const double res = rhs.norm();
      mu = res > last ? std::max(10 * mu, floor) : (mu < 10 * floor ? 0.0 : 0.1 * mu);
      last = res;
      if (!factor(mu, floor))
        return "singular tangent matrix (a free body or mechanism with no equilibrium?)";
      solver.solve(rhs);
      // Bounded step: at most 0.1 (1 + |q|) in any coordinate.
      const double dq = rhs.head(n).lpNorm<Eigen::Infinity>();
      const double bound = 0.1 * (1.0 + s.q.lpNorm<Eigen::Infinity>());
      const double scale = dq > bound ? bound / dq : 1.0;
      s.q += scale * rhs.head(n);
      s.lambda += scale * rhs.tail(m);
      const bool small =
          (rhs.head(n).array().abs() <=
           o.tolerance * (sys.coordinateScale().array() + s.q.array().abs())).all();
      if (scale == 1.0 && mu == 0.0 && small) return "";
    }
    return "Newton did not converge in " + std::to_string(limit) +
           " iterations (no equilibrium, or it lies too far from the start)";
  }
};

}  // namespace

StaticReport solveStatic(SystemDae& sys, State& s, const StaticOptions& o,
                         const std::function<void(double)>& onStep) {
  const int n = sys.numCoordinates(), m = sys.numConstraints();
  StaticReport report;
  auto solver = makeKktSolver(o.linear_solver);
  solver->analyze(sys.kkt(), sys.heldKktRows());
  Newton newton{sys, s, o, *solver, report, VecX::Zero(n), VecX::Zero(n + m), VecX::Zero(n)};
  s.v.setZero();
  s.a.setZero();
  for (int k = 1; k <= o.load_steps; ++k) {
    const double f = static_cast<double>(k) / o.load_steps;
    sys.data().load_factor = f;
    const std::string why = newton.solveLoadStep();
    if (!why.empty()) {
      sys.data().load_factor = 1.0;
      std::ostringstream msg;
      msg << "static equilibrium not found at load step " << k << " of " << o.load_steps
          << " (load factor " << f << "): " << why;
      throw std::runtime_error(msg.str());
    }
    onStep(f);
  }
  sys.data().load_factor = 1.0;
  return report;
}

}  // namespace flexmbd
