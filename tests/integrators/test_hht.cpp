// HHT and generalized-alpha (core/integrators/hht.h): the adaptive step (local position error
// estimate e = (1/12 + (gamma - 1/2)^2 / 4) h^3 a_dot, step controller) and the Newton matrix
// kept across steps (modified Newton), against exact references:
//  - the large-amplitude pendulum: period from the complete elliptic integral, x = 0 at a
//    quarter period, x = -x0 at a half (symmetry of the swing);
//  - a linear oscillator hit by a half-sine force pulse: the closed-form Duhamel integral;
//  - full Newton (a new matrix every iteration) as the reference of the modified Newton.
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <sstream>

#include "analysis/initial_conditions.h"
#include "integrators/hht.h"
#include "support/fixture.h"
#include "support/names.h"
#include "support/pendulum.h"

namespace flexmbd {
namespace {

using test::build;

std::string exact(double x) {
  std::ostringstream o;
  o << std::setprecision(17) << x;
  return o.str();
}

using test::ellipticK;

// Ball 1 m from a revolute about y, released at rest theta0 from the downward vertical;
// sensor: x of the ball. Period T = 4 sqrt(I_O / (m g L)) K(sin(theta0 / 2)), I_O = 1.001.
constexpr double kTheta0 = 2.5;
double pendulumPeriod() { return 4 * std::sqrt(1.001 / 9.81) * ellipticK(std::sin(kTheta0 / 2)); }

std::string pendulum(const std::string& solver) { return test::largePendulum(kTheta0, solver); }

// A 1 kg mass on a 100 N/m spring along x (anchored 100 m away: the force is exactly linear
// along the axis), no gravity, at rest at x = 1, hit by half-sine force pulses
// f sin(pi (t - t0) / tau) on [t0, t0 + tau) along x. Between and after the pulses the response
// is the sum of the pulses' Duhamel integrals for the undamped oscillator (omega = 10 rad/s,
// Omega = pi / tau), each, after its pulse,
//   f Omega (sin(omega (t - t0 - tau)) + sin(omega (t - t0))) / (omega (Omega^2 - omega^2)).
struct Pulse {
  double t0, tau, f;
};
constexpr double kOmega = 10.0;
double pulseResponse(const std::vector<Pulse>& pulses, double t) {
  double x = 0;
  for (const Pulse& p : pulses) {
    const double W = M_PI / p.tau;
    if (t >= p.t0 + p.tau)
      x += p.f * W * (std::sin(kOmega * (t - p.t0 - p.tau)) + std::sin(kOmega * (t - p.t0))) /
           (kOmega * (W * W - kOmega * kOmega));
  }
  return x;
}
bool duringAPulse(const std::vector<Pulse>& pulses, double t) {
  for (const Pulse& p : pulses)
    if (t >= p.t0 && t < p.t0 + p.tau) return true;
  return false;
}

std::string oscillator(const std::vector<Pulse>& pulses, const std::string& solver) {
  std::string value;
  for (const Pulse& p : pulses)
    value += (value.empty() ? "" : " + ") + std::string("(t >= ") + exact(p.t0) + " && t < " +
             exact(p.t0 + p.tau) + " ? " + exact(p.f) + " * sin(" + exact(M_PI / p.tau) +
             " * (t - " + exact(p.t0) + ")) : 0)";
  return R"J({"gravity": [0, 0, 0],
    "bodies": [{"name": "m", "type": "rigid", "mass": 1.0, "inertia": [0.01, 0.01, 0.01],
                "position": [1, 0, 0]}],
    "forces": [{"name": "s", "type": "spring_damper", "a": {"body": "m"},
                "b": {"body": "ground", "point": [-99, 0, 0]}, "stiffness": 100, "free_length": 100},
               {"name": "kick", "type": "point_force", "at": {"body": "m"}, "direction": [1, 0, 0],
                "value": ")J" + value + R"J("}],
    "sensors": [{"name": "p", "type": "position", "at": {"body": "m"}, "component": "x"}],
    "solver": )J" + solver + "}";
}

// An impact-like 5 ms pulse of 100 N at t = 0, then 2 s (3 periods) of free oscillation of
// 3.2 cm amplitude.
const std::vector<Pulse> kKick = {{0.0, 0.005, 100.0}};

