// core/model_loader.cpp: text -> problems -> spec -> simulation, and variants of a loaded
// spec. Reference: the steps it chains (io::parseModel, io::applyOverrides,
// io::loadReferencedFiles, Simulation::create), each tested on its own.
#include "model_loader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "io/model_files.h"
#include "io/model_io.h"
#include "io/model_writer.h"

namespace flexmbd {
namespace {

std::string modesFileModel() {
  return io::readFile(std::string(FLEXMBD_MODELS_DIR) + "/slider-crank-modes-file.json");
}

TEST(ModelLoader, ProblemsStopAtTheFirstStepWithTheirPaths) {
  LoadedModel m = loadModel(R"({"bodies": [{"name": "b", "type": "rigid", "mass": -1}]})", ".");
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.issues.front().path, "bodies.b.mass");
  EXPECT_FALSE(m.sim);
  m = loadModel(modesFileModel(), FLEXMBD_MODELS_DIR, {{"bodies.nobody.mass", "1"}});
  ASSERT_EQ(m.issues.size(), 1u);
  EXPECT_EQ(m.issues[0].path, "bodies.nobody.mass");
  // A modes file that is not there: reported at the body's key, from the base directory.
  m = loadModel(modesFileModel(), "/nonexistent");
  ASSERT_FALSE(m.ok());
  EXPECT_NE(m.issues[0].path.find(".formulation.modes_file"), std::string::npos) << m.issues[0].path;
}

TEST(ModelLoader, AModesFileAboveTheLimitIsNotRead) {
  // A sparse file one byte over the limit (no disk used): refused by its size, at the key.
  const std::string dir = ::testing::TempDir() + "/big_modes";
  std::filesystem::create_directories(dir);
  { std::ofstream(dir + "/big.json") << "{"; }
  std::filesystem::resize_file(dir + "/big.json", io::kMaxModesFileBytes + 1);
  LoadedModel m = loadModel(modesFileModel(), dir, {{"bodies.rod.formulation.modes_file", "\"big.json\""}},
                            Compile::No);
  ASSERT_EQ(m.issues.size(), 1u);
  EXPECT_EQ(m.issues[0].path, "bodies.rod.formulation.modes_file");
  EXPECT_NE(m.issues[0].message.find("modes files of at most 256 MB are read"), std::string::npos)
      << m.issues[0].message;
  std::filesystem::remove_all(dir);
}

TEST(ModelLoader, LoadsOverridesAndCompiles) {
  LoadedModel m = loadModel(modesFileModel(), FLEXMBD_MODELS_DIR, {{"solver.t_end", "0.25"}});
  ASSERT_TRUE(m.ok()) << m.issues.front().path << ": " << m.issues.front().message;
  ASSERT_TRUE(m.sim);
  EXPECT_EQ(m.spec.solver.t_end, 0.25);
  EXPECT_EQ(m.sim->model().solver.t_end, 0.25);
  LoadedModel spec_only = loadModel(modesFileModel(), FLEXMBD_MODELS_DIR, {}, Compile::No);
  EXPECT_TRUE(spec_only.ok());
  EXPECT_FALSE(spec_only.sim);
}

TEST(ModelLoader, AVariantKeepsTheModesReadAndNeverTheText) {
  const LoadedModel base = loadModel(modesFileModel(), FLEXMBD_MODELS_DIR, {}, Compile::No);
  ASSERT_TRUE(base.ok());
  const spec::Body* modal = nullptr;
  for (const auto& b : base.spec.bodies)
    if (b.formulation.modes_data) modal = &b;
  ASSERT_TRUE(modal);
  // The base directory is not needed for data the spec holds already.
  const LoadedModel v = loadVariant(base.spec, "/nonexistent", {{"solver.step", "5e-4"}});
  ASSERT_TRUE(v.ok()) << v.issues.front().path << ": " << v.issues.front().message;
  ASSERT_TRUE(v.sim);
  EXPECT_EQ(v.spec.solver.step, 5e-4);
  for (const auto& b : v.spec.bodies)
    if (b.name == modal->name) EXPECT_EQ(b.formulation.modes_data, modal->formulation.modes_data);
  // A changed modes file is read again (and here it is missing).
  const LoadedModel moved = loadVariant(base.spec, FLEXMBD_MODELS_DIR,
                                        {{modal->path + ".formulation.modes_file", "\"nope.json\""}});
  ASSERT_FALSE(moved.ok());
  EXPECT_EQ(moved.issues[0].path, modal->path + ".formulation.modes_file");
  // The base is left as it was.
  EXPECT_EQ(io::writeModel(base.spec), io::writeModel(loadModel(modesFileModel(), FLEXMBD_MODELS_DIR, {},
                                                                Compile::No).spec));
}

}  // namespace
}  // namespace flexmbd
