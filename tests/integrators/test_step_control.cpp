// The shared adaptive stepper (core/integrators/step_control.h): the max norm and its weights,
// sub-steps that land on each call's end, the failure below the smallest sub-step, and
// tolerance proportionality of every integrator against exact references:
//  - the large-amplitude pendulum, x(t) = sin(theta(t)) with theta(t) =
//    2 asin(k sn(K(k) - w0 t, k)), k = sin(theta0 / 2), w0 = sqrt(m g L / I_O) (Jacobi's
//    elliptic sn: the exact solution of the undamped pendulum released at rest);
//  - a seed scene with many still coordinates (6.1 with ANCF beams), against a run at a
//    tolerance 100 times tighter.
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <sstream>

#include "integrators/step_control.h"
#include "support/fixture.h"
#include "support/names.h"
#include "support/pendulum.h"

namespace flexmbd {
namespace {

using test::build;

// Jacobi's sn(u, k) by the arithmetic-geometric mean (Abramowitz & Stegun 16.4.3).
double jacobiSn(double u, double k) {
  constexpr int kLevels = 12;
  double a[kLevels + 1], c[kLevels + 1];
  a[0] = 1.0;
  double b = std::sqrt(1 - k * k);
  c[0] = k;
  int n = 0;
  while (n < kLevels && std::abs(c[n]) > 1e-16) {
    a[n + 1] = 0.5 * (a[n] + b);
    c[n + 1] = 0.5 * (a[n] - b);
    b = std::sqrt(a[n] * b);
    ++n;
  }
  double phi = std::ldexp(1.0, n) * a[n] * u;
  for (int j = n; j > 0; --j) phi = 0.5 * (phi + std::asin(c[j] / a[j] * std::sin(phi)));
  return std::sin(phi);
}

constexpr double kTheta0 = 2.5;  // rad, release angle from the downward vertical
constexpr double kIO = 1.001;    // kg m^2, inertia about the pivot (1 kg at 1 m + 0.001)

double exactX(double t) {
  const double k = std::sin(kTheta0 / 2), w0 = std::sqrt(9.81 / kIO);
  const double theta = 2 * std::asin(k * jacobiSn(test::ellipticK(k) - w0 * t, k));
  return std::sin(theta);
}

std::string number(double x) {
  std::ostringstream o;
  o << std::setprecision(17) << x;
  return o.str();
}

std::string pendulum(const std::string& integrator, double rtol) {
  return test::largePendulum(kTheta0, R"({"t_end": 3.0, "integrator": ")" + integrator +
                                          R"(", "step": 1e-3, "output_step": 0.25, "rtol": )" +
                                          number(rtol) + "}");
}

TEST(ErrorNorm, IsTheLargestWeightedComponent) {
  // Weights atol_i + rtol max(|y0_i|, |y1_i|), atol_i = rtol scale_i by default.
  IntegratorOptions o;
  o.rtol = 1e-3;
  ErrorNorm norm;
  norm.initialize(Eigen::Vector3d(1, 1, 0.1), o);
  const Eigen::Vector3d y0(0, 10, 0), y1(0, -20, 0);
  // Weights: 1e-3, 1e-3 + 2e-2, 1e-4.
  EXPECT_DOUBLE_EQ(norm(Eigen::Vector3d(5e-4, 0, 0), y0, y1), 0.5);
  EXPECT_DOUBLE_EQ(norm(Eigen::Vector3d(5e-4, 2.1e-2, 0), y0, y1), 1.0);
  EXPECT_DOUBLE_EQ(norm(Eigen::Vector3d(0, 0, 3e-4), y0, y1), 3.0);
  EXPECT_TRUE(std::isinf(norm(Eigen::Vector3d(NAN, 0, 0), y0, y1)));
  o.atol = 1e-6;  // a given atol replaces the scales
  norm.initialize(Eigen::Vector3d(1, 1, 0.1), o);
  EXPECT_DOUBLE_EQ(norm(Eigen::Vector3d(0, 0, 1e-6), y0, y1), 1.0);
}

