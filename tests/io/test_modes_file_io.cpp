// core/io/modes_file_io.cpp: modes files to ModesData, every problem with its JSON path.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bodies/modal/modes_file.h"
#include "io/model_io_test_util.h"
#include "io/modes_file_io.h"

namespace flexmbd::io {
namespace {

using testing::hasIssue;
using testing::Issues;
using testing::listIssues;

Issues parse(const std::string& text) {
  spec::ModesData data;
  return parseModesFile(text, data);
}

// `text` (a modes file) has exactly one problem: at `path`, its message containing `words`.
::testing::AssertionResult onlyIssue(const std::string& text, const std::string& path,
                                     const std::string& words) {
  return testing::onlyIssue(parse(text), path, words);
}

// `count` nodes of 1 kg along x, 1 m apart (the items of "nodes", with brackets).
std::string nodes(int count) {
  std::string text = "[";
  for (int i = 0; i < count; ++i) {
    text += std::string(i ? ", " : "") + "{ \"position\": [" + std::to_string(i) +
            ", 0, 0], \"mass\": 1 }";
  }
  return text + "]";
}

// A shape of `count` entries [0, 0, i + 1] (with brackets).
std::string shape(int count) {
  std::string text = "[";
  for (int i = 0; i < count; ++i) {
    text += std::string(i ? ", " : "") + "[0, 0, " + std::to_string(i + 1) + "]";
  }
  return text + "]";
}

// A file of `count` nodes with the given top-level keys besides "nodes" (without braces).
std::string file(int count, const std::string& rest) {
  return "{ \"nodes\": " + nodes(count) + (rest.empty() ? "" : ", " + rest) + " }";
}

std::string oneMode(int count) {
  return "\"modes\": [ { \"frequency_hz\": 10, \"shape\": " + shape(count) + " } ]";
}

const char* kShapesFile = R"J({
  "description": "three lumps, two modes",
  "nodes": [
    { "position": [-1, 0, 0], "mass": 0.5, "inertia": [1e-3, 2e-3, 3e-3] },
    { "position": [0, 0.25, 0], "mass": 1, "inertia": [1, 0.1, 0, 0.1, 2, 0, 0, 0, 3] },
    { "position": [1, 0, 0.5], "mass": 0.5, "inertia": [[4, 0, 0], [0, 5, 0], [0, 0, 6]] }
  ],
  "modes": [
    { "frequency_hz": 12.5, "shape": [[0, 0, 1], [0, 0, -1], [0, 0, 1]] },
    { "frequency_hz": 40, "shape": [[0, 0, 1, 0, -2, 0], [0, 0, 0], [0, 0, -1, 0, -2, 0.5]] }
  ]
})J";

TEST(ModesFileIo, ShapesFileRoundTrip) {
  spec::ModesData d;
  const Issues issues = parseModesFile(kShapesFile, d);
  ASSERT_TRUE(issues.empty()) << listIssues(issues);
  EXPECT_EQ(d.description, "three lumps, two modes");
  ASSERT_EQ(d.nodes.size(), 3u);
  EXPECT_EQ(d.nodes[1].path, "nodes[1]");
  EXPECT_EQ(d.nodes[1].position, (spec::Vec3{0, 0.25, 0}));
  EXPECT_EQ(d.nodes[0].mass, 0.5);
  // Inertia as principal moments, 9 numbers and 3 rows: each stored as a row-major tensor.
  EXPECT_EQ(*d.nodes[0].inertia, (std::array<double, 9>{1e-3, 0, 0, 0, 2e-3, 0, 0, 0, 3e-3}));
  EXPECT_EQ(*d.nodes[1].inertia, (std::array<double, 9>{1, 0.1, 0, 0.1, 2, 0, 0, 0, 3}));
  EXPECT_EQ(*d.nodes[2].inertia, (std::array<double, 9>{4, 0, 0, 0, 5, 0, 0, 0, 6}));
  ASSERT_EQ(d.modes.size(), 2u);
  EXPECT_EQ(d.modes[1].path, "modes[1]");
  EXPECT_EQ(d.modes[0].frequency_hz, 12.5);
  EXPECT_EQ(d.modes[0].shape[1], (std::array<double, 6>{0, 0, -1, 0, 0, 0}));
  // Rotations absent are 0.
  EXPECT_EQ(d.modes[1].shape[2], (std::array<double, 6>{0, 0, -1, 0, -2, 0.5}));
  EXPECT_EQ(d.modes[1].has_rotations, (std::vector<bool>{true, false, true}));
  EXPECT_FALSE(d.hasMatrices());
  EXPECT_FALSE(d.mass_matrix.has_value());
}