struct Rows {
  RunResult r;
  std::vector<double> t, x;
};

Rows run(const std::string& json) {
  auto sim = build(json);
  Rows out;
  out.r = sim->run([&](double t, const std::vector<double>& v) {
    out.t.push_back(t);
    out.x.push_back(v[0]);
  });
  return out;
}

class HhtSchemes : public ::testing::TestWithParam<std::string> {};

TEST_P(HhtSchemes, AdaptiveErrorFallsWithRtol) {
  // One period of the large pendulum, sampled every quarter period: x = x0, 0, -x0, 0, x0
  // (exact). The largest error falls in proportion to rtol (error per unit step control of a
  // second-order method: sqrt(10) more sub-steps per decade). Measured (hht): rtol 1e-4, 1e-6,
  // 1e-8: errors 3.9e-5, 1.2e-6, 2.4e-8 in 1425, 14190, 141924 sub-steps, 5 to 7 rejected
  // (generalized-alpha 3.3e-5, 1.0e-6, 2.0e-8). Before the shared stepper (error per step,
  // RMS norm): 1.9e-2, 7.5e-4, 3.1e-5 in 106, 456, 2090 steps.
  const double T = pendulumPeriod(), x0 = std::sin(kTheta0);
  const double reference[5] = {x0, 0.0, -x0, 0.0, x0};
  const char* rtols[3] = {"1e-4", "1e-6", "1e-8"};
  double errors[3];
  long steps[3];
  for (int k = 0; k < 3; ++k) {
    const Rows r = run(pendulum(R"({"integrator": ")" + GetParam() + R"(", "t_end": )" +
                               exact(T) + R"(, "step": 1e-3, "output_step": )" + exact(T / 4) +
                               R"(, "rtol": )" + rtols[k] + "}"));
    ASSERT_EQ(r.r.status, "ok") << r.r.error;
    ASSERT_EQ(r.x.size(), 5u);
    errors[k] = 0;
    for (int i = 0; i < 5; ++i) errors[k] = std::max(errors[k], std::abs(r.x[i] - reference[i]));
    steps[k] = r.r.stats.steps;
    std::cout << "  " << GetParam() << " rtol " << rtols[k] << ": error " << errors[k] << ", "
              << steps[k] << " steps, " << r.r.stats.rejected << " rejected\n";
  }
  EXPECT_LT(errors[1], errors[0] / 10);
  EXPECT_LT(errors[2], errors[1] / 10);
  EXPECT_LT(errors[2], 1e-7);
  EXPECT_GT(steps[2], steps[1]);
  EXPECT_GT(steps[1], steps[0]);
}

TEST_P(HhtSchemes, AdaptiveTakesFewerStepsThanAFixedStepOfEqualAccuracy) {
  // The kick: the adaptive step resolves the 5 ms pulse and then grows to what the 1.6 Hz
  // oscillation needs; a fixed step must resolve the pulse throughout. Error: the largest
  // |x - x_exact| at the 0.05 s outputs after the pulse (Duhamel integral). Measured (hht):
  // rtol 1e-7: 373 steps (14 rejected), 3.0e-4; fixed 5e-4: 4004 steps, 2.8e-4; fixed 1e-3:
  // 2004 steps, 1.2e-3 (generalized-alpha alike).
  auto maxError = [](const Rows& r) {
    double e = 0;
    for (std::size_t i = 0; i < r.t.size(); ++i)
      if (r.t[i] >= kKick[0].t0 + kKick[0].tau)
        e = std::max(e, std::abs(r.x[i] - 1.0 - pulseResponse(kKick, r.t[i])));
    return e;
  };
  const std::string common = R"("integrator": ")" + GetParam() + R"(", "t_end": 2, "output_step": 0.05)";
  const Rows adaptive = run(oscillator(kKick, "{" + common + R"(, "step": 1e-4, "rtol": 1e-4})"));
  const Rows fixed = run(oscillator(kKick, "{" + common + R"(, "step": 5e-4})"));
  ASSERT_EQ(adaptive.r.status, "ok") << adaptive.r.error;
  ASSERT_EQ(fixed.r.status, "ok") << fixed.r.error;
  const double ea = maxError(adaptive), ef = maxError(fixed);
  EXPECT_LT(ea, 1.5 * ef);
  EXPECT_LT(ea, 1e-3);  // of the 3.2 cm amplitude
  EXPECT_LT(adaptive.r.stats.steps, fixed.r.stats.steps / 5);
  std::cout << "  adaptive: " << adaptive.r.stats.steps << " steps (" << adaptive.r.stats.rejected
            << " rejected), error " << ea << "; fixed: " << fixed.r.stats.steps << " steps, error "
            << ef << "\n";
  // One row per output step, at the output times.
  ASSERT_EQ(adaptive.t.size(), 41u);
  EXPECT_DOUBLE_EQ(adaptive.t.back(), 2.0);
}

