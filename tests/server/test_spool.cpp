// The spool of the Slurm executor (server/spool.h, docs/slurm.md) without a cluster: paths
// and folder names checked before they name a file, a submission's folder (task models, the
// one task script, arrays.json unfinished), a task's outcome read only from a complete
// summary and back exactly (the reference is the values written, compared with ==), what a
// retry clears, batch.json and arrays.json round trips, the order of list(), the quota and
// the count removing the oldest finished submissions first and never an unfinished one (507
// when it still does not fit); taskModelText (the reference is io::writeModel of the spec it
// came from); and task.sh run on the real flexmbd binary, whose outcome must equal the same
// model run in this process.
#include "spool.h"

#include "io/csv.h"
#include "io/model_io.h"
#include "io/model_writer.h"
#include "model_loader.h"
#include "slurm.h"
#include "test_models.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace flexmbd::server {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

std::string freshDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/spool_unit_" + std::to_string(getpid()) + "_" + name;
  fs::remove_all(dir);
  return dir;
}

std::string readText(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f << text;
  ASSERT_TRUE(f.flush()) << p;
}

// Finished, as the executor records an array whose tasks have all ended.
void markFinished(const Spool& s, const std::string& name) {
  auto a = s.readArrays(name);
  ASSERT_TRUE(a) << name;
  a->finished = true;
  s.writeArrays(name, *a);
}

constexpr std::uint64_t kLarge = std::uint64_t(1) << 30;

TEST(Spool, ThePathMayHoldNoCharacterSlurmOrTheTaskScriptWouldMisread) {
  // Reference: spool.h, a path holding '%' (sbatch's file patterns), '$', '`', '"', '\' or a
  // control character is refused; an ordinary one is made and kept absolute, without a
  // trailing '/'.
  const std::string base = freshDir("paths");
  for (const std::string bad : {"%", "$", "`", "\"", "\\", "\n", "\t"})
    EXPECT_THROW(Spool(base + "/a" + bad + "b", kLarge, 4), std::runtime_error)
        << "character " << int(bad[0]);
  EXPECT_THROW(Spool("", kLarge, 4), std::runtime_error);
  const Spool s(base + "/ok/", kLarge, 4);
  EXPECT_EQ(s.dir(), fs::absolute(base + "/ok").lexically_normal().string());
  EXPECT_TRUE(fs::is_directory(s.dir()));
  fs::remove_all(base);
}

TEST(Spool, FolderNamesOutsideTheModelNameCharactersAreRefused) {
  // Reference: spool.h, names are [A-Za-z0-9_-]{1,64}.
  const std::string dir = freshDir("names");
  const Spool s(dir, kLarge, 4);
  EXPECT_EQ(s.folder("b1"), s.dir() + "/b1");
  EXPECT_EQ(s.folder("T2-grid_x"), s.dir() + "/T2-grid_x");
  EXPECT_EQ(s.folder(std::string(64, 'a')), s.dir() + "/" + std::string(64, 'a'));
  for (const std::string bad : {"../x", "a b", "a;b", "", "a/b", ".", "..", "b1\n", "x$y"})
    EXPECT_THROW(s.folder(bad), std::invalid_argument) << "'" << bad << "'";
  EXPECT_THROW(s.folder(std::string(65, 'a')), std::invalid_argument);
  fs::remove_all(dir);
}

