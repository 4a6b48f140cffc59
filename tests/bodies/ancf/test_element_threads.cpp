// The ANCF element loops on the run's threads (core/bodies/ancf/element_assembly.h): a run
// gives the same bits for any solver.threads, because each element writes its own slot and
// the slots are summed in element order. Reference: the same model on one thread.
#include <gtest/gtest.h>

#include <cstring>

#include "support/element_scene.h"
#include "support/fixture.h"

namespace flexmbd {
namespace {

// A 200-element cable cantilever and a 10 x 10 plate hanging from a corner, 40 steps of hht.
std::string scene(int threads) { return test::cableAndPlate(200, 10, threads, 0.04); }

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
  auto sim = test::build(test::cableAndPlate(20, 2, 4, 0.04));
  ASSERT_TRUE(sim);
  EXPECT_EQ(sim->data().pool, nullptr);
}

}  // namespace
}  // namespace flexmbd
