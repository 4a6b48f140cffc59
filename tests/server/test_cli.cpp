// The flexmbd command line, run as a process: exit codes, CSV and summary, --set, bad input
// leaves the output untouched, a failed run keeps its rows.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "io/csv.h"
#include "support/fixture.h"
#include "support/vtk_check.h"

// Last: glibc's <resolv.h>, pulled in by httplib, breaks Eigen headers included after it.
#include <httplib.h>

namespace flexmbd {
namespace {

struct Result {
  int code;
  std::string out, err;
};

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// A file name of this process's own (ctest runs tests as parallel processes).
std::string tempPath(const std::string& name) {
  return ::testing::TempDir() + "/" + std::to_string(getpid()) + "_" + name;
}

Result runCli(const std::string& args) {
  const std::string out = tempPath("cli_out.txt"), err = tempPath("cli_err.txt");
  const std::string cmd = std::string(FLEXMBD_BINARY) + " " + args + " >" + out + " 2>" + err;
  const int st = std::system(cmd.c_str());
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, slurp(out), slurp(err)};
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = tempPath(name);
  std::ofstream(path) << text;
  return path;
}

std::string lastLine(const std::string& s) {
  std::string t = s;
  while (!t.empty() && t.back() == '\n') t.pop_back();
  return t.substr(t.rfind('\n') == std::string::npos ? 0 : t.rfind('\n') + 1);
}

const std::string kModels = FLEXMBD_MODELS_DIR;

TEST(Cli, RunWritesCsvAndEndsWithAJsonSummary) {
  const std::string csv = tempPath("pendulum.csv");
  const Result r = runCli("run " + kModels + "/pendulum.json --out " + csv + " --t-end 0.1 --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string summary = lastLine(r.err);
  // 100 steps of 1 ms, the first of them taken as 5 soft-start pieces by HHT: 104 accepted.
  EXPECT_EQ(summary.rfind("{\"status\":\"ok\",\"steps\":104,\"cpu_s\":", 0), 0u) << summary;
  EXPECT_NE(summary.find("\"t\":0.1,"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"rtf\":"), std::string::npos) << summary;
  const std::string text = slurp(csv);
  EXPECT_EQ(text.rfind("t,ball.x,ball.y,ball.z,e.kinetic,e.potential,e.strain,e.total,"
                       "c.position,c.velocity,pivot.fx,pivot.fy,pivot.fz,pivot.tx,pivot.ty,pivot.tz\n", 0), 0u);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1 + 11);
}

TEST(Cli, NumbersReadBackExactly) {
  // The CSV on stdout is the same run as the library's: compare the last row bit for bit.
  const Result r = runCli("run " + kModels + "/pendulum.json --t-end 0.05 --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  std::string json = test::readModel("pendulum.json");
  ASSERT_TRUE(io::applyOverrides(json, {{"solver.t_end", "0.05"}}).empty());
  auto sim = test::build(json);
  std::vector<double> last;
  double t_last = 0;
  sim->run([&](double t, const std::vector<double>& v) { last = v, t_last = t; });
  std::string expected = io::formatNumber(t_last);
  for (double x : last) expected += "," + io::formatNumber(x);
  EXPECT_EQ(lastLine(r.out), expected);
  std::stringstream row(lastLine(r.out));
  std::string cell;
  std::getline(row, cell, ',');
  for (double x : last) {
    std::getline(row, cell, ',');
    EXPECT_EQ(std::strtod(cell.c_str(), nullptr), x);
  }
}

TEST(Cli, SetOverridesAndBadPaths) {
  Result r = runCli("run " + kModels + "/double-pendulum.json --quiet --set solver.t_end=0.02 "
                    "--set bodies.lower.material.density=1000 --set solver.integrator=abm-pece");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(lastLine(r.err).find("\"steps\":20"), std::string::npos) << r.err;
  r = runCli("run " + kModels + "/double-pendulum.json --set bodies.nobody.mass=1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bodies.nobody"), std::string::npos) << r.err;
  r = runCli("run " + kModels + "/double-pendulum.json --set solver.stepp=1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("solver.stepp"), std::string::npos) << r.err;
}

TEST(Cli, AModelAboveTheSizeLimitExitsTwoUnlessTheLimitIsRaised) {
  // 100000000 cable elements: refused at the key, before anything is built (issue 15).
  Result r = runCli("run " + kModels + "/seed-flexible-cantilever.json "
                    "--set bodies.beam.formulation.elements=100000000");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bodies.beam.formulation.elements: 100000000 elements need about"),
            std::string::npos) << r.err;
  EXPECT_NE(r.err.find("run --max-model-gb"), std::string::npos) << r.err;
  // A limit below the seed model's own size refuses it; the default lets it run.
  r = runCli("run " + kModels + "/seed-flexible-cantilever.json --t-end 0.001 --quiet --max-model-gb 1e-6");
  EXPECT_EQ(r.code, 2) << r.err;
  r = runCli("run " + kModels + "/seed-flexible-cantilever.json --t-end 0.001 --quiet");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(runCli("run " + kModels + "/pendulum.json --max-model-gb lots").code, 1);
}

TEST(Cli, InvalidModelsExitTwoListEveryProblemAndWriteNothing) {
  const std::string model = writeTemp("bad.json", R"J({"bodies": [
      {"name": "ball", "type": "rigid", "mass": -1, "inertia": [1, 1, 1], "colour": "red"}],
    "joints": [{"name": "j", "type": "spherical", "a": {"body": "ghost"}, "b": {"body": "ground"}}]})J");
  const std::string csv = writeTemp("keep.csv", "precious\n");
  const Result r = runCli("run " + model + " --out " + csv);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(model + ": bodies.ball.mass: must be > 0"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("bodies.ball.colour"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("ghost"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(csv), "precious\n");
  // Empty file, non-finite number, point off its body, missing file.
  EXPECT_EQ(runCli("check " + writeTemp("empty.json", "")).code, 2);
  EXPECT_EQ(runCli("check " + writeTemp("inf.json", R"({"gravity": [0, 0, -1e999]})")).code, 2);
  const std::string off = writeTemp("off.json", R"J({"bodies": [{"name": "rod", "type": "beam",
      "from": [0, 0, 0], "to": [1, 0, 0], "section": {"shape": "circle", "diameter": 0.01},
      "material": {"density": 7800, "youngs_modulus": 2e11}, "formulation": {"type": "rigid"}}],
    "joints": [{"name": "j", "type": "spherical", "a": {"body": "rod", "s": 1.5}, "b": {"body": "ground"}}]})J");
  const Result o = runCli("check " + off);
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("joints.j.a.s"), std::string::npos) << o.err;
  EXPECT_EQ(runCli("check /nonexistent/model.json").code, 2);
}