TEST(Spool, CreateWritesTheTaskModelsOneScriptWithoutTheirTextAndUnfinishedArrays) {
  // Reference: spool.h's layout; the models are written byte for byte, the script is the
  // same for every submission and holds nothing of them.
  const std::string dir = freshDir("create");
  Spool s(dir, kLarge, 8);
  const std::vector<std::string> models{R"({"name": "MARK_zero $(touch x) `id`"})",
                                        "{\"name\": \"MARK_one\",\n \"x\": \"\\\"\"}"};
  s.create("b1", models);
  const fs::path f = s.folder("b1");
  EXPECT_EQ(readText(f / "task-0.json"), models[0]);
  EXPECT_EQ(readText(f / "task-1.json"), models[1]);
  EXPECT_FALSE(fs::exists(f / "task-2.json"));
  const std::string script = readText(f / "task.sh");
  EXPECT_EQ(script.rfind("#!/bin/sh\n", 0), 0u);
  EXPECT_EQ(script.find("MARK"), std::string::npos);
  EXPECT_EQ(script.find("touch"), std::string::npos);
  const fs::perms p = fs::status(f / "task.sh").permissions();
  EXPECT_NE(p & fs::perms::owner_exec, fs::perms::none);
  EXPECT_NE(p & fs::perms::others_exec, fs::perms::none);
  EXPECT_EQ(p & fs::perms::others_write, fs::perms::none);
  for (const auto& e : fs::directory_iterator(f))
    EXPECT_NE(e.path().extension(), ".part") << e.path();  // every file renamed into place
  const auto a = s.readArrays("b1");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->job_of, (std::vector<std::string>{"", ""}));
  EXPECT_EQ(a->attempts, (std::vector<int>{0, 0}));
  EXPECT_FALSE(a->finished);
  // Another submission, other models: the same script.
  s.create("b2", {"{\"name\": \"other\"}"});
  EXPECT_EQ(readText(fs::path(s.folder("b2")) / "task.sh"), script);
  // A leftover folder of the same name is replaced, not merged.
  writeText(f / "task-0.csv", "t,x\n0,1\n");
  s.create("b1", {"{}"});
  EXPECT_FALSE(fs::exists(f / "task-0.csv"));
  EXPECT_FALSE(fs::exists(f / "task-1.json"));
  EXPECT_EQ(readText(f / "task-0.json"), "{}");
  fs::remove_all(dir);
}

TEST(Spool, AnOutcomeIsReadOnlyFromACompleteSummary) {
  // Reference: spool.h, "when its summary is complete": no summary, a summary still being
  // written (only its .part) and one that is not a JSON object give false.
  const std::string dir = freshDir("incomplete");
  Spool s(dir, kLarge, 8);
  s.create("b1", {"{}"});
  const fs::path f = s.folder("b1");
  TaskOutcome o;
  EXPECT_FALSE(s.outcome("b1", 0, o));
  writeText(f / "task-0.csv", "t,x\n0,1\n");
  EXPECT_FALSE(s.outcome("b1", 0, o));  // the CSV alone is not an outcome
  writeText(f / "task-0.summary.json.part", R"({"status":"ok","exit_code":0})");
  EXPECT_FALSE(s.outcome("b1", 0, o));
  for (const std::string half : {R"({"status":"ok","steps":)", "{", "[1, 2]", "\"ok\"", " "}) {
    writeText(f / "task-0.summary.json", half);
    EXPECT_FALSE(s.outcome("b1", 0, o)) << half;
  }
  EXPECT_EQ(o.status, "lost");  // never written over
  writeText(f / "task-0.summary.json", R"({"status":"ok","exit_code":0})");
  EXPECT_TRUE(s.outcome("b1", 0, o));
  EXPECT_EQ(o.status, "ok");
  EXPECT_FALSE(s.outcome("b1", 1, o));  // another task's files are its own
  fs::remove_all(dir);
}

TEST(Spool, ACompleteSummaryAndItsCsvAreReadBackExactly) {
  // Reference: the values written (the summary by nlohmann::json, the CSV in shortest
  // round-trip form as flexmbd run writes them), compared with ==.
  const std::string dir = freshDir("exact");
  Spool s(dir, kLarge, 8);
  s.create("b1", {"{}", "{}"});
  const fs::path f = s.folder("b1");
  const double a = 0.1 + 0.2, tiny = 1e-300, sub = 4.9406564584124654e-324;
  const std::vector<double> rows{0.0, a, tiny, -1.5, 0.1, -tiny, sub, 1e300, a, 7.0, -0.0, 2.0};
  std::string csv = "t,ball.x,\"a,b\",e\n";
  for (std::size_t i = 0; i < rows.size(); i += 4) {
    for (std::size_t c = 0; c < 4; ++c) csv += (c ? "," : "") + io::formatNumber(rows[i + c]);
    csv += "\n";
  }
  writeText(f / "task-1.csv", csv);
  const json summary{{"status", "failed"},
                     {"steps", 12345678901L},
                     {"cpu_s", tiny},
                     {"t", a},
                     {"rtf", 1.0},
                     {"newton_iterations", 77},
                     {"factorizations", 88},
                     {"rejected", 99},
                     {"error", "step failed at t = 0.3: \"singular\"\nmatrix é"},
                     {"warnings", {"first", "second, with \"quotes\""}},
                     {"exit_code", 3},
                     {"rows", 3}};
  writeText(f / "task-1.summary.json", summary.dump() + "\n");
  TaskOutcome o;
  ASSERT_TRUE(s.outcome("b1", 1, o));
  EXPECT_EQ(o.status, "failed");
  EXPECT_EQ(o.error, "step failed at t = 0.3: \"singular\"\nmatrix é");
  EXPECT_EQ(o.exit_code, 3);
  EXPECT_EQ(o.t, a);
  EXPECT_EQ(o.cpu_s, tiny);
  EXPECT_EQ(o.steps, 12345678901L);
  EXPECT_EQ(o.newton_iterations, 77);
  EXPECT_EQ(o.factorizations, 88);
  EXPECT_EQ(o.rejected, 99);
  EXPECT_EQ(o.warnings, (std::vector<std::string>{"first", "second, with \"quotes\""}));
  EXPECT_EQ(o.columns, (std::vector<std::string>{"ball.x", "a,b", "e"}));
  ASSERT_EQ(o.rows.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(o.rows[i], rows[i]) << i;
    EXPECT_EQ(std::signbit(o.rows[i]), std::signbit(rows[i])) << i;
  }
  fs::remove_all(dir);
}

