// The size check on a spec (analysis/model_size.h). References: the compiled models' own
// coordinate counts (the estimate must give the same n for every scene in models/), and the
// hostile case of issue 15 (a seed model with 100000000 elements must be refused, at the key
// that makes it large, before anything is built).
#include <gtest/gtest.h>

#include <filesystem>

#include "analysis/model_size.h"
#include "model_loader.h"
#include "support/fixture.h"

namespace flexmbd {
namespace {

spec::Model specOf(const std::string& file, const io::Overrides& sets = {}) {
  LoadedModel m = loadModel(test::readModel(file), FLEXMBD_MODELS_DIR, sets, Compile::No,
                            SizeLimits{1e30, ""});
  EXPECT_TRUE(m.ok()) << file << ": " << (m.ok() ? "" : m.issues.front().message);
  return m.spec;
}

TEST(ModelSize, CoordinatesAreTheCompiledModelsForEveryScene) {
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(FLEXMBD_MODELS_DIR)) {
    if (entry.path().extension() != ".json") continue;
    const std::string file = entry.path().filename().string();
    LoadedModel m = loadModel(test::readModel(file), FLEXMBD_MODELS_DIR);
    ASSERT_TRUE(m.ok()) << file << ": " << m.issues.front().message;
    // Craig-Bampton constraint modes and modes read from a file are not counted from the spec.
    bool exact = true;
    for (const auto& b : m.spec.bodies)
      exact = exact && b.formulation.mode_set != "craig-bampton" && b.formulation.modes_file.empty();
    if (!exact) continue;
    ++checked;
    const ModelSize s = estimateModelSize(m.spec);
    EXPECT_EQ(s.coordinates, m.sim->compiledModel().n) << file;
    EXPECT_GE(s.rows, m.sim->compiledModel().m) << file;  // 6 rows a joint at most
    EXPECT_TRUE(checkModelSize(m.spec, SizeLimits{}).empty()) << file;
  }
  EXPECT_GE(checked, 8);  // rigid, modal (free modes) and every ANCF body among them
}

TEST(ModelSize, AHundredMillionElementsAreRefusedAtTheirKey) {
  LoadedModel m = loadModel(test::readModel("seed-flexible-cantilever.json"), FLEXMBD_MODELS_DIR,
                            {{"bodies.beam.formulation.elements", "100000000"}});
  ASSERT_EQ(m.issues.size(), 1u);
  EXPECT_EQ(m.issues[0].path, "bodies.beam.formulation.elements");
  EXPECT_NE(m.issues[0].message.find("100000000 elements need about"), std::string::npos)
      << m.issues[0].message;
  EXPECT_NE(m.issues[0].message.find("GB; the limit is 4 GB"), std::string::npos)
      << m.issues[0].message;
  EXPECT_EQ(m.sim, nullptr);
}

TEST(ModelSize, TheEstimateGrowsWithTheMeshAndNamesTheKey) {
  // Ten times the elements: about ten times the bytes (elements dominate).
  const spec::Model a = specOf("seed-flexible-cantilever.json", {{"bodies.beam.formulation.elements", "1000"}});
  const spec::Model b = specOf("seed-flexible-cantilever.json", {{"bodies.beam.formulation.elements", "10000"}});
  const double ratio = estimateModelSize(b).bytes / estimateModelSize(a).bytes;
  EXPECT_GT(ratio, 8.0);
  EXPECT_LT(ratio, 11.0);
  // A modal beam's FE mesh and its modes: each named when it is what makes the body large.
  const auto refused = [](const std::string& key, const std::string& value) {
    const spec::Model m = specOf("seed-modal-beam.json", {{"bodies.beam.formulation." + key, value}});
    const auto issues = checkModelSize(m, SizeLimits{1e8, "--max-model-gb"});
    return issues.empty() ? std::string() : issues[0].path;
  };
  EXPECT_EQ(refused("fe_elements", "10000000"), "bodies.beam.formulation.fe_elements");
  EXPECT_EQ(refused("modes", "5000"), "bodies.beam.formulation.modes");
  EXPECT_EQ(refused("modes", "4"), "");
}

TEST(ModelSize, ManySmallBodiesAreRefusedTogether) {
  // Each body under the limit, the whole above it: the problem is the model's.
  const spec::Model m = specOf("seed-flexible-cantilever.json", {{"bodies.beam.formulation.elements", "2000"}});
  const double body = estimateModelSize(m).bytes;
  spec::Model many = m;
  for (int k = 0; k < 9; ++k) {
    spec::Body copy = m.bodies[0];
    copy.name += std::to_string(k);
    many.bodies.push_back(copy);
  }
  const auto issues = checkModelSize(many, SizeLimits{3 * body, "--max-model-gb"});
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].path, "bodies");
  EXPECT_TRUE(checkModelSize(m, SizeLimits{3 * body, "--max-model-gb"}).empty());
}

}  // namespace
}  // namespace flexmbd