TEST(HhtAdaptive, StepGrowsInSmoothPhasesAndShrinksOnASharpEvent) {
  // The kick at t = 0, free oscillation, a second pulse (50 ms, -40 N) at t = 1; output every
  // 0.05 s. From the first sub-step of 0.1 ms the step grows in the free oscillation, and
  // shrinks at the second pulse, whose onset rejects a step. Reference at the outputs: the
  // Duhamel integrals. Measured (error per unit step over each 0.05 s call): sub-steps >= 3.2
  // ms and <= 15 per output step in (0.7, 1.0], 105 in (1.0, 1.05] ending at 0.37 ms; 19
  // rejected, 10 of them after t = 1; error 9.4e-5.
  const std::vector<Pulse> pulses = {{0.0, 0.005, 100.0}, {1.0, 0.05, -40.0}};
  auto sim = build(oscillator(pulses, R"({"t_end": 1})"));
  IntegratorOptions o;
  o.rtol = 1e-6;
  o.initial_step = 1e-4;
  Hht hht(o);
  ASSERT_TRUE(hht.adaptive());
  State s;
  consistentInitialConditions(sim->system(), s, "klu");
  hht.initialize(sim->system(), s);
  const double H = 0.05;
  long smooth = 0, onset = 0, rejected_before = 0;
  double h_smooth = 1, h_onset = 0, error = 0;
  for (int k = 1; k <= 30; ++k) {
    const double t_expected = s.t + H;
    const long before = hht.stats().steps;
    if (k == 21) rejected_before = hht.stats().rejected;
    hht.step(sim->system(), s, H);
    ASSERT_EQ(s.t, t_expected);  // lands exactly on the output time
    const long sub = hht.stats().steps - before;
    if (k >= 15 && k <= 20) {  // t in (0.7, 1.0]: free oscillation
      smooth = std::max(smooth, sub);
      h_smooth = std::min(h_smooth, hht.lastSubStep());
    }
    if (k == 21) {  // (1.0, 1.05]: the second pulse's onset
      onset = sub;
      h_onset = hht.lastSubStep();
    }
    if (!duringAPulse(pulses, s.t))
      error = std::max(error, std::abs(s.q[0] - 1.0 - pulseResponse(pulses, s.t)));
  }
  const IntegratorStats st = hht.stats();
  std::cout << "  sub-steps >= " << h_smooth << " s and <= " << smooth << " per output step in "
            << "(0.7, 1.0], " << onset << " in (1.0, 1.05] ending at " << h_onset << " s; "
            << st.rejected << " rejected, " << st.rejected - rejected_before
            << " after t = 1; error " << error << "\n";
  EXPECT_GT(h_smooth, 20 * o.initial_step);  // grew in the free oscillation
  EXPECT_GE(onset, 2 * smooth);              // shrank at the second pulse
  EXPECT_LT(h_onset, h_smooth / 2);
  EXPECT_GT(st.rejected, rejected_before);   // whose onset rejected a step
  EXPECT_LT(error, 2e-3);                    // of a 3 cm amplitude
}