TEST(Spool, AnUnreadableCsvTurnsAnOkOutcomeIntoFailedAndKeepsAFailedOnesError) {
  // Reference: spool.cpp's outcome(): a summary "ok" with a CSV that io::readCsv refuses is
  // a failure naming the CSV; a failed run keeps its own error.
  const std::string dir = freshDir("badcsv");
  Spool s(dir, kLarge, 8);
  s.create("b1", {"{}"});
  const fs::path f = s.folder("b1");
  writeText(f / "task-0.csv", "t,x\n0,1\n0.1,abc\n");
  writeText(f / "task-0.summary.json", R"({"status":"ok","exit_code":0,"t":0.1})");
  TaskOutcome o;
  ASSERT_TRUE(s.outcome("b1", 0, o));
  EXPECT_EQ(o.status, "failed");
  EXPECT_NE(o.error.find("CSV"), std::string::npos) << o.error;
  writeText(f / "task-0.summary.json", R"({"status":"failed","error":"boom","exit_code":3})");
  ASSERT_TRUE(s.outcome("b1", 0, o));
  EXPECT_EQ(o.status, "failed");
  EXPECT_EQ(o.error, "boom");
  EXPECT_EQ(o.exit_code, 3);
  fs::remove_all(dir);
}

TEST(Spool, ClearTaskRemovesOnlyThatTasksOutputsAndPartFiles) {
  // Reference: spool.h, what a task left half-written goes before it is submitted again;
  // its model and the other tasks' files stay.
  const std::string dir = freshDir("clear");
  Spool s(dir, kLarge, 8);
  s.create("b1", {"{}", "{}"});
  const fs::path f = s.folder("b1");
  const std::vector<std::string> gone{"task-0.csv", "task-0.csv.part", "task-0.summary.json",
                                      "task-0.summary.json.part"};
  for (const auto& n : gone) writeText(f / n, "x");
  writeText(f / "task-1.csv", "t,x\n0,1\n");
  writeText(f / "task-1.summary.json", R"({"status":"ok"})");
  s.clearTask("b1", 0);
  for (const auto& n : gone) EXPECT_FALSE(fs::exists(f / n)) << n;
  EXPECT_EQ(readText(f / "task-0.json"), "{}");
  EXPECT_TRUE(fs::exists(f / "task.sh"));
  EXPECT_TRUE(fs::exists(f / "arrays.json"));
  EXPECT_EQ(readText(f / "task-1.csv"), "t,x\n0,1\n");
  TaskOutcome o;
  EXPECT_FALSE(s.outcome("b1", 0, o));
  EXPECT_TRUE(s.outcome("b1", 1, o));
  fs::remove_all(dir);
}