TEST(Cli, FailedRunExitsThreeAndKeepsRows) {
  // abm-pece at omega h = 1.6, past its stability limit: the energy grows for a few steps until
  // the conservative-energy check stops the run.
  const std::string model = writeTemp("stiff.json", R"J({"gravity": [0, 0, 0],
    "bodies": [{"name": "m", "type": "rigid", "mass": 1.0, "inertia": [0.01, 0.01, 0.01], "position": [1.01, 0, 0]}],
    "forces": [{"name": "s", "type": "spring_damper", "a": {"body": "m"}, "b": {"body": "ground"},
                "stiffness": 1e5, "free_length": 1.0}],
    "sensors": [{"name": "p", "type": "position", "at": {"body": "m"}}],
    "solver": {"t_end": 1.0, "integrator": "abm-pece", "step": 5e-3}})J");
  const std::string csv = tempPath("stiff.csv");
  const Result r = runCli("run " + model + " --out " + csv);
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("at t = "), std::string::npos) << r.err;
  EXPECT_NE(lastLine(r.err).find("\"status\":\"failed\""), std::string::npos) << r.err;
  const std::string text = slurp(csv);
  EXPECT_GE(std::count(text.begin(), text.end(), '\n'), 3);
}

TEST(Cli, WithASummaryFileBothOutputsAppearWholeTheSummaryLast) {
  // docs/slurm.md: a task's CSV and JSON summary are written through FILE.part and a rename,
  // so a reader never takes a half-written file for a finished one. The summary is the last
  // line `run` prints on stderr, with the exit code and the row count added.
  const std::string csv = tempPath("task.csv"), summary = tempPath("task.summary.json");
  std::remove(csv.c_str());
  std::remove(summary.c_str());
  const Result ok = runCli("run " + kModels + "/pendulum.json --t-end 0.05 --out " + csv +
                           " --summary " + summary + " --quiet");
  ASSERT_EQ(ok.code, 0) << ok.err;
  const std::string text = slurp(summary);
  EXPECT_NE(text.find("\"status\":\"ok\""), std::string::npos) << text;
  EXPECT_NE(text.find("\"exit_code\":0"), std::string::npos) << text;
  // The rows the CSV holds (header not counted), as the summary says.
  const std::string rows = slurp(csv);
  const long lines = std::count(rows.begin(), rows.end(), '\n') - 1;
  EXPECT_NE(text.find("\"rows\":" + std::to_string(lines)), std::string::npos) << text;
  EXPECT_FALSE(std::filesystem::exists(csv + ".part"));
  EXPECT_FALSE(std::filesystem::exists(summary + ".part"));
  // An invalid model: exit 2, and the summary says why.
  const std::string bad = writeTemp("bad_task.json", R"({"bodies": [{"name": "b", "type": "rigid", "mass": -1}]})");
  const Result invalid = runCli("run " + bad + " --out " + csv + " --summary " + summary);
  EXPECT_EQ(invalid.code, 2);
  EXPECT_NE(slurp(summary).find("\"status\":\"invalid\""), std::string::npos) << slurp(summary);
  EXPECT_EQ(runCli("run " + kModels + "/pendulum.json --summary " + summary).code, 1);  // needs --out
}