TEST(ModesFileIo, DenseMatricesRoundTrip) {
  const std::string text = file(1, R"J("stiffness": [[2, -1, 0], [-1, 2, -1], [0, -1, 2]],
      "mass_matrix": [[1, 0, 0], [0, 1, 0], [0, 0, 1]])J");
  spec::ModesData d;
  const Issues issues = parseModesFile(text, d);
  ASSERT_TRUE(issues.empty()) << listIssues(issues);
  ASSERT_TRUE(d.hasMatrices());
  EXPECT_EQ(d.stiffness->path, "stiffness");
  EXPECT_EQ(d.stiffness->size, 3);
  EXPECT_EQ(d.stiffness->dofsPerNode(d.nodes.size()), 3);
  EXPECT_FALSE(d.stiffness->triplets);
  EXPECT_EQ(d.stiffness->values, (std::vector<double>{2, -1, 0, -1, 2, -1, 0, -1, 2}));
  EXPECT_EQ((*d.mass_matrix)(2, 2), 1.0);
  EXPECT_TRUE(d.modes.empty());
}

// Triplets: one triangle is mirrored, entries at the same place add up (as in an assembly).
TEST(ModesFileIo, TripletsGiveTheSameMatrixAsDenseRows) {
  const std::string dense = file(1, R"J("stiffness": [[2, -1, 0], [-1, 2, -1], [0, -1, 2]])J");
  const std::string triplets = file(1, R"J("stiffness": { "size": 3, "entries":
      [[0, 0, 2], [0, 1, -1], [1, 1, 1.5], [1, 1, 0.5], [1, 2, -1], [2, 2, 2]] })J");
  spec::ModesData a, b;
  ASSERT_TRUE(parseModesFile(dense, a).empty());
  const Issues issues = parseModesFile(triplets, b);
  ASSERT_TRUE(issues.empty()) << listIssues(issues);
  EXPECT_EQ(a.stiffness->values, b.stiffness->values);
  EXPECT_TRUE(b.stiffness->triplets);
  // Both triangles: they must agree.
  EXPECT_TRUE(parse(file(1, R"J("stiffness": { "size": 3, "entries":
      [[0, 0, 1], [0, 1, -1], [1, 0, -1], [1, 1, 1], [2, 2, 1]] })J"))
                  .empty());
  EXPECT_TRUE(onlyIssue(file(1, R"J("stiffness": { "size": 3, "entries":
      [[0, 0, 1], [0, 1, -1], [1, 0, -2], [1, 1, 1], [2, 2, 1]] })J"),
                        "stiffness.entries", "(0, 1) is -1 but (1, 0) is -2"));
}

TEST(ModesFileIo, MissingKeys) {
  EXPECT_TRUE(onlyIssue("{ " + oneMode(1) + " }", "nodes", "is required"));
  EXPECT_TRUE(onlyIssue(R"J({ "nodes": [ { "mass": 1 } ], "modes": [ { "frequency_hz": 1,
      "shape": [[0, 0, 1]] } ] })J",
                        "nodes[0].position", "is required"));
  EXPECT_TRUE(onlyIssue(R"J({ "nodes": [ { "position": [0, 0, 0] } ], "modes": [
      { "frequency_hz": 1, "shape": [[0, 0, 1]] } ] })J",
                        "nodes[0].mass", "is required"));
  EXPECT_TRUE(onlyIssue(file(1, R"J("modes": [ { "shape": [[0, 0, 1]] } ])J"),
                        "modes[0].frequency_hz", "is required"));
  EXPECT_TRUE(onlyIssue(file(1, R"J("modes": [ { "frequency_hz": 3 } ])J"), "modes[0].shape",
                        "is required"));
  EXPECT_TRUE(
      onlyIssue(file(1, R"J("stiffness": { "entries": [] })J"), "stiffness.size", "is required"));
}