TEST(Spool, BatchAndArraysRecordsRoundTrip) {
  // Reference: the records written, compared field by field (t_end with ==).
  const std::string dir = freshDir("records");
  Spool s(dir, kLarge, 8);
  s.create("b7", {"{}", "{}"});
  SpoolBatch b;
  b.id = "b7";
  b.model = "seed-modal-beam";
  b.paths = {"bodies.beam.material.density", "solver.step"};
  b.values = {{"2700", "0.30000000000000004"}, {"\"a,b\\\"c\"", "[1,{\"x\":1e-300}]"}};
  b.columns = {"tip.z", "e"};
  b.runs = {{"r12", "seed-modal-beam", {"tip.z", "e"}, 0.1 + 0.2}, {"r13", "m2", {}, 1e-300}};
  s.writeBatch(b);
  const auto r = s.readBatch("b7");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->id, b.id);
  EXPECT_EQ(r->model, b.model);
  EXPECT_EQ(r->paths, b.paths);
  EXPECT_EQ(r->values, b.values);
  EXPECT_EQ(r->columns, b.columns);
  ASSERT_EQ(r->runs.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(r->runs[i].id, b.runs[i].id);
    EXPECT_EQ(r->runs[i].model, b.runs[i].model);
    EXPECT_EQ(r->runs[i].columns, b.runs[i].columns);
    EXPECT_EQ(r->runs[i].t_end, b.runs[i].t_end);
  }
  const SpoolArrays a{{"12_0", "13_1"}, {1, 2}, true};
  s.writeArrays("b7", a);
  const auto ra = s.readArrays("b7");
  ASSERT_TRUE(ra);
  EXPECT_EQ(ra->job_of, a.job_of);
  EXPECT_EQ(ra->attempts, a.attempts);
  EXPECT_TRUE(ra->finished);
  fs::remove_all(dir);
}

TEST(Spool, RecordsOfAnotherIdOrMalformedOnesAreNotRead) {
  // Reference: spool.h, readBatch/readArrays give nullopt for what is not this folder's
  // record written by this program (no exception).
  const std::string dir = freshDir("foreign");
  Spool s(dir, kLarge, 8);
  s.create("b1", {"{}"});
  s.create("b2", {"{}"});
  SpoolBatch b;
  b.id = "b1";
  b.model = "m";
  b.values = {{}};
  b.runs = {{"r1", "m", {}, 1.0}};
  s.writeBatch(b);
  ASSERT_TRUE(s.readBatch("b1"));
  const fs::path b1 = s.folder("b1"), b2 = s.folder("b2");
  fs::copy_file(b1 / "batch.json", b2 / "batch.json");
  EXPECT_FALSE(s.readBatch("b2"));  // the id inside is b1's
  const std::string text = readText(b1 / "batch.json");
  writeText(b1 / "batch.json", text.substr(0, text.size() / 2));
  EXPECT_FALSE(s.readBatch("b1"));
  json j = json::parse(text);
  j["values"] = json::array();  // values per run: one run, no values
  writeText(b1 / "batch.json", j.dump());
  EXPECT_FALSE(s.readBatch("b1"));
  j = json::parse(text);
  j["runs"][0]["t_end"] = "1";
  writeText(b1 / "batch.json", j.dump());
  EXPECT_FALSE(s.readBatch("b1"));
  EXPECT_FALSE(s.readBatch("b9"));    // no folder
  EXPECT_FALSE(s.readBatch("../x"));  // no such name
  writeText(b2 / "arrays.json", R"({"job_of":["1_0","1_1"],"attempts":[1],"finished":false})");
  EXPECT_FALSE(s.readArrays("b2"));
  writeText(b2 / "arrays.json", R"({"job_of":["1_0"],"attempts":[1],"finished":"no"})");
  EXPECT_FALSE(s.readArrays("b2"));
  writeText(b2 / "arrays.json", R"({"job_of":["1_0"],"attempts":[1],)");
  EXPECT_FALSE(s.readArrays("b2"));
  EXPECT_FALSE(s.readArrays("b9"));
  fs::remove_all(dir);
}

TEST(Spool, ListOrdersSubmissionsByTheirSerialNumberThenByName) {
  // Reference: spool.h, oldest first by the serial number in the name (b2 before b10), then
  // by name; only folders with valid names are submissions.
  const std::string dir = freshDir("list");
  Spool s(dir, kLarge, 64);
  for (const std::string n : {"b10", "b2", "T3-grid", "b1", "T2-ref", "T2-grid"})
    fs::create_directories(s.dir() + "/" + n);
  fs::create_directories(s.dir() + "/not valid");
  writeText(s.dir() + "/b5", "a file, not a folder");
  EXPECT_EQ(s.list(), (std::vector<std::string>{"b1", "T2-grid", "T2-ref", "b2", "T3-grid", "b10"}));
  fs::remove_all(dir);
}