TEST(Cli, RunWithVtkWritesAParaViewSeriesThatMatchesTheSensors) {
  // docs/paraview.md: one .vtu per CSV row and MODEL.pvd, read back by Debian's VTK; the ANCF
  // beam's midpoint against the `mid` sensor (positions written exactly: 1e-9 m).
  const std::string dir = tempPath("vtk_ancf"), csv = tempPath("vtk_ancf.csv");
  std::filesystem::remove_all(dir);
  const std::string model = kModels + "/seed-modal-beam-ancf.json";
  const Result r = runCli("run " + model + " --t-end 0.02 --out " + csv + " --vtk " + dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("21 ParaView files ("), std::string::npos) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir + "/seed-modal-beam-ancf_000020.vtu"));
  const LoadedModel m = loadModel(io::readFile(model), kModels, {}, Compile::No);
  const test::VtkChecked c = test::checkVtk(dir + "/seed-modal-beam-ancf.pvd " + csv +
                                            test::sensorArg("--point", m.spec, "mid") +
                                            " --tol 1e-9 --zero-at-start --meshio");
  EXPECT_EQ(c.code, 0) << c.out;
}

TEST(Cli, AStaticAnalysisWritesOneVtkFilePerLoadStepAtItsLoadFactor) {
  // The static cantilever: 10 load steps, the .pvd's times the CSV's t (the load factor), the
  // tip against its sensor.
  const std::string dir = tempPath("vtk_static"), csv = tempPath("vtk_static.csv");
  std::filesystem::remove_all(dir);
  const std::string model = kModels + "/static-cantilever.json";
  const Result r = runCli("run " + model + " --out " + csv + " --vtk " + dir + " --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const LoadedModel m = loadModel(io::readFile(model), kModels, {}, Compile::No);
  const test::VtkChecked c = test::checkVtk(dir + "/static-cantilever.pvd " + csv +
                                            test::sensorArg("--point", m.spec, "tip") + " --tol 1e-9");
  EXPECT_EQ(c.code, 0) << c.out;
  EXPECT_NE(c.out.find("\"files\": 10,"), std::string::npos) << c.out;
}

TEST(Cli, RunWithAVtkFolderThatCannotBeMadeExitsOneAndWritesNothing) {
  // A file where the folder should be: the I/O error's exit status, before the CSV is opened.
  const std::string file = writeTemp("vtk_not_a_folder", "x"), csv = tempPath("vtk_none.csv");
  std::remove(csv.c_str());
  const Result r = runCli("run " + kModels + "/pendulum.json --t-end 0.01 --out " + csv +
                          " --vtk " + file + "/sub");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("--vtk " + file + "/sub: cannot make the folder"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(csv));
  EXPECT_EQ(runCli("run " + kModels + "/pendulum.json --vtk").code, 1);  // needs DIR
}

TEST(Cli, UsageErrorsExitOne) {
  EXPECT_EQ(runCli("").code, 1);
  EXPECT_EQ(runCli("frobnicate").code, 1);
  EXPECT_EQ(runCli("run").code, 1);
  EXPECT_EQ(runCli("run " + kModels + "/pendulum.json --bogus").code, 1);
}

TEST(Cli, CheckPrintsCoordinatesAndConstraints) {
  const Result r = runCli("check " + kModels + "/slider-crank.json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("crank: rigid, 7 coordinates"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("guide: prismatic, 5 equations"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("coordinates: 21, constraint equations: 20"), std::string::npos) << r.out;
}

TEST(Cli, ModesPrintsTheKeptFrequencies) {
  // seed-modal-beam: 4 fixed-interface + 10 constraint modes (3 translations at each of the
  // two pins and the load point, whose orientation is not used, and the spin about the axis)
  // - 6 rigid = 8 kept, ascending; the lowest is the free-free first bending mode,
  // (4.730^2 / 2 pi L^2) sqrt(EI / rho A) = 13.32 Hz (Euler-Bernoulli, Blevins Table 8-1),
  // which the Craig-Bampton set reproduces to 0.4 % (a Ritz bound from above).
  const Result r = runCli("modes " + kModels + "/seed-modal-beam.json beam");
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream in(r.out);
  std::vector<double> f;
  for (double x; in >> x;) f.push_back(x);
  ASSERT_EQ(f.size(), 8u) << r.out;
  EXPECT_TRUE(std::is_sorted(f.begin(), f.end()));
  const double EI = 207e9 * 0.1 * 1e-6 / 12, rhoA = 7.7;
  const double f1 = 4.730041 * 4.730041 / (2 * M_PI * 4) * std::sqrt(EI / rhoA);
  EXPECT_GE(f[0], f1 * (1 - 1e-4));
  EXPECT_NEAR(f[0] / f1, 1.0, 5e-3);
  EXPECT_NE(r.err.find("Craig-Bampton"), std::string::npos) << r.err;
  // A body that is not modal, and a body that does not exist: exit 2 with the reason.
  const Result rigid = runCli("modes " + kModels + "/slider-crank.json rod");
  EXPECT_EQ(rigid.code, 2);
  EXPECT_NE(rigid.err.find("not modal"), std::string::npos) << rigid.err;
  EXPECT_EQ(runCli("modes " + kModels + "/seed-modal-beam.json nobody").code, 2);
}

// A real `flexmbd serve` on ephemeral ports, started in the background: its pid, its HTTP
// port and what it printed.
struct Served {
  std::string pid, text;
  int port = -1;
};

// `results`: its results folder ("": none, --no-results).
Served startServe(const std::string& models, const std::string& tag, const std::string& results) {
  const std::string out = tempPath(tag + "_out.txt"), pidfile = tempPath(tag + ".pid");
  const std::string keep = results.empty() ? " --no-results" : " --results " + results;
  std::system((std::string(FLEXMBD_BINARY) + " serve --port 0 --ws-port 0 --models " + models + keep +
               " >" + out + " 2>&1 & echo $! >" + pidfile)
                  .c_str());
  Served s;
  for (int i = 0; i < 100 && s.text.find("http://") == std::string::npos; ++i) {
    usleep(50000);
    s.text = slurp(out);
  }
  s.pid = slurp(pidfile);
  while (!s.pid.empty() && s.pid.back() == '\n') s.pid.pop_back();
  const auto at = s.text.find("http://127.0.0.1:");
  if (at != std::string::npos) s.port = std::stoi(s.text.substr(at + 17));
  return s;
}

// Gone, or a zombie waiting for a reaper (containers may have none as PID 1).
bool alive(const std::string& pid) {
  return std::system(("ps -o stat= -p " + pid + " | grep -qv Z").c_str()) == 0;
}

// Sends SIGTERM and waits up to `seconds` for the process to end; whether it did.
bool stopsWithin(const std::string& pid, double seconds) {
  EXPECT_EQ(std::system(("kill -TERM " + pid).c_str()), 0);
  for (int i = 0; i < seconds / 0.05 && alive(pid); ++i) usleep(50000);
  return !alive(pid);
}

TEST(Cli, ServeListensPrintsTheUrlAndStopsOnSigterm) {
  // A real `flexmbd serve` on an ephemeral port: the URL on standard output, the models API
  // answering, and a clean exit 0 on SIGTERM.
  // Its results folder its own (the default is next to the models folder).
  const std::string results = tempPath("serve_results");
  std::system(("rm -rf " + results).c_str());
  const Served s = startServe(kModels, "serve", results);
  ASSERT_GT(s.port, 0) << s.text;
  httplib::Client client("127.0.0.1", s.port);
  const auto r = client.Get("/api/models");
  ASSERT_TRUE(r);
  EXPECT_NE(r->body.find("seed-modal-beam"), std::string::npos);
  EXPECT_NE(s.text.find("default model: seed-modal-beam"), std::string::npos) << s.text;
  // A long run is going when SIGTERM comes: it is cancelled, and the server still stops.
  const auto run = client.Post("/api/runs",
                               R"({"model": "pendulum", "set": {"solver.t_end": 1e5, "solver.output_step": 1}})",
                               "application/json");
  ASSERT_TRUE(run);
  EXPECT_EQ(run->status, 202) << run->body;
  bool running = false;
  for (int i = 0; i < 100 && !running; ++i) {
    usleep(20000);
    const auto st = client.Get("/api/runs/r1");
    running = st && st->body.find("\"status\":\"running\"") != std::string::npos;
  }
  EXPECT_TRUE(running);
  EXPECT_TRUE(stopsWithin(s.pid, 2.0)) << "still running";
  // The run it stopped is recorded as interrupted (docs/server.md, "Results folder").
  EXPECT_NE(slurp(results + "/r1.run").find(R"("status":"interrupted")"), std::string::npos);
}

TEST(Cli, ServeStopsWithinTwoSecondsOfSigtermWhileARequestIsValidatingAHugeModel) {
  // The seed's modal beam from 100000 FE elements: validating it (the FE model, its modes)
  // takes minutes and about 1.5 GB. SIGTERM comes while a PUT is validating it: the server
  // stops within 2 s (the issue's bound) and writes nothing.
  const std::string models = tempPath("sigterm_models");
  std::filesystem::create_directories(models);
  const Served s = startServe(models, "sigterm", "");
  ASSERT_GT(s.port, 0) << s.text;
  std::string big = slurp(kModels + "/seed-modal-beam.json");
  const auto at = big.find("\"fe_elements\": 20");
  ASSERT_NE(at, std::string::npos);
  big.replace(at, 18, "\"fe_elements\": 100000");
  std::thread put([&] {
    httplib::Client client("127.0.0.1", s.port);
    client.set_read_timeout(30, 0);
    client.Put("/api/models/big", big, "application/json");  // no answer is expected
  });
  usleep(500000);  // the request is being validated
  EXPECT_TRUE(stopsWithin(s.pid, 2.0)) << "still running 2 s after SIGTERM";
  put.join();
  EXPECT_FALSE(std::filesystem::exists(models + "/big.json"));
  if (alive(s.pid)) std::system(("kill -KILL " + s.pid).c_str());
}

}  // namespace
}  // namespace flexmbd