TEST(ModesFileIo, WrongTypesAndLengths) {
  EXPECT_TRUE(onlyIssue(R"J({ "nodes": [ { "position": [0, 0, 0], "mass": "heavy" } ],
      "modes": [ { "frequency_hz": 1, "shape": [[0, 0, 1]] } ] })J",
                        "nodes[0].mass", "must be a number"));
  EXPECT_TRUE(onlyIssue(R"J({ "nodes": [ { "position": [0, 0], "mass": 1 } ],
      "modes": [ { "frequency_hz": 1, "shape": [[0, 0, 1]] } ] })J",
                        "nodes[0].position", "array of 3 numbers"));
  // The eighth entry of the second mode's shape.
  std::string bad = shape(8);
  bad.replace(bad.find("[0, 0, 8]"), 9, "[0, 0]");
  EXPECT_TRUE(onlyIssue(file(8, "\"modes\": [ { \"frequency_hz\": 1, \"shape\": " + shape(8) +
                                    " }, { \"frequency_hz\": 2, \"shape\": " + bad + " } ]"),
                        "modes[1].shape[7]", "must be an array of 3 or 6 numbers"));
  bad = shape(8);
  bad.replace(bad.find("[0, 0, 8]"), 9, "[0, 0, \"x\"]");
  EXPECT_TRUE(onlyIssue(file(8, "\"modes\": [ { \"frequency_hz\": 1, \"shape\": " + bad + " } ]"),
                        "modes[0].shape[7]", "numbers"));
  EXPECT_TRUE(onlyIssue(file(8, oneMode(7)), "modes[0].shape", "one entry per node (8), not 7"));
  EXPECT_TRUE(onlyIssue(file(2, "\"modes\": { }"), "modes", "must be an array"));
  EXPECT_TRUE(onlyIssue("{ \"nodes\": {}, " + oneMode(1) + " }", "nodes", "must be an array"));
  EXPECT_TRUE(onlyIssue(file(1, "\"stiffness\": 3"), "stiffness", "must be an array of rows"));
  EXPECT_TRUE(onlyIssue(file(1, R"J("description": 4, )J" + oneMode(1)), "description",
                        "must be a string"));
  EXPECT_TRUE(onlyIssue("[1, 2]", "", "must be an object"));
}

TEST(ModesFileIo, ValueConstraints) {
  EXPECT_TRUE(onlyIssue(R"J({ "nodes": [ { "position": [0, 0, 0], "mass": 1 },
      { "position": [1, 0, 0], "mass": 1 }, { "position": [2, 0, 0], "mass": 1 },
      { "position": [3, 0, 0], "mass": -2 } ], )J" +
                            oneMode(4) + " }",
                        "nodes[3].mass", "must be >= 0"));
  EXPECT_TRUE(onlyIssue(file(1, R"J("modes": [ { "frequency_hz": -1, "shape": [[0, 0, 1]] } ])J"),
                        "modes[0].frequency_hz", "must be >= 0"));
  EXPECT_TRUE(
      onlyIssue(file(1, R"J("modes": [ { "frequency_hz": 1e999, "shape": [[0, 0, 1]] } ])J"),
                "modes[0].frequency_hz", "must be finite"));
  EXPECT_TRUE(onlyIssue(
      file(2, R"J("modes": [ { "frequency_hz": 1, "shape": [[0, 0, 0], [0, 0, 0, 0, 0, 0]] } ])J"),
      "modes[0].shape", "must not be zero at every node"));
  EXPECT_TRUE(
      onlyIssue(R"J({ "nodes": [ { "position": [0, 0, 0], "mass": 0 } ], )J" + oneMode(1) + " }",
                "nodes", "total mass must be > 0"));
  EXPECT_TRUE(onlyIssue("{ \"nodes\": [], " + oneMode(1) + " }", "nodes", "must not be empty"));
  EXPECT_TRUE(onlyIssue(file(1, "\"modes\": []"), "modes", "must not be empty"));
}

