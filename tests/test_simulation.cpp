// The run facade: failures say why and when and keep the rows computed so far; cancel stops.
#include <gtest/gtest.h>

#include "integrators/integrator.h"
#include "support/fixture.h"

namespace flexmbd {
namespace {

// A 1 kg mass on a spring (1 m free length, stretched 1 cm) integrated with `integrator` at h.
std::string spring(double stiffness, const char* integrator, double h) {
  return R"J({"gravity": [0, 0, 0],
  "bodies": [{"name": "m", "type": "rigid", "mass": 1.0, "inertia": [0.01, 0.01, 0.01],
              "position": [1.01, 0, 0]}],
  "forces": [{"name": "s", "type": "spring_damper", "a": {"body": "m"},
              "b": {"body": "ground"}, "stiffness": )J" + std::to_string(stiffness) +
         R"J(, "free_length": 1.0}],
  "sensors": [{"name": "p", "type": "position", "at": {"body": "m"}, "component": "x"}],
  "solver": {"t_end": 1.0, "integrator": ")J" + integrator + R"J(", "step": )J" +
         std::to_string(h) + "}}";
}

// abm-pece past its stability limit (1e5 N/m, omega h = 1.6 at h = 5e-3): the energy grows
// for a few steps. And a stiff spring (1e9 N/m, omega h = 31.6 at h = 1e-3) for the implicit
// integrator's test.
const std::string kUnstable = spring(1e5, "abm-pece", 5e-3);
const std::string kStiff = spring(1e9, "hht", 1e-3);

TEST(Simulation, DivergenceStopsWithReasonTimeAndRowsKept) {
  auto sim = test::build(kUnstable);
  int rows = 0;
  const RunResult r = sim->run([&](double, const std::vector<double>&) { ++rows; });
  EXPECT_EQ(r.status, "failed");
  EXPECT_NE(r.error.find("at t = "), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("diverged"), std::string::npos) << r.error;
  EXPECT_GT(rows, 1);
  EXPECT_LT(r.t, 1.0);
}

TEST(Simulation, ImplicitIntegratorOnTheSameStiffSpringFailsLoudlyNotSilently) {
  // HHT is stable for linear problems at any step, but on this nonlinear spring at omega h =
  // 31.6 its Newton iteration finds the mirror solution (the mass jumps through the anchor to
  // x = -1, gaining energy). That is garbage: the energy check of a conservative model stops
  // it. Reference: the exact motion conserves energy (0.5 k 0.01^2 = 5e4 J).
  std::string json = kStiff;
  auto sim = test::build(json);
  const RunResult r = sim->run([](double, const std::vector<double>&) {});
  EXPECT_EQ(r.status, "failed");
  EXPECT_NE(r.error.find("energy of this conservative model rose"), std::string::npos) << r.error;
  // At omega h = 0.3 it runs to the end, its energy never rising.
  ASSERT_TRUE(io::applyOverrides(json, {{"solver.step", "1e-5"}, {"solver.t_end", "0.01"}}).empty());
  EXPECT_EQ(test::build(json)->run([](double, const std::vector<double>&) {}).status, "ok");
}

TEST(Simulation, CancelStopsTheRun) {
  auto sim = test::build(test::readModel("double-pendulum.json"));
  std::atomic<bool> cancel{false};
  int rows = 0;
  const RunResult r = sim->run([&](double, const std::vector<double>&) {
    if (++rows == 10) cancel = true;
  }, {}, &cancel);
  EXPECT_EQ(r.status, "cancelled");
  EXPECT_LT(r.t, 1.0);
}

TEST(Simulation, ACancelledRunTakesNoFurtherStep) {
  // Cancelled from the row callback at t = 0.1 s (fixed step 1e-3, a row every 1e-2): the
  // flag is checked before every step, so the run ends at that row's time.
  std::string json = test::readModel("pendulum.json");
  ASSERT_TRUE(io::applyOverrides(json, {{"solver.t_end", "1"}, {"solver.step", "1e-3"},
                                        {"solver.output_step", "1e-2"}})
                  .empty());
  auto sim = test::build(json);
  std::atomic<bool> cancel{false};
  double t_cancel = -1;
  const RunResult r = sim->run([&](double t, const std::vector<double>&) {
    if (t >= 0.1 - 1e-12 && t_cancel < 0) {
      t_cancel = t;
      cancel = true;
    }
  }, {}, &cancel);
  EXPECT_EQ(r.status, "cancelled");
  EXPECT_DOUBLE_EQ(r.t, t_cancel);
}

// A pendulum integrated by rk45 to a tight tolerance, one output step over a long span: one
// outer step of many sub-steps, far more work than `limit` allows.
std::string longAdaptiveRun() {
  std::string json = test::readModel("pendulum.json");
  EXPECT_TRUE(io::applyOverrides(json, {{"solver.integrator", "\"rk45\""},
                                        {"solver.rtol", "1e-11"}, {"solver.t_end", "1e4"},
                                        {"solver.output_step", "1e4"}})
                  .empty());
  return json;
}

TEST(Simulation, ACpuLimitEndsTheRunFailedWithinAnAdaptiveStepRowsKept) {
  auto sim = test::build(longAdaptiveRun());
  std::atomic<bool> cancel{false};
  int rows = 0;
  const RunResult r = sim->run([&](double, const std::vector<double>&) { ++rows; }, {}, &cancel,
                               StopLimits{0.0, 0.05});
  EXPECT_EQ(r.status, "failed");
  EXPECT_NE(r.error.find("CPU-time limit of 0.05 s"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("at t = "), std::string::npos) << r.error;
  // Stopped between two sub-steps of the one outer step: past t = 0, short of its end.
  EXPECT_GT(r.t, 0.0);
  EXPECT_LT(r.t, 1e4);
  EXPECT_EQ(rows, 1);  // the row at t = 0 stands
  EXPECT_GE(r.cpu_s, 0.05 - 1e-3);
}

TEST(Simulation, CancelReachesAStaticSolve) {
  // A static analysis polls the flag at every Newton iteration: set before it starts, the
  // analysis ends cancelled with no load step done.
  auto sim = test::build(test::readModel("static-cantilever.json"));
  std::atomic<bool> cancel{true};
  int rows = 0;
  const RunResult r = sim->run([&](double, const std::vector<double>&) { ++rows; }, {}, &cancel);
  EXPECT_EQ(r.status, "cancelled");
  EXPECT_EQ(rows, 0);
}

TEST(Simulation, OutputStepAndStepAreHonoured) {
  std::string json = test::readModel("pendulum.json");
  ASSERT_TRUE(io::applyOverrides(json, {{"solver.t_end", "0.5"}, {"solver.step", "1e-3"},
                                        {"solver.output_step", "0.05"}})
                  .empty());
  auto sim = test::build(json);
  std::vector<double> ts;
  const RunResult r = sim->run([&](double t, const std::vector<double>&) { ts.push_back(t); });
  ASSERT_EQ(r.status, "ok");
  ASSERT_EQ(ts.size(), 11u);
  for (size_t i = 0; i < ts.size(); ++i) EXPECT_NEAR(ts[i], 0.05 * i, 1e-12);
  EXPECT_EQ(r.stats.steps, 504);  // 500 steps, the first as 5 HHT soft-start pieces
}

TEST(Simulation, EveryRegisteredIntegratorIsAcceptedByTheFormatAndRuns) {
  // The seed's two (abm-pece, hht) and the two the format documents besides them must stay.
  for (const char* name : {"abm-pece", "hht", "rk45", "generalized-alpha"})
    EXPECT_NE(integratorTraits(name), nullptr) << name;
  for (const std::string& name : registeredIntegrators()) {
    std::string json = test::readModel("pendulum.json");
    ASSERT_TRUE(io::applyOverrides(json, {{"solver.integrator", "\"" + name + "\""},
                                          {"solver.t_end", "0.05"}})
                    .empty());
    auto sim = test::build(json);
    EXPECT_EQ(sim->run([](double, const std::vector<double>&) {}).status, "ok") << name;
  }
}

}  // namespace
}  // namespace flexmbd
