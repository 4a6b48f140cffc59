// The saved inputs of the fuzz harnesses (tests/fuzz/<harness>/, docs/testing.md "Fuzzing")
// replayed through the same entry code the fuzzer runs (fuzz/targets.h): crashes found and
// fixed, and hostile inputs that must be refused (deep nesting, huge numbers, NaN, empty).
// Reference: each file must give the answer listed here (accepted or not, and a part of the
// first problem); a file not listed must only not throw.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <sstream>
#include <string>

#include "../../fuzz/targets.h"

namespace flexmbd::fuzz {
namespace {

namespace fs = std::filesystem;
using Target = std::function<Outcome(const std::uint8_t*, std::size_t)>;

struct Expected {
  bool accepted;
  std::string detail_part;  // a part of Outcome::detail
};

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Replays every file of tests/fuzz/<harness>/; returns how many there were.
int replay(const std::string& harness, const Target& target,
           const std::map<std::string, Expected>& expected) {
  const fs::path dir = fs::path(FLEXMBD_MODELS_DIR) / ".." / "tests" / "fuzz" / harness;
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    const std::string input = read(e.path());
    SCOPED_TRACE(harness + "/" + name);
    Outcome out;
    try {
      out = target(reinterpret_cast<const std::uint8_t*>(input.data()), input.size());
    } catch (const std::exception& ex) {
      ADD_FAILURE() << "threw: " << ex.what();
      continue;
    }
    ++n;
    // FLEXMBD_FUZZ_PRINT=1 shows every answer (to write the table below).
    if (std::getenv("FLEXMBD_FUZZ_PRINT"))
      std::cout << harness << "/" << name << ": " << out.accepted << " " << out.detail << "\n";
    const auto it = expected.find(name);
    if (it == expected.end()) continue;
    EXPECT_EQ(out.accepted, it->second.accepted) << out.detail;
    EXPECT_NE(out.detail.find(it->second.detail_part), std::string::npos) << out.detail;
  }
  for (const auto& [name, x] : expected)
    EXPECT_TRUE(fs::exists(dir / name)) << harness << "/" << name << " is listed but missing";
  return n;
}

}  // namespace

TEST(FuzzRegressions, ModelInputsLoadOrAreRefusedWithTheirProblem) {
  const std::map<std::string, Expected> expected{
      {"empty.json", {false, "empty model file"}},
      {"deep-nesting.json", {false, "nested deeper than 64"}},
      {"huge-element-count.json", {false, "bodies.beam.formulation.elements: 100000000 elements need"}},
      {"elements-1e308.json", {false, "bodies.beam.formulation.elements: is out of range"}},
      {"nan-mass.json", {false, "invalid JSON"}},
      {"overflowing-mass.json", {false, "bodies.ball.mass: must be finite"}},
      {"pendulum.json", {true, ""}},
  };
  EXPECT_GT(replay("model", model, expected), 0);
}

TEST(FuzzRegressions, ModesFileInputsAreReadOrRefusedWithTheirProblem) {
  const std::map<std::string, Expected> expected{
      {"empty.json", {false, "empty modes file"}},
      {"deep-nesting.json", {false, "nested deeper than 64"}},
      {"huge-triplet-size.json", {false, "stiffness.size: must have at most"}},
      {"rod-modes.json", {true, ""}},
  };
  EXPECT_GT(replay("modes", modes, expected), 0);
}

TEST(FuzzRegressions, FrdInputsAreReadOrRefusedWithTheirProblem) {
  const std::map<std::string, Expected> expected{
      {"empty.frd", {false, "no node block"}},
      {"binary.frd", {false, "line 2: binary .frd records are not read"}},
      {"huge-node-number.frd", {false, "line 3: a node number must be an integer of at most 2e9"}},
      {"brick.frd", {true, ""}},
  };
  EXPECT_GT(replay("frd", frd, expected), 0);
}

TEST(FuzzRegressions, ExpressionInputsCompileOrAreRefused) {
  const std::map<std::string, Expected> expected{
      // The first valid input the harness ran: Expression's copy assignment called itself.
      {"t", {true, ""}},
      {"empty", {false, "empty"}},
      {"nan", {false, "is not finite at t = 0"}},
      {"overflow", {false, "1e999"}},
      {"deep-parentheses", {true, ""}},
  };
  EXPECT_GT(replay("expression", expression, expected), 0);
}

TEST(FuzzRegressions, CsvInputsReadBackOrAreRefused) {
  const std::map<std::string, Expected> expected{
      {"empty.csv", {false, "empty file: no header line"}},
      {"non-finite.csv", {true, ""}},
      {"overflow.csv", {false, "line 2: a field is not a number"}},
      {"too-many-fields.csv", {false, "line 2: 3 fields, the header has 2"}},
  };
  EXPECT_GT(replay("csv", csv, expected), 0);
}

TEST(FuzzRegressions, RestRequestsGetAnAnswerAndWriteNothingOutsideTheModels) {
  const std::map<std::string, Expected> expected{
      {"list-models", {true, "HTTP/1.1 200"}},
      {"deep-nesting", {false, "HTTP/1.1 400"}},
      {"not-utf8-body", {false, "HTTP/1.1 400"}},
      {"escape-get", {false, "HTTP/1.1 404"}},
      {"escape-put", {false, "HTTP/1.1 404"}},
  };
  EXPECT_GT(replay("rest", rest, expected), 0);
}

TEST(FuzzRegressions, StreamControlMessagesParseOrAreRefused) {
  const std::map<std::string, Expected> expected{
      {"pause", {true, ""}},
      {"empty", {false, "commands are JSON"}},
      {"array", {false, "unknown cmd ''"}},
      {"negative-speed", {false, "speed: value must be 'max' or a number >= 0"}},
      {"nan-speed-text", {false, "speed: value must be 'max' or a number >= 0"}},
      {"overflowing-speed", {false, "commands are JSON"}},
      {"seek-without-t", {false, "seek: t must be a number"}},
      {"huge-seek", {true, ""}},
  };
  EXPECT_GT(replay("stream", stream, expected), 0);
}

}  // namespace flexmbd::fuzz