TEST(ModesFileIo, InertiaChecks) {
  const auto withInertia = [](const std::string& inertia) {
    return R"J({ "nodes": [ { "position": [0, 0, 0], "mass": 1, "inertia": )J" + inertia +
           " } ], " + oneMode(1) + " }";
  };
  EXPECT_TRUE(parse(withInertia("[0, 0, 0]")).empty());
  EXPECT_TRUE(
      onlyIssue(withInertia("[1, -1, 1]"), "nodes[0].inertia", "principal moments must be >= 0"));
  EXPECT_TRUE(onlyIssue(withInertia("[1, 0.5, 0, 0, 1, 0, 0, 0, 1]"), "nodes[0].inertia",
                        "must be symmetric"));
  // Eigenvalues 3 and -1: not positive semidefinite.
  EXPECT_TRUE(onlyIssue(withInertia("[[1, 2, 0], [2, 1, 0], [0, 0, 1]]"), "nodes[0].inertia",
                        "must be positive semidefinite"));
  EXPECT_TRUE(onlyIssue(withInertia("[[1, 0, 0], [0, 1], [0, 0, 1]]"), "nodes[0].inertia[1]",
                        "array of 3 numbers"));
  EXPECT_TRUE(onlyIssue(withInertia("[1, 2]"), "nodes[0].inertia", "array of 3 or 9 numbers"));
}

TEST(ModesFileIo, MatrixChecks) {
  // 2 nodes: 6 or 12 rows.
  EXPECT_TRUE(onlyIssue(
      file(2, R"J("stiffness": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])J"),
      "stiffness", "3 or 6 rows per node (6 or 12 for 2 nodes), not 4"));
  EXPECT_TRUE(onlyIssue(file(1, R"J("stiffness": [[1, 0, 0], [0, 1, 0], [0, 1]])J"), "stiffness[2]",
                        "must be an array of 3 numbers"));
  EXPECT_TRUE(onlyIssue(file(1, R"J("stiffness": [[1, 0.5, 0], [0, 1, 0], [0, 0, 1]])J"),
                        "stiffness[0][1]", "differs from stiffness[1][0] (0.5 vs 0)"));
  EXPECT_TRUE(
      onlyIssue(file(1, R"J("stiffness": { "size": 3, "entries": [[0, 0, 1], [3, 0, 1]] })J"),
                "stiffness.entries[1][0]", "must be in [0, 2]"));
  EXPECT_TRUE(onlyIssue(file(1, R"J("stiffness": { "size": 3, "entries": [[0, 0]] })J"),
                        "stiffness.entries[0]", "[row, column, value]"));
  EXPECT_TRUE(onlyIssue(file(1, R"J("stiffness": { "size": 4, "entries": [] })J"), "stiffness.size",
                        "3 or 6 rows per node"));
  EXPECT_TRUE(onlyIssue(file(1, R"J("stiffness": [])J"), "stiffness", "must not be empty"));
  // Dense storage: at most 3000 dofs (before anything is allocated).
  EXPECT_TRUE(onlyIssue(file(1000, R"J("stiffness": { "size": 6000, "entries": [] })J"),
                        "stiffness.size", "at most 3000 rows"));
  EXPECT_TRUE(onlyIssue(file(1, R"J("stiffness": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
      "mass_matrix": { "size": 6, "entries": [[0, 0, 1]] })J"),
                        "mass_matrix", "must have the size of stiffness (3 rows), not 6"));
}

TEST(ModesFileIo, ModesOrMatricesNotBothNotNeither) {
  const std::string k = R"J("stiffness": [[1, 0, 0], [0, 1, 0], [0, 0, 1]])J";
  const std::string m = R"J("mass_matrix": [[1, 0, 0], [0, 1, 0], [0, 0, 1]])J";
  EXPECT_TRUE(onlyIssue(file(1, oneMode(1) + ", " + k), "stiffness", "not both"));
  EXPECT_TRUE(onlyIssue(file(1, oneMode(1) + ", " + m), "mass_matrix", "not used with modes"));
  EXPECT_TRUE(onlyIssue(file(1, ""), "modes", "is required"));
  EXPECT_TRUE(onlyIssue(file(1, m), "stiffness", "is required with mass_matrix"));
}

