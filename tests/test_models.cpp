// Every scene in models/ validates, runs a short while with both integrators, and keeps its
// constraints (reference: Phi = 0 exactly; bound = the integrators' tolerances).
#include <gtest/gtest.h>

#include <dirent.h>

#include <algorithm>

#include "support/fixture.h"

namespace flexmbd {
namespace {

std::vector<std::string> modelFiles() {
  std::vector<std::string> names;
  if (DIR* d = opendir(FLEXMBD_MODELS_DIR)) {
    while (dirent* e = readdir(d)) {
      const std::string n = e->d_name;
      if (n.size() > 5 && n.substr(n.size() - 5) == ".json") names.push_back(n);
    }
    closedir(d);
  }
  std::sort(names.begin(), names.end());
  return names;
}

class EveryModel : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryModel, RunsWithBothIntegratorsAndKeepsConstraints) {
  for (const char* integrator : {"hht", "abm-pece"}) {
    std::string json = test::readModel(GetParam());
    ASSERT_TRUE(io::applyOverrides(json, {{"solver.t_end", "0.3"},
                                          {"solver.integrator", std::string("\"") + integrator + "\""}})
                    .empty());
    auto sim = test::build(json);
    double worst = 0;
    const RunResult r = sim->run([&](double, const std::vector<double>&) {
      if (sim->system().numConstraints() > 0)
        worst = std::max(worst, sim->system().phi().lpNorm<Eigen::Infinity>());
    });
    EXPECT_EQ(r.status, "ok") << integrator << ": " << r.error;
    EXPECT_LT(worst, 1e-7) << integrator;
  }
}

INSTANTIATE_TEST_SUITE_P(Models, EveryModel, ::testing::ValuesIn(modelFiles()),
                         [](const auto& info) {
                           std::string n = info.param.substr(0, info.param.size() - 5);
                           for (char& c : n)
                             if (!isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST(Models, TheFourFoundationScenesArePresent) {
  const auto files = modelFiles();
  for (const char* m : {"pendulum.json", "double-pendulum.json", "slider-crank.json",
                        "spatial-fourbar.json"})
    EXPECT_NE(std::find(files.begin(), files.end(), m), files.end()) << m;
}

TEST(Models, SliderCrankFollowsItsClosedFormKinematics) {
  // Reference: driven slider-crank kinematics, x = r cos(th) + sqrt(l^2 - r^2 sin^2(th)),
  // th = 4 pi t, r = 0.1 m, l = 0.3 m (the slider's CM is at the wrist pin).
  auto sim = test::build(test::readModel("slider-crank.json"));
  double err = 0;
  const RunResult r = sim->run([&](double t, const std::vector<double>& v) {
    const double th = 4 * M_PI * t;
    const double x = 0.1 * std::cos(th) + std::sqrt(0.09 - 0.01 * std::sin(th) * std::sin(th));
    err = std::max(err, std::abs(v[0] - x));
  });
  ASSERT_EQ(r.status, "ok") << r.error;
  EXPECT_LT(err, 1e-7);
}

}  // namespace
}  // namespace flexmbd