// A fake integrator whose error is (hs / h0)^2: the stepper must settle on sub-steps near h0.
class Quadratic final : public SubStepper {
 public:
  explicit Quadratic(double h0) : h0_(h0) {}
  double attemptSubStep(Dae&, State& s, double hs, double t1) override {
    ++attempts;
    if (fail) return INFINITY;
    s.q[0] += hs;  // integrates dq/dt = 1
    s.t = t1;
    return (hs / h0_) * (hs / h0_);
  }
  double acceptSubStep(const State&, double hs, double err) override {
    return hs * rule.accepted(err);
  }
  double rejectSubStep(double hs, double err) override { return hs * rule.rejected(err); }
  std::string failure() const override { return "told to fail"; }
  StepRule rule{0.5, 2.0, 0.2, true};
  int attempts = 0;
  bool fail = false;

 private:
  double h0_;
};

// The stepper only passes the Dae through.
class NoDae final : public Dae {
 public:
  int numCoordinates() const override { return 1; }
  int numConstraints() const override { return 0; }
  void evaluate(double, const Eigen::VectorXd&, const Eigen::VectorXd&) override {}
  const Eigen::VectorXd& Q() const override { return z_; }
  const Eigen::VectorXd& phi() const override { return z_; }
  const Eigen::VectorXd& phiT() const override { return z_; }
  const Eigen::VectorXd& gamma() const override { return z_; }
  void massTimes(const Eigen::VectorXd&, Eigen::VectorXd&) override {}
  void constraintJacobianTimes(const Eigen::VectorXd&, Eigen::VectorXd&) override {}
  void constraintForces(const Eigen::VectorXd&, Eigen::VectorXd&) override {}
  void assembleKkt(const Eigen::VectorXd&, const Eigen::VectorXd&,
                   const KktCoefficients&) override {}
  const SparseMatrix& kkt() const override { return kkt_; }
  const Eigen::VectorXd& coordinateScale() const override { return z_; }

 private:
  Eigen::VectorXd z_;
  SparseMatrix kkt_;
};

TEST(AdaptiveStepper, EqualSubStepsLandExactlyOnEachCallsEnd) {
  // Exact: dq/dt = 1 gives q = t; sub-steps within h0 = 0.013 once settled, so an output step
  // of 0.1 takes ceil(0.1 / 0.013) = 8 equal sub-steps.
  NoDae dae;
  State s;
  s.q = s.v = s.a = Eigen::VectorXd::Zero(1);
  Quadratic m(0.013);
  AdaptiveStepper stepper;
  stepper.initialize(s, 1e-4);
  IntegratorStats stats;
  for (int k = 1; k <= 20; ++k) {
    const double t_end = s.t + 0.1;
    stepper.advance(m, dae, s, 0.1, stats, "quadratic");
    EXPECT_EQ(s.t, t_end);  // exactly the call's end
    EXPECT_NEAR(s.t, 0.1 * k, 1e-14);
    EXPECT_NEAR(s.q[0], s.t, 1e-13);
  }
  // Settled: the rule's safety factor 0.9 and hold band [1, 1.2) keep the sub-step within
  // [0.81 h0, h0], so a call takes between ceil(0.1 / h0) = 8 and ceil(0.1 / 0.81 h0) = 10.
  const long before = stats.steps;
  stepper.advance(m, dae, s, 0.1, stats, "quadratic");
  EXPECT_GE(stats.steps - before, 8);
  EXPECT_LE(stats.steps - before, 10);
  EXPECT_LE(stepper.next(), 0.013);
}

TEST(AdaptiveStepper, FailsBelowTheSmallestSubStepSayingWhyAndWhen) {
  NoDae dae;
  State s;
  s.t = 2.0;
  s.q = s.v = s.a = Eigen::VectorXd::Zero(1);
  Quadratic m(0.01);
  m.fail = true;
  AdaptiveStepper stepper;
  stepper.initialize(s, 0.01);
  IntegratorStats stats;
  try {
    stepper.advance(m, dae, s, 0.1, stats, "quadratic");
    FAIL() << "no failure";
  } catch (const StepFailure& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("quadratic step from t = 2 s"), std::string::npos) << what;
    EXPECT_NE(what.find("sub-step below"), std::string::npos) << what;
    EXPECT_NE(what.find("told to fail"), std::string::npos) << what;
  }
  EXPECT_EQ(s.t, 2.0);  // the state of the failed step is restored
  EXPECT_GT(stats.rejected, 10);
}