TEST(ModesFileIo, UnknownKeys) {
  EXPECT_TRUE(onlyIssue(file(1, oneMode(1) + ", \"units\": \"mm\""), "units", "unknown key"));
  EXPECT_TRUE(onlyIssue(
      R"J({ "nodes": [ { "id": 7, "position": [0, 0, 0], "mass": 1 } ], )J" + oneMode(1) + " }",
      "nodes[0].id", "unknown key"));
  EXPECT_TRUE(onlyIssue(file(1, R"J("modes": [ { "frequency_hz": 1, "damping": 0.02,
      "shape": [[0, 0, 1]] } ])J"),
                        "modes[0].damping", "unknown key"));
  EXPECT_TRUE(onlyIssue(file(1, R"J("stiffness": { "size": 3, "format": "upper",
      "entries": [[0, 0, 1]] })J"),
                        "stiffness.format", "unknown key"));
}

TEST(ModesFileIo, TheFileAsAWhole) {
  EXPECT_TRUE(onlyIssue("", "", "empty modes file"));
  EXPECT_TRUE(onlyIssue("{ \"nodes\": [ }", "", "invalid JSON at line 1"));
  EXPECT_TRUE(onlyIssue(file(1, oneMode(1) + ", " + oneMode(1)), "modes", "duplicate key"));
}

// Every problem at once, each at its own path.
TEST(ModesFileIo, SeveralProblemsAtOnce) {
  const Issues issues = parse(R"J({
    "nodes": [ { "position": [0, 0, 0], "mass": -1 }, { "position": [1, 0], "mass": 1 },
               { "position": [2, 0, 0], "mass": 1, "colour": "red" } ],
    "modes": [ { "frequency_hz": 5, "shape": [[0, 0, 1], [0, 0, 1, 0]] },
               { "shape": [[0, 0, 1], [0, 0, 1], [0, 0, "x"]] } ],
    "units": "SI"
  })J");
  EXPECT_EQ(issues.size(), 8u) << listIssues(issues);
  EXPECT_TRUE(hasIssue(issues, "nodes[0].mass", "must be >= 0"));
  EXPECT_TRUE(hasIssue(issues, "nodes[1].position", "array of 3 numbers"));
  EXPECT_TRUE(hasIssue(issues, "nodes[2].colour", "unknown key"));
  EXPECT_TRUE(hasIssue(issues, "modes[0].shape", "one entry per node (3), not 2"));
  EXPECT_TRUE(hasIssue(issues, "modes[0].shape[1]", "3 or 6 numbers"));
  EXPECT_TRUE(hasIssue(issues, "modes[1].frequency_hz", "is required"));
  EXPECT_TRUE(hasIssue(issues, "modes[1].shape[2]", "3 or 6 numbers"));
  EXPECT_TRUE(hasIssue(issues, "units", "unknown key"));
}

// The example of docs/modes-file.md: valid, and its two bending modes need no
// orthonormalization (they were made mass-orthogonal for the doc).
TEST(ModesFileIo, TheDocumentedExampleIsValid) {
  std::ifstream in(std::string(FLEXMBD_MODELS_DIR) + "/../docs/modes-file.md");
  ASSERT_TRUE(in) << "docs/modes-file.md not found";
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string doc = buffer.str();
  const std::size_t begin = doc.find("```json\n");
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = doc.find("```", begin + 8);
  spec::ModesData d;
  const Issues issues = parseModesFile(doc.substr(begin + 8, end - begin - 8), d);
  ASSERT_TRUE(issues.empty()) << listIssues(issues);
  EXPECT_EQ(d.nodes.size(), 5u);
  EXPECT_EQ(d.modes.size(), 2u);
  const ModalBasis b =
      basisFromModesData(d, 2, [](double s, double) { return Eigen::Vector3d(s - 0.5, 0.0, 0.0); });
  EXPECT_EQ(b.description.find("not orthogonal"), std::string::npos) << b.description;
  EXPECT_EQ(b.at(1.0, 0.0).u0, Eigen::Vector3d(0.5, 0.0, 0.0));
}