TEST(HhtAdaptive, FailsClearlyWhenTheToleranceCannotBeMet) {
  // A prescribed position that jumps by 1 cm at t = 0.0123 s: the index-3 step makes the
  // acceleration ~ jump / (beta h^2), so the estimated position error, ~ jump, does not fall
  // with h and the sub-step shrinks to the floor.
  const Rows r = run(R"J({"gravity": [0, 0, 0],
    "bodies": [{"name": "c", "type": "rigid", "mass": 1, "inertia": [0.1, 0.1, 0.1]}],
    "joints": [{"name": "slide", "type": "prismatic", "axis": [1, 0, 0], "a": {"body": "c"}, "b": {"body": "ground"}},
               {"name": "drive", "type": "motion", "dof": "x", "value": "t < 0.0123 ? 0 : 0.01",
                "a": {"body": "c"}, "b": {"body": "ground"}}],
    "sensors": [{"name": "p", "type": "position", "at": {"body": "c"}, "component": "x"}],
    "solver": {"integrator": "hht", "t_end": 0.1, "step": 1e-3, "rtol": 1e-6}})J");
  EXPECT_EQ(r.r.status, "failed");
  EXPECT_NE(r.r.error.find("sub-step below"), std::string::npos) << r.r.error;
  EXPECT_NE(r.r.error.find("cannot be met"), std::string::npos) << r.r.error;
  EXPECT_NEAR(r.r.t, 0.0123, 1e-3) << r.r.error;
}

// The 8-element ANCF cable pendulum (models/flexible-pendulum.json) over 0.1 s in steps of h
// with the given Newton matrix policy; fixed or adaptive (rtol, output steps of 2e-4 s).
struct NewtonRun {
  IntegratorStats stats;
  Eigen::VectorXd q, v;
};
NewtonRun newtonRun(Hht::Scheme scheme, Hht::NewtonMatrix policy, double rtol, double h = 2e-4) {
  auto sim = build(test::readModel("flexible-pendulum.json"));
  IntegratorOptions o;
  o.rtol = rtol;
  o.initial_step = h;
  Hht hht(o, scheme);
  hht.setNewtonMatrix(policy);
  State s;
  consistentInitialConditions(sim->system(), s, "klu");
  hht.initialize(sim->system(), s);
  const int steps = static_cast<int>(std::lround(0.1 / h));
  for (int k = 0; k < steps; ++k) hht.step(sim->system(), s, h);
  return {hht.stats(), s.q, s.v};
}

TEST(HhtModifiedNewton, FewerFactorizationsAndTheAnswerOfFullNewton) {
  // Reference: full Newton (a new matrix every iteration). Kept across steps, the matrix is
  // factored 24 to 34 times in 500 steps (full: 1000) for 5 % more iterations, and the state is
  // the same to the Newton tolerance: positions within 500 steps times 1e-8 (measured 2e-7);
  // velocities (which the stiff cable modes change by omega dq) by much less than the step's
  // own error, full Newton at h against full Newton at h / 8 (measured 3.5e-4 to 6e-4 against
  // 4.4e-2 to 5.3e-2).
  for (const auto scheme : {Hht::Scheme::Hht, Hht::Scheme::GeneralizedAlpha}) {
    const NewtonRun fine = newtonRun(scheme, Hht::NewtonMatrix::EveryIteration, 0.0, 2.5e-5);
    for (const double rtol : {0.0, 1e-6}) {
      const NewtonRun full = newtonRun(scheme, Hht::NewtonMatrix::EveryIteration, rtol);
      const NewtonRun kept = newtonRun(scheme, Hht::NewtonMatrix::AcrossSteps, rtol);
      const std::string what = std::string(scheme == Hht::Scheme::Hht ? "hht" : "generalized-alpha") +
                               " rtol " + std::to_string(rtol);
      EXPECT_EQ(full.stats.factorizations, full.stats.newton_iterations) << what;
      // A fixed step asks the kept matrix for a hundredth of the tolerance (hht.cpp,
      // kStaleMarginFixed): more iterations, each an evaluation and a solve only.
      EXPECT_LT(kept.stats.factorizations, kept.stats.steps / (rtol > 0 ? 5 : 3)) << what;
      EXPECT_LT(kept.stats.newton_iterations, (rtol > 0 ? 1.25 : 1.8) * full.stats.newton_iterations)
          << what;
      EXPECT_LT((kept.q - full.q).lpNorm<Eigen::Infinity>(), 500 * 1e-8) << what;
      EXPECT_LT((kept.v - full.v).lpNorm<Eigen::Infinity>(),
                0.05 * (full.v - fine.v).lpNorm<Eigen::Infinity>())
          << what;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Both, HhtSchemes, ::testing::Values("hht", "generalized-alpha"),
                         [](const auto& info) { return test::testName(info.param); });

}  // namespace
}  // namespace flexmbd