struct Proportionality {
  std::string integrator;
  double bound;  // the stated constant: error <= bound * rtol * excursion
};
// Measured error / (rtol excursion) at rtol 1e-3 ... 1e-7 (3 s, outputs every 0.25 s):
//   hht 0.41 0.41 0.62 1.2 2.0;  generalized-alpha 0.34 0.31 0.49 0.85 1.3 (error per unit
//   step, 427 ... 41081 sub-steps, sqrt(10) more per decade: second order);
//   abm-pece 4.2 14 15 5.4 1.8;  rk45 3.8 6.4 11 2.0 1.2 (local extrapolation: the global
//   error is a few times the local tolerance, 24 ... 182 sub-steps).

class ToleranceProportionality : public ::testing::TestWithParam<Proportionality> {};

TEST_P(ToleranceProportionality, PendulumErrorFallsWithRtolAndStaysWithinAConstantTimesIt) {
  // Reference: the exact elliptic-function solution (header). Excursion of x: 2 sin(theta0).
  const double excursion = 2 * std::sin(kTheta0);
  double last = INFINITY;
  for (double rtol : {1e-3, 1e-4, 1e-5, 1e-6, 1e-7}) {
    auto sim = build(pendulum(GetParam().integrator, rtol));
    double err = 0.0;
    const RunResult r = sim->run([&](double t, const std::vector<double>& v) {
      err = std::max(err, std::abs(v[0] - exactX(t)));
    });
    ASSERT_EQ(r.status, "ok") << r.error;
    const double rel = err / excursion;
    std::cout << "  " << GetParam().integrator << " rtol " << rtol << ": error/excursion " << rel
              << " = " << rel / rtol << " rtol, " << r.stats.steps << " steps\n";
    EXPECT_LE(rel, GetParam().bound * rtol) << "rtol " << rtol;
    EXPECT_LT(rel, last) << "rtol " << rtol;
    last = rel;
  }
}

TEST(ToleranceProportionalityFlexible, SeedModalBeamErrorFallsWithRtol) {
  // The seed's 6.1 scene (models/seed-modal-beam.json: a modal beam held at both ends, driven
  // at mid-span), 0.5 s, mid-span deflection against generalized-alpha at a fixed 1e-5 s (its
  // error, from the run at 2e-5 s, 2e-7 of the excursion; docs/tradeoff.md). Most of its
  // coordinates barely move: before the shared stepper's max norm the error stayed 1.1e-3 of
  // the excursion from rtol 1e-3 to 1e-7. Measured now (generalized-alpha) at rtol 1e-5, 1e-6,
  // 1e-7: 3.6e-4, 7.1e-5, 8.6e-6 of the excursion (36, 71, 86 rtol: the 2 cm motion is 1/100 of
  // the span that sets the default atol).
  auto rows = [](const std::string& solver) {
    std::string json = test::readModel("seed-modal-beam.json");
    EXPECT_TRUE(io::applyOverrides(json, {{"solver", solver}}).empty());
    RunResult r;
    std::vector<std::vector<double>> out = test::runRows(json, r);
    EXPECT_EQ(r.status, "ok") << r.error;
    return out;
  };
  const auto ref = rows(R"({"t_end": 0.5, "step": 1e-5, "output_step": 1e-3})");
  double excursion = 0;
  for (const auto& row : ref) excursion = std::max(excursion, std::abs(row[1] - ref[0][1]));
  double last = INFINITY;
  for (double rtol : {1e-5, 1e-6, 1e-7}) {
    const auto run = rows(R"({"t_end": 0.5, "step": 1e-3, "output_step": 1e-3, "rtol": )" +
                          number(rtol) + "}");
    ASSERT_EQ(run.size(), ref.size());
    double err = 0;
    for (size_t k = 0; k < run.size(); ++k) err = std::max(err, std::abs(run[k][1] - ref[k][1]));
    const double rel = err / excursion;
    std::cout << "  6.1 modal, rtol " << rtol << ": error/excursion " << rel << " = "
              << rel / rtol << " rtol\n";
    EXPECT_LT(rel, last / 4) << "rtol " << rtol;
    EXPECT_LE(rel, 200 * rtol) << "rtol " << rtol;
    last = rel;
  }
}

INSTANTIATE_TEST_SUITE_P(Registered, ToleranceProportionality,
                         ::testing::Values(Proportionality{"hht", 5},
                                           Proportionality{"generalized-alpha", 5},
                                           Proportionality{"abm-pece", 30},
                                           Proportionality{"rk45", 30}),
                         [](const auto& info) { return test::testName(info.param.integrator); });

}  // namespace
}  // namespace flexmbd