// Matrix Market files named in the JSON (read through the caller's reader, relative to the
// modes file). Reference: the same matrix given inline as triplets.
TEST(ModesFileIo, MatricesFromMatrixMarketFiles) {
  const std::string K =
      "%%MatrixMarket matrix coordinate real symmetric\n% 2 nodes, 3 dofs each\n6 6 3\n"
      "1 1 2.5\n4 1 -2.5\n4 4 2.5\n";
  const std::string M = "%%MatrixMarket matrix coordinate real general\n6 6 6\n"
                        "1 1 1\n2 2 1\n3 3 1\n4 4 1\n5 5 1\n6 6 1\n";
  std::vector<std::string> asked;
  const auto read = [&](const std::string& name) {
    asked.push_back(name);
    if (name == "K.mtx") return K;
    if (name == "M.mtx") return M;
    throw std::runtime_error("cannot read " + name);
  };
  spec::ModesData d;
  const std::string text = "{ \"nodes\": " + nodes(2) +
                           ", \"stiffness\": \"K.mtx\", \"mass_matrix\": \"M.mtx\" }";
  const Issues issues = parseModesFile(text, d, read);
  ASSERT_TRUE(issues.empty()) << listIssues(issues);
  EXPECT_EQ(asked, (std::vector<std::string>{"K.mtx", "M.mtx"}));
  ASSERT_TRUE(d.stiffness && d.mass_matrix);
  EXPECT_EQ(d.stiffness->size, 6);
  EXPECT_DOUBLE_EQ((*d.stiffness)(0, 3), -2.5);  // mirrored from the lower triangle
  EXPECT_DOUBLE_EQ((*d.stiffness)(3, 0), -2.5);
  EXPECT_DOUBLE_EQ((*d.stiffness)(1, 1), 0.0);
  spec::ModesData inline_data;
  ASSERT_TRUE(parseModesFile("{ \"nodes\": " + nodes(2) +
                                 ", \"stiffness\": { \"size\": 6, \"entries\": [[0, 0, 2.5], "
                                 "[0, 3, -2.5], [3, 3, 2.5]] } }",
                             inline_data)
                  .empty());
  EXPECT_EQ(d.stiffness->values, inline_data.stiffness->values);
}

TEST(ModesFileIo, MatrixMarketProblemsNameTheKeyFileAndLine) {
  const auto read = [](const std::string& name) -> std::string {
    if (name == "bad.mtx")
      return "%%MatrixMarket matrix coordinate real symmetric\n6 6 2\n1 1 1\n7 1 1\n";
    if (name == "small.mtx") return "%%MatrixMarket matrix coordinate real symmetric\n4 4 1\n1 1 1\n";
    if (name == "skew.mtx")
      return "%%MatrixMarket matrix coordinate real general\n6 6 2\n1 2 1\n2 1 3\n";
    throw std::runtime_error("no such file: " + name);
  };
  const auto issues = [&](const std::string& file) {
    spec::ModesData d;
    return parseModesFile("{ \"nodes\": " + nodes(2) + ", \"stiffness\": \"" + file + "\" }", d, read);
  };
  EXPECT_TRUE(hasIssue(issues("bad.mtx"), "stiffness", "bad.mtx: line 4: index (7, 1) outside"));
  EXPECT_TRUE(hasIssue(issues("small.mtx"), "stiffness", "3 or 6 rows per node"));
  EXPECT_TRUE(hasIssue(issues("skew.mtx"), "stiffness", "not symmetric: (1, 2) is 1 but (2, 1) is 3"));
  EXPECT_TRUE(hasIssue(issues("gone.mtx"), "stiffness", "no such file: gone.mtx"));
  // Without a reader (text that is not from a file), a name is an error.
  spec::ModesData d;
  EXPECT_TRUE(hasIssue(parseModesFile("{ \"nodes\": " + nodes(2) + ", \"stiffness\": \"K.mtx\" }", d),
                       "stiffness", "only in a modes file read from disk"));
}

}  // namespace
}  // namespace flexmbd::io