TEST(Spool, TheQuotaRemovesTheOldestFinishedSubmissionFirstAndNeverAnUnfinishedOne) {
  // Reference: spool.h, create() removes the oldest finished submissions while over the
  // quota, never an unfinished one (arrays.json finished=false), and throws JobRefused with
  // 507 when it still does not fit. The quota is set from the bytes the spool holds, so that
  // one removal makes room.
  const std::string dir = freshDir("quota");
  const std::string model(2000, ' ');
  {
    Spool s(dir, kLarge, 64);
    for (const std::string n : {"b1", "b2", "b3"}) s.create(n, {model});
    markFinished(s, "b2");
    markFinished(s, "b3");
  }
  const std::uint64_t used = Spool(dir, kLarge, 64).bytes();
  ASSERT_GT(used, 3 * model.size());
  // create() asks for at least the model's size: over the quota by one byte less than that.
  Spool tight(dir, used + model.size() - 1, 64);
  tight.create("b4", {model});
  EXPECT_EQ(tight.list(), (std::vector<std::string>{"b1", "b3", "b4"}));  // b1 is unfinished
  EXPECT_EQ(readText(fs::path(tight.folder("b1")) / "task-0.json"), model);
  EXPECT_LE(tight.bytes(), used + model.size() - 1);
  // More than the quota: the finished b3 goes, b1 and b4 (unfinished) stay, and it is refused.
  try {
    tight.create("b5", {std::string(used + model.size(), ' ')});
    ADD_FAILURE() << "b5 was accepted";
  } catch (const JobRefused& e) {
    EXPECT_EQ(e.httpStatus(), 507);
  }
  EXPECT_EQ(tight.list(), (std::vector<std::string>{"b1", "b4"}));
  EXPECT_EQ(readText(fs::path(tight.folder("b4")) / "task-0.json"), model);
  fs::remove_all(dir);
}

TEST(Spool, WhenEverySubmissionIsUnfinishedANewOneThatDoesNotFitIsRefused) {
  // Reference: spool.h (507, unfinished submissions never removed).
  const std::string dir = freshDir("unfinished");
  const std::string model(3000, ' ');
  {
    Spool s(dir, kLarge, 64);
    s.create("b1", {model});
    s.create("b2", {model, model});
  }
  const std::uint64_t used = Spool(dir, kLarge, 64).bytes();
  Spool tight(dir, used + 100, 64);
  try {
    tight.create("b3", {model});
    ADD_FAILURE() << "b3 was accepted";
  } catch (const JobRefused& e) {
    EXPECT_EQ(e.httpStatus(), 507);
  }
  EXPECT_EQ(tight.list(), (std::vector<std::string>{"b1", "b2"}));
  EXPECT_EQ(tight.bytes(), used);  // nothing removed
  fs::remove_all(dir);
}

TEST(Spool, MaxKeptRemovesTheOldestFinishedSubmissionsBeyondTheCount) {
  // Reference: spool.h, "while over the quota or the count", the oldest finished first;
  // unfinished ones are never removed, so the count then does not hold.
  const std::string dir = freshDir("count");
  Spool s(dir, kLarge, 2);
  s.create("b1", {"{}"});
  s.create("b2", {"{}"});
  markFinished(s, "b1");
  markFinished(s, "b2");
  s.create("b3", {"{}"});
  EXPECT_EQ(s.list(), (std::vector<std::string>{"b2", "b3"}));
  s.create("b4", {"{}"});  // b3 is unfinished: the finished b2 goes
  EXPECT_EQ(s.list(), (std::vector<std::string>{"b3", "b4"}));
  s.create("b5", {"{}"});  // nothing finished to remove
  EXPECT_EQ(s.list(), (std::vector<std::string>{"b3", "b4", "b5"}));
  markFinished(s, "b4");
  s.create("b6", {"{}"});  // b4 is the only finished one; b3 stays, still 3 > 2
  EXPECT_EQ(s.list(), (std::vector<std::string>{"b3", "b5", "b6"}));
  fs::remove_all(dir);
}

// The models folder's scene with a modes file, parsed (it must be valid).
spec::Model modesFileModel(std::string& text) {
  text = io::readFile(std::string(FLEXMBD_MODELS_DIR) + "/slider-crank-modes-file.json");
  spec::Model m;
  const auto issues = io::parseModel(text, m);
  EXPECT_TRUE(issues.empty());
  return m;
}

