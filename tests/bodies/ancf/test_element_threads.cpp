// The ANCF element loops on the run's threads (core/bodies/ancf/element_assembly.h): a run
// gives the same bits for any solver.threads, because each element writes its own slot and
// the slots are summed in element order. Reference: the same model on one thread.
#include <gtest/gtest.h>

#include <cstring>

#include "support/fixture.h"

namespace flexmbd {
namespace {

// A 200-element cable cantilever and a 10 x 10 plate hanging from a corner, 40 steps of hht.
std::string scene(int threads) {
  return R"({"bodies": [
      {"name": "cable", "type": "beam", "from": [0, 0, 0], "to": [1, 0, 0], "up": [0, 0, 1],
       "section": {"shape": "rectangle", "width": 0.01, "height": 0.01},
       "material": {"density": 7800, "youngs_modulus": 2e11, "damping": {"stiffness_proportional": 1e-5}},
       "formulation": {"type": "ancf-cable", "elements": 200}},
      {"name": "sheet", "type": "plate", "origin": [0, 0, -1], "u": [0.3, 0, 0], "v": [0, 0.3, 0],
       "thickness": 0.001, "material": {"density": 7800, "youngs_modulus": 2e11},
       "formulation": {"type": "ancf-plate", "elements": [10, 10]}}],
    "joints": [{"name": "clamp", "type": "fixed", "a": {"body": "cable", "s": 0}, "b": {"body": "ground"}},
               {"name": "pin", "type": "spherical", "a": {"body": "sheet", "uv": [0, 0]}, "b": {"body": "ground"}}],
    "sensors": [{"name": "tip", "type": "position", "at": {"body": "cable", "s": 1}}],
    "solver": {"integrator": "hht", "step": 1e-3, "t_end": 0.04, "threads": )" +
         std::to_string(threads) + "}}";
}

TEST(ElementThreads, BitIdenticalForAnyThreadCount) {
  auto one = test::build(scene(1));
  ASSERT_TRUE(one);
  EXPECT_EQ(one->data().pool, nullptr);
  const RunResult r1 = one->run([](double, const std::vector<double>&) {});
  ASSERT_EQ(r1.status, "ok") << r1.error;
  EXPECT_EQ(r1.threads, 1);
  for (int threads : {2, 3, 4}) {
    auto sim = test::build(scene(threads));
    ASSERT_TRUE(sim);
    ASSERT_NE(sim->data().pool, nullptr);
    const RunResult r = sim->run([](double, const std::vector<double>&) {});
    ASSERT_EQ(r.status, "ok") << r.error;
    EXPECT_EQ(r.threads, threads);
    EXPECT_EQ(r.stats.newton_iterations, r1.stats.newton_iterations) << threads << " threads";
    const State& a = one->state();
    const State& b = sim->state();
    ASSERT_EQ(a.q.size(), b.q.size());
    EXPECT_EQ(std::memcmp(a.q.data(), b.q.data(), sizeof(double) * a.q.size()), 0) << threads << " threads";
    EXPECT_EQ(std::memcmp(a.v.data(), b.v.data(), sizeof(double) * a.v.size()), 0) << threads << " threads";
    EXPECT_EQ(std::memcmp(a.lambda.data(), b.lambda.data(), sizeof(double) * a.lambda.size()), 0);
  }
}

TEST(ElementThreads, SmallModelsStartNoThreads) {
  // A 20-element cable: fewer element blocks than Data::kParallelBlocks, no pool at any count.
  std::string s = scene(4);
  s.replace(s.find("\"elements\": 200"), 15, "\"elements\": 20");
  s.replace(s.find("\"elements\": [10, 10]"), 20, "\"elements\": [2, 2]");
  auto sim = test::build(s);
  ASSERT_TRUE(sim);
  EXPECT_EQ(sim->data().pool, nullptr);
}

}  // namespace
}  // namespace flexmbd
