// core/io/model_files.cpp: the files a model refers to, by kind: a JSON modes file whose
// matrices are Matrix Market files beside it, and CalculiX .frd files (with the job's
// matrices beside them). Reference: models/slider-crank-modes-file.json, whose rod's modes
// file gives the same stiffness inline.
#include "io/model_files.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "bodies/modal/modal_body.h"
#include "io/model_io.h"
#include "model_loader.h"

namespace flexmbd {
namespace {

std::string modesFileModel() {
  return io::readFile(std::string(FLEXMBD_MODELS_DIR) + "/slider-crank-modes-file.json");
}

// The frequencies (Hz) of the rod of a loaded slider-crank.
Eigen::VectorXd rodFrequencies(const LoadedModel& m) {
  const Model& model = m.sim->compiledModel();
  const auto* rod = dynamic_cast<const ModalBody*>(model.bodies[model.bodyIndex("rod")].get());
  return rod ? rod->basis().frequencies_hz : Eigen::VectorXd();
}

TEST(ModelFiles, MatrixMarketStiffnessIsReadRelativeToTheModesFile) {
  // rod-modes.json with its triplets (0-based, one triangle) moved to modes/K.mtx (1-based,
  // the lower triangle of a symmetric file).
  const std::string dir = ::testing::TempDir() + "/mtx_modes";
  std::filesystem::create_directories(dir + "/modes");
  nlohmann::json j = nlohmann::json::parse(
      io::readFile(std::string(FLEXMBD_MODELS_DIR) + "/modes/rod-modes.json"));
  const auto& entries = j["stiffness"]["entries"];
  {
    std::ofstream k(dir + "/modes/K.mtx");
    k.precision(17);
    k << "%%MatrixMarket matrix coordinate real symmetric\n% from rod-modes.json\n"
      << j["stiffness"]["size"] << " " << j["stiffness"]["size"] << " " << entries.size() << "\n";
    for (const auto& e : entries) {
      const int r = e[0], c = e[1];
      k << std::max(r, c) + 1 << " " << std::min(r, c) + 1 << " " << e[2].get<double>() << "\n";
    }
  }
  j["stiffness"] = "K.mtx";
  std::ofstream(dir + "/modes/rod-mtx.json") << j.dump();
  const LoadedModel original = loadModel(modesFileModel(), FLEXMBD_MODELS_DIR);
  const LoadedModel mtx = loadModel(modesFileModel(), dir,
                                    {{"bodies.rod.formulation.modes_file", "\"modes/rod-mtx.json\""}});
  ASSERT_TRUE(original.ok() && mtx.ok()) << (mtx.issues.empty() ? "" : mtx.issues[0].message);
  const Eigen::VectorXd a = rodFrequencies(original), b = rodFrequencies(mtx);
  ASSERT_EQ(a.size(), 6);
  ASSERT_EQ(b.size(), 6);
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-9 * a.maxCoeff());
  // A problem in the .mtx: the body's key, the modes file, the matrix's key, the .mtx and line.
  std::ofstream(dir + "/modes/K.mtx") << "%%MatrixMarket matrix coordinate real symmetric\n66 66 1\n1 67 1\n";
  const LoadedModel bad = loadModel(modesFileModel(), dir,
                                    {{"bodies.rod.formulation.modes_file", "\"modes/rod-mtx.json\""}});
  ASSERT_FALSE(bad.issues.empty());
  EXPECT_EQ(bad.issues[0].path, "bodies.rod.formulation.modes_file");
  EXPECT_NE(bad.issues[0].message.find("modes/rod-mtx.json: stiffness: K.mtx: line 3: index (1, 67)"),
            std::string::npos)
      << bad.issues[0].message;
  std::filesystem::remove_all(dir);
}

TEST(ModelFiles, FrdProblemsNameTheFileAndLine) {
  const std::string dir = ::testing::TempDir() + "/frd_modes";
  std::filesystem::create_directories(dir);
  // Line 3: a node record whose coordinates are not numbers.
  std::ofstream(dir + "/bad.frd") << "    1C\n    2C                             1                                     1\n"
                                     " -1         1 0.00000E+00 abc        0.00000E+00\n -3\n";
  LoadedModel m = loadModel(modesFileModel(), dir, {{"bodies.rod.formulation.modes_file", "\"bad.frd\""}},
                            Compile::No);
  ASSERT_FALSE(m.issues.empty());
  EXPECT_EQ(m.issues[0].path, "bodies.rod.formulation.modes_file");
  EXPECT_EQ(m.issues[0].message.rfind("bad.frd: line 3: expected a coordinate", 0), 0u) << m.issues[0].message;
  // The job's matrices: all three files or none.
  std::ofstream(dir + "/bad.dof") << "1.1\n";
  m = loadModel(modesFileModel(), dir, {{"bodies.rod.formulation.modes_file", "\"bad.frd\""}}, Compile::No);
  ASSERT_FALSE(m.issues.empty());
  EXPECT_NE(m.issues[0].message.find("need all of bad.dof, bad.sti and bad.mas"), std::string::npos)
      << m.issues[0].message;
  // A matrix file above the modes files' limit is not read (a sparse file: no disk used).
  { std::ofstream(dir + "/bad.sti") << "1"; }
  std::filesystem::resize_file(dir + "/bad.sti", io::kMaxModesFileBytes + 1);
  m = loadModel(modesFileModel(), dir, {{"bodies.rod.formulation.modes_file", "\"bad.frd\""}}, Compile::No);
  ASSERT_FALSE(m.issues.empty());
  EXPECT_NE(m.issues[0].message.find("bad.sti: 268435457 bytes; files of at most 256 MB are read"),
            std::string::npos)
      << m.issues[0].message;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace flexmbd