TEST(Spool, ATaskModelNamesItsModesFileByAnAbsolutePathAndIsOtherwiseTheSameSpec) {
  // Reference: io::writeModel of the spec it came from (its round trip is tested in
  // tests/io/test_model_writer.cpp), and loadModel from another folder, which reads the
  // modes file only when the path is absolute.
  std::string text;
  const spec::Model m = modesFileModel(text);
  std::size_t modal = m.bodies.size();
  for (std::size_t i = 0; i < m.bodies.size(); ++i)
    if (!m.bodies[i].formulation.modes_file.empty()) modal = i;
  ASSERT_LT(modal, m.bodies.size()) << "models/slider-crank-modes-file.json has no modes_file";
  const std::string relative = m.bodies[modal].formulation.modes_file;
  ASSERT_TRUE(fs::path(relative).is_relative()) << relative;

  const std::string task = taskModelText(m, FLEXMBD_MODELS_DIR);
  spec::Model back;
  ASSERT_TRUE(io::parseModel(task, back).empty()) << task;
  const std::string file = back.bodies[modal].formulation.modes_file;
  EXPECT_EQ(file, fs::absolute(fs::path(FLEXMBD_MODELS_DIR) / relative).lexically_normal().string());
  EXPECT_TRUE(fs::path(file).is_absolute());
  EXPECT_TRUE(fs::is_regular_file(file)) << file;
  back.bodies[modal].formulation.modes_file = relative;
  EXPECT_EQ(io::writeModel(back), io::writeModel(m));

  // From a folder that has no modes/: the task's file loads, the original does not.
  const std::string elsewhere = freshDir("elsewhere");
  fs::create_directories(elsewhere);
  EXPECT_TRUE(loadModel(task, elsewhere, {}, Compile::No).ok());
  EXPECT_FALSE(loadModel(text, elsewhere, {}, Compile::No).ok());
  // Already absolute: unchanged, whatever the base folder.
  spec::Model absolute = back;
  absolute.bodies[modal].formulation.modes_file = file;
  EXPECT_EQ(taskModelText(absolute, "/no/such/folder"), task);
  // No modes file: the model as io::writeModel writes it.
  spec::Model plain;
  ASSERT_TRUE(io::parseModel(testing::pendulum(), plain).empty());
  EXPECT_EQ(taskModelText(plain, "/no/such/folder"), io::writeModel(plain));
  fs::remove_all(elsewhere);
}

TEST(Spool, TheTaskScriptRunsFlexmbdAndItsOutcomeIsTheSameRunAsInThisProcess) {
  // Reference: the same model run in this process (Simulation::run, deterministic), row by
  // row with ==; task.sh is run as sbatch would (SLURM_ARRAY_TASK_ID, the binary and the
  // folder as arguments) on the flexmbd binary of this build. An invalid model's task ends
  // "invalid" with exit code 2 (README.md, exit statuses).
  const std::string dir = freshDir("task");
  Spool s(dir, kLarge, 8);
  const std::string text = testing::pendulum(0.05, 1e-2);
  spec::Model m;
  ASSERT_TRUE(io::parseModel(text, m).empty());
  s.create("b1", {taskModelText(m, FLEXMBD_MODELS_DIR), R"({"name": "bad", "bodies": 3})"});
  const std::string f = s.folder("b1");
  for (int k : {0, 1}) {
    const CommandResult r = runCommand(
        {"env", "SLURM_ARRAY_TASK_ID=" + std::to_string(k), f + "/task.sh", FLEXMBD_BINARY, f}, 120);
    EXPECT_EQ(r.exit_code, k == 0 ? 0 : 2) << r.err << r.error;
  }
  TaskOutcome o;
  ASSERT_TRUE(s.outcome("b1", 0, o));
  EXPECT_EQ(o.status, "ok") << o.error;
  EXPECT_EQ(o.exit_code, 0);
  EXPECT_EQ(o.error, "");
  EXPECT_GT(o.steps, 0);

  LoadedModel here = loadModel(text, FLEXMBD_MODELS_DIR);
  ASSERT_TRUE(here.ok());
  std::vector<double> rows;
  const RunResult r = here.sim->run([&](double t, const std::vector<double>& v) {
    rows.push_back(t);
    rows.insert(rows.end(), v.begin(), v.end());
  });
  ASSERT_EQ(r.status, "ok");
  EXPECT_EQ(o.columns, here.sim->columns());
  EXPECT_EQ(o.rows, rows);
  EXPECT_EQ(o.t, r.t);
  EXPECT_EQ(o.steps, r.stats.steps);

  ASSERT_TRUE(s.outcome("b1", 1, o));
  EXPECT_EQ(o.status, "invalid");
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.error.find("bodies"), std::string::npos) << o.error;
  EXPECT_TRUE(o.rows.empty());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace flexmbd::server
