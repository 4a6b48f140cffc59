// The adaptive (variable-step, variable-order) mode of abm-pece, against exact references:
//  - large-amplitude pendulum: quarter-period values from the complete elliptic integral;
//  - a linear spring-mass oscillator: x(t) = 1 + 0.01 cos(10 t) (exact);
//  - the conservative double pendulum: energy and constraints exactly invariant, and a
//    converged rk45 run (rtol 1e-11) as the trajectory reference.
// The fixed-step mode is covered by tests/integrators/test_integrators.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <sstream>

#include "analysis/initial_conditions.h"
#include "integrators/abm_pece.h"
#include "support/fixture.h"
#include "support/pendulum.h"

namespace flexmbd {
namespace {

using test::build;

std::string num(double x) {
  std::ostringstream o;
  o << std::setprecision(17) << x;
  return o.str();
}

using test::ellipticK;

// Ball 1 m from a revolute about y, released at rest theta0 = 2.5 rad (143 degrees) from the
// downward vertical; I_O = I_cm + m L^2 = 1.001 kg m^2. Exact period (elliptic integral):
// T = 4 sqrt(I_O / (m g L)) K(sin(theta0 / 2)); at t = i T / 4 the ball's x is
// sin(theta0), 0, -sin(theta0), 0, ... (turning points and bottom passages).
constexpr double kTheta0 = 2.5;
const double kPeriod = 4 * std::sqrt(1.001 / 9.81) * ellipticK(std::sin(kTheta0 / 2));

double pendulumX(int quarter) {
  const int i = quarter % 4;
  return i == 0 ? std::sin(kTheta0) : i == 2 ? -std::sin(kTheta0) : 0.0;
}

std::string pendulum(const std::string& solver) {
  return test::largePendulum(kTheta0, R"({"integrator": "abm-pece", "t_end": )" +
                                          num(3 * kPeriod) + R"(, "output_step": )" +
                                          num(kPeriod / 4) + ", " + solver + "}");
}

// Three periods of the pendulum through Simulation: the largest |x - exact| at the quarter
// periods (the output times).
double pendulumError(const std::string& solver, RunResult& r) {
  auto sim = build(pendulum(solver));
  double err = 0;
  int quarter = 0;
  r = sim->run([&](double, const std::vector<double>& v) {
    err = std::max(err, std::abs(v[0] - pendulumX(quarter++)));
  });
  EXPECT_EQ(r.status, "ok") << r.error;
  EXPECT_EQ(quarter, 13);
  return err;
}

// The same, with the integrator driven directly (to read its order statistics).
struct DirectRun {
  double err = 0;
  IntegratorStats stats;
  std::array<long, AbmPece::kMaxOrder + 1> orders{};
};

DirectRun pendulumDirect(double rtol, double initial_step) {
  auto sim = build(pendulum("\"step\": 1e-3"));
  State s;
  consistentInitialConditions(sim->system(), s, "klu");
  IntegratorOptions o;
  o.rtol = rtol;
  o.initial_step = initial_step;
  AbmPece abm(o);
  EXPECT_TRUE(abm.adaptive());
  abm.initialize(sim->system(), s);
  DirectRun run;
  for (int quarter = 1; quarter <= 12; ++quarter) {
    abm.step(sim->system(), s, kPeriod / 4);
    run.err = std::max(run.err, std::abs(s.q[0] - pendulumX(quarter)));  // q[0]: the ball's x
  }
  run.stats = abm.stats();
  run.orders = abm.orderCounts();
  return run;
}

TEST(AbmPeceAdaptive, PendulumErrorFollowsTheTolerance) {
  // Each sub-step's local error is held at rtol (L = 1 m: atol = rtol m), so after N
  // sub-steps the error is of the order of N rtol (measured: 1.6, 0.8, 0.3 N rtol).
  // Tighter rtol, proportionally smaller error (measured factors 120 and 140 per 100x).
  const double rtols[3] = {1e-6, 1e-8, 1e-10};
  double errors[3];
  for (int k = 0; k < 3; ++k) {
    RunResult r;
    errors[k] = pendulumError("\"step\": 1e-3, \"rtol\": " + num(rtols[k]), r);
    EXPECT_LT(errors[k], 5 * r.stats.steps * rtols[k]) << "rtol " << rtols[k];
    EXPECT_DOUBLE_EQ(r.step, kPeriod / 4);  // one call per output step
  }
  EXPECT_LT(errors[1], errors[0] / 30);
  EXPECT_LT(errors[2], errors[1] / 30);
}

TEST(AbmPeceAdaptive, FarFewerStepsThanFixedStepAtBetterAccuracy) {
  // Fixed step T / 1600 (AB4-AM4): 4800 steps, error measured 4.5e-8. Adaptive at rtol 3e-11,
  // started with a sub-step of 0.1 s that is far too large: measured 1260 sub-steps (5
  // rejected, the first attempts), error 8.5e-9, order 7 taking all but 14 sub-steps.
  RunResult fixed;
  const double fixed_err = pendulumError("\"step\": " + num(kPeriod / 1600), fixed);
  EXPECT_EQ(fixed.stats.steps, 4800);
  EXPECT_EQ(fixed.stats.rejected, 0);
  const DirectRun adaptive = pendulumDirect(3e-11, 0.1);
  EXPECT_LT(adaptive.err, fixed_err / 2);
  EXPECT_LT(adaptive.stats.steps, fixed.stats.steps / 3);
  EXPECT_GT(adaptive.stats.rejected, 0);
  EXPECT_GT(adaptive.orders[6] + adaptive.orders[7], adaptive.stats.steps / 2);
  long counted = 0;
  for (long c : adaptive.orders) counted += c;
  EXPECT_EQ(counted, adaptive.stats.steps);
}

// The double pendulum of models/, with solver overrides.
std::vector<std::vector<double>> doublePendulum(const std::string& integrator, double rtol,
                                                double t_end, RunResult& r) {
  std::string json = test::readModel("double-pendulum.json");
  EXPECT_TRUE(io::applyOverrides(json, {{"solver.integrator", "\"" + integrator + "\""},
                                        {"solver.rtol", num(rtol)},
                                        {"solver.t_end", num(t_end)},
                                        {"solver.output_step", "0.01"}})
                  .empty());
  std::vector<std::vector<double>> rows;
  auto sim = build(json);
  r = sim->run([&](double, const std::vector<double>& v) { rows.push_back(v); });
  EXPECT_EQ(r.status, "ok") << r.error;
  return rows;
}

TEST(AbmPeceAdaptive, DoublePendulumMatchesAConvergedRk45Run) {
  // Reference: rk45 at rtol 1e-11 (converged: it differs from rk45 at rtol 1e-10 by 8e-10 m).
  // Tip position every 0.01 s over the first 2 s (the motion is chaotic later). Measured
  // errors 5.4e-6, 2.5e-8, 3.8e-10 m at rtol 1e-6, 1e-8, 1e-10.
  RunResult r;
  const auto ref = doublePendulum("rk45", 1e-11, 2.0, r);
  double previous = 1.0;
  for (double rtol : {1e-6, 1e-8, 1e-10}) {
    const auto rows = doublePendulum("abm-pece", rtol, 2.0, r);
    ASSERT_EQ(rows.size(), ref.size());
    double err = 0;
    for (std::size_t i = 0; i < rows.size(); ++i)
      for (int c = 0; c < 3; ++c) err = std::max(err, std::abs(rows[i][c] - ref[i][c]));
    EXPECT_LT(err, 30 * rtol) << "rtol " << rtol;
    EXPECT_LT(err, previous / 30) << "rtol " << rtol;
    previous = err;
  }
}

TEST(AbmPeceAdaptive, DoublePendulumKeepsEnergyAndConstraintsOverALongRun) {
  // Reference: exact conservation (no damping, no external work) over 30 s, about 20 swings.
  // Measured at rtol 1e-8: 5500 sub-steps, energy within 5e-7 of the largest kinetic energy.
  // Columns: tip.x,y,z, e.kinetic, e.potential, e.strain, e.total, c.position, c.velocity.
  RunResult r;
  const auto rows = doublePendulum("abm-pece", 1e-8, 30.0, r);
  double e_max = 0, k_max = 0, c_pos = 0, c_vel = 0;
  const double e0 = rows[0][6];
  for (const auto& row : rows) {
    e_max = std::max(e_max, std::abs(row[6] - e0));
    k_max = std::max(k_max, row[3]);
    c_pos = std::max(c_pos, row[7]);
    c_vel = std::max(c_vel, row[8]);
  }
  EXPECT_GT(k_max, 10.0);  // it did swing (about 19 J of potential energy released)
  EXPECT_LT(e_max / k_max, 1e-5);
  // Projection tolerance (solver.tolerance) 1e-8 on each of the 10 equations of Phi; the
  // sensor gives the 2-norm. Velocities are projected after every sub-step.
  EXPECT_LT(c_pos, std::sqrt(10.0) * 1e-8);
  EXPECT_LT(c_vel, 1e-8);
}

// 1 kg on a 100 m spring (k = 100 N/m, no gravity) along x, displaced 1 cm: the motion stays
// on the spring's axis, so x(t) = 1 + 0.01 cos(10 t) exactly.
const char* kOscillator = R"({"gravity": [0, 0, 0],
  "bodies": [{"name": "m", "type": "rigid", "mass": 1.0, "inertia": [0.01, 0.01, 0.01],
              "position": [1.01, 0, 0]}],
  "forces": [{"name": "s", "type": "spring_damper", "a": {"body": "m"},
              "b": {"body": "ground", "point": [-99, 0, 0]}, "stiffness": 100,
              "free_length": 100.0}],
  "solver": {"t_end": 1, "integrator": "abm-pece", "step": 1e-3}})";

