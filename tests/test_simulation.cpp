// The run facade: failures say why and when and keep the rows computed so far; cancel stops.
#include <gtest/gtest.h>

#include "support/fixture.h"

namespace flexmbd {
namespace {

// An explicit integrator on a stiff spring far beyond its stability limit (omega h = 31.6):
// the run must stop as diverged, after having delivered its first rows.
const char* kStiff = R"J({"gravity": [0, 0, 0],
  "bodies": [{"name": "m", "type": "rigid", "mass": 1.0, "inertia": [0.01, 0.01, 0.01],
              "position": [1.01, 0, 0]}],
  "forces": [{"name": "s", "type": "spring_damper", "a": {"body": "m"},
              "b": {"body": "ground"}, "stiffness": 1e9, "free_length": 1.0}],
  "sensors": [{"name": "p", "type": "position", "at": {"body": "m"}, "component": "x"}],
  "solver": {"t_end": 1.0, "integrator": "abm-pece", "step": 1e-3}})J";

TEST(Simulation, DivergenceStopsWithReasonTimeAndRowsKept) {
  auto sim = test::build(kStiff);
  int rows = 0;
  const RunResult r = sim->run([&](double, const std::vector<double>&) { ++rows; });
  EXPECT_EQ(r.status, "failed");
  EXPECT_NE(r.error.find("at t = "), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("diverged"), std::string::npos) << r.error;
  EXPECT_GT(rows, 1);
  EXPECT_LT(r.t, 1.0);
}

TEST(Simulation, ImplicitIntegratorTakesTheSameStiffSpring) {
  // HHT is unconditionally stable: the same model runs to the end.
  std::string json = kStiff;
  ASSERT_TRUE(io::applyOverrides(json, {{"solver.integrator", "\"hht\""}}).empty());
  auto sim = test::build(json);
  const RunResult r = sim->run([](double, const std::vector<double>&) {});
  EXPECT_EQ(r.status, "ok") << r.error;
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

TEST(Simulation, EveryIntegratorTheFormatNamesIsAvailable) {
  for (const char* name : {"abm-pece", "rk45", "hht", "generalized-alpha"}) {
    std::string json = test::readModel("pendulum.json");
    ASSERT_TRUE(io::applyOverrides(json, {{"solver.integrator", std::string("\"") + name + "\""}}).empty());
    EXPECT_NO_THROW(test::build(json)) << name;
  }
}

}  // namespace
}  // namespace flexmbd