TEST(AbmPeceAdaptive, CallsLandExactlyOnTheRequestedTimes) {
  // Irregular call lengths, from 1e-5 s (far below the sub-step the tolerance allows) to
  // 0.7 s (many sub-steps): every call ends at t + H, where the state matches the exact
  // solution (measured over these 5.4 s at rtol 1e-9: 4e-8 m, 4e-7 m/s).
  auto sim = build(kOscillator);
  State s;
  consistentInitialConditions(sim->system(), s, "klu");
  IntegratorOptions o;
  o.rtol = 1e-9;
  o.initial_step = 1e-3;
  AbmPece abm(o);
  abm.initialize(sim->system(), s);
  const double calls[] = {1e-5, 0.7, 0.013, 0.25, 1e-4, 0.5, 0.0371, 0.3};
  double t = 0;
  for (int i = 0; i < 24; ++i) {
    const double H = calls[i % 8];
    const double expected = s.t + H;
    abm.step(sim->system(), s, H);
    ASSERT_EQ(s.t, expected) << "call " << i;
    t += H;
    EXPECT_NEAR(s.q[0], 1 + 0.01 * std::cos(10 * t), 1e-7) << "t = " << t;
    EXPECT_NEAR(s.v[0], -0.1 * std::sin(10 * t), 1e-6) << "t = " << t;
  }
  // An outside change of the state restarts the history at order 1.
  const long order1 = abm.orderCounts()[1];
  s.v[0] += 1e-3;
  abm.step(sim->system(), s, 0.1);
  EXPECT_GT(abm.orderCounts()[1], order1);
}

TEST(AbmPeceAdaptive, ToleranceBelowDoublePrecisionFailsWithAClearMessage) {
  auto sim = build(kOscillator);
  State s;
  consistentInitialConditions(sim->system(), s, "klu");
  IntegratorOptions o;
  o.rtol = 1e-17;
  AbmPece abm(o);
  abm.initialize(sim->system(), s);
  try {
    abm.step(sim->system(), s, 0.1);
    FAIL() << "no StepFailure";
  } catch (const StepFailure& e) {
    EXPECT_NE(std::string(e.what()).find("below what double precision resolves"),
              std::string::npos)
        << e.what();
  }
}

TEST(AbmPeceAdaptive, SingularForceFailsWithAClearMessage) {
  // A free 1 kg body pushed by F = 1 / (1 - t) N: x_ddot is unbounded as t -> 1 s, so no
  // sub-step meets the tolerance there; the run must stop just before t = 1 s and say why.
  const std::string json = R"J({"gravity": [0, 0, 0],
    "bodies": [{"name": "m", "type": "rigid", "mass": 1.0, "inertia": [0.01, 0.01, 0.01]}],
    "forces": [{"name": "f", "type": "point_force", "at": {"body": "m"}, "direction": [1, 0, 0],
                "value": "1 / (1 - t)"}],
    "solver": {"t_end": 2, "integrator": "abm-pece", "step": 1e-3, "rtol": 1e-6,
               "output_step": 0.1}})J";
  auto sim = build(json);
  const RunResult r = sim->run([](double, const std::vector<double>&) {});
  EXPECT_EQ(r.status, "failed");
  EXPECT_NE(r.error.find("abm-pece step from t = 0.9999"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("sub-step below"), std::string::npos) << r.error;
  EXPECT_GT(r.stats.rejected, 0);
}

TEST(AbmPeceAdaptive, AdaptiveOnlyWithRtol) {
  IntegratorOptions o;
  EXPECT_FALSE(AbmPece(o).adaptive());  // rtol = 0: the fixed-step AB4-AM4 of every call
  o.rtol = 1e-6;
  EXPECT_TRUE(AbmPece(o).adaptive());
}

}  // namespace
}  // namespace flexmbd
