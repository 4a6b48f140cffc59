// GET /api/runs/{id}/vtk against a real server on loopback (docs/server.md): a finished run's
// ParaView files as a POSIX tar, unpacked by GNU tar and read back by Debian's VTK
// (tests/io/vtk_check.py) against the run's own CSV; 404 and 409 with a message otherwise (not
// ended, past the recording limit, recovered after a restart); and the ustar header against the
// format (POSIX.1-1988 ustar: fields, octal, checksum).
// Eigen first: glibc's <resolv.h>, pulled in by asio and httplib, breaks it (DEVELOPERS.md).
#include "io/model_files.h"
#include "model_loader.h"
#include "support/vtk_check.h"
#include "vtk_archive.h"

#include "live_server.h"
#include "test_models.h"

#include <gtest/gtest.h>

#include <httplib.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>

namespace flexmbd::server {
namespace {

using nlohmann::json;
using testing::LiveServer;

json waitEnd(httplib::Client& c, const std::string& id) {
  json st;
  for (int i = 0; i < 3000; ++i) {
    st = json::parse(c.Get(("/api/runs/" + id).c_str())->body);
    const std::string s = st["status"];
    if (s == "done" || s == "failed" || s == "cancelled") return st;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ADD_FAILURE() << "run " << id << " did not end: " << st.dump();
  return st;
}

std::string start(httplib::Client& c, const json& body) {
  auto r = c.Post("/api/runs", body.dump(), "application/json");
  EXPECT_TRUE(r && r->status == 202) << (r ? r->body : "no answer");
  return r ? json::parse(r->body).value("id", "") : "";
}

TEST(RestVtk, AFinishedRunGivesItsParaViewFilesAsATarThatTheVtkReaderReads) {
  // The mixed seed scene: rigid crank, modal rod, rigid slider with position and velocity
  // sensors at its centre of mass.
  LiveServer s;
  const std::string text =
      io::readFile(std::string(FLEXMBD_MODELS_DIR) + "/flexible-slider-crank.json");
  s.writeModel("crank", text);
  httplib::Client c("127.0.0.1", s.port);
  const std::string id = start(c, {{"model", "crank"}, {"set", {{"solver.t_end", 0.05}}}});
  ASSERT_EQ(waitEnd(c, id)["status"], "done");
  const auto r = c.Get(("/api/runs/" + id + "/vtk").c_str());
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/x-tar");
  EXPECT_EQ(r->get_header_value("Content-Disposition"),
            "attachment; filename=\"crank-" + id + "-vtk.tar\"");
  EXPECT_EQ(r->body.size() % 512, 0u);
  // Unpacked by GNU tar (which checks every header's checksum), next to the run's CSV.
  const std::string dir = s.dir + "/vtk";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/run.tar", std::ios::binary) << r->body;
  ASSERT_EQ(std::system(("tar -xf '" + dir + "/run.tar' -C '" + dir + "'").c_str()), 0);
  EXPECT_TRUE(std::filesystem::exists(dir + "/crank_000050.vtu"));  // 51 rows: 0 .. 0.05 s
  std::ofstream(dir + "/run.csv")
      << c.Get(("/api/runs/" + id + "/result?format=csv").c_str())->body;
  // The frames hold q and v as float32 (7 significant digits): positions of at most 0.5 m and
  // velocities of at most about 1 m/s agree with the double sensors to within 1e-6.
  const LoadedModel m = loadModel(text, FLEXMBD_MODELS_DIR, {}, Compile::No);
  const test::VtkChecked check = test::checkVtk(
      dir + "/crank.pvd " + dir + "/run.csv" + test::sensorArg("--point", m.spec, "slider") +
      test::sensorArg("--velocity", m.spec, "vslider") + test::sensorArg("--point", m.spec, "mid") +
      " --tol 1e-6 --joints " + std::to_string(m.spec.joints.size()));
  EXPECT_EQ(check.code, 0) << check.out;
}

TEST(RestVtk, AnUnknownRunGets404ARunningOne409AndACancelledOneItsFramesSoFar) {
  ServerOptions o;
  o.runs.workers = 1;
  LiveServer s(o);
  s.writeModel("pend", testing::pendulum());
  httplib::Client c("127.0.0.1", s.port);
  auto r = c.Get("/api/runs/r999/vtk");
  EXPECT_EQ(r->status, 404);
  EXPECT_EQ(json::parse(r->body)["error"], "no run 'r999'");
  // Running: 409 until it has ended; cancelled, its frames so far are given.
  const std::string id =
      start(c, {{"model", "pend"}, {"set", {{"solver.t_end", 1e4}, {"solver.output_step", 1.0}}}});
  for (int i = 0;
       i < 200 && json::parse(c.Get(("/api/runs/" + id).c_str())->body)["status"] != "running"; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  r = c.Get(("/api/runs/" + id + "/vtk").c_str());
  EXPECT_EQ(r->status, 409);
  EXPECT_NE(
      json::parse(r->body)["error"].get<std::string>().find("ParaView files need a finished run"),
      std::string::npos)
      << r->body;
  c.Delete(("/api/runs/" + id).c_str());
  EXPECT_EQ(waitEnd(c, id)["status"], "cancelled");
  r = c.Get(("/api/runs/" + id + "/vtk").c_str());
  EXPECT_EQ(r->status, 200);
}

TEST(RestVtk, ARunPastTheRecordingLimitGets409) {
  ServerOptions o;
  o.runs.max_frame_bytes = 100;  // less than one frame with its velocities
  LiveServer s(o);
  s.writeModel("pend", testing::pendulum());
  httplib::Client c("127.0.0.1", s.port);
  const std::string id = start(c, {{"model", "pend"}, {"set", {{"solver.t_end", 0.05}}}});
  EXPECT_EQ(waitEnd(c, id)["frames_truncated"], true);
  const auto r = c.Get(("/api/runs/" + id + "/vtk").c_str());
  EXPECT_EQ(r->status, 409);
  EXPECT_NE(json::parse(r->body)["error"].get<std::string>().find("recording limit"),
            std::string::npos)
      << r->body;
}

TEST(RestVtk, ARunRecoveredAfterARestartGets409) {
  // A results folder keeps a run's rows, not its frames (docs/server.md).
  ServerOptions o;
  o.results = ::testing::TempDir() + "/vtk_results_" + std::to_string(getpid());
  std::filesystem::remove_all(o.results);
  std::string id;
  {
    LiveServer s(o);
    s.writeModel("pend", testing::pendulum());
    httplib::Client c("127.0.0.1", s.port);
    id = start(c, {{"model", "pend"}, {"set", {{"solver.t_end", 0.02}}}});
    ASSERT_EQ(waitEnd(c, id)["status"], "done");
    EXPECT_EQ(c.Get(("/api/runs/" + id + "/vtk").c_str())->status, 200);
  }
  LiveServer again(o);
  httplib::Client c("127.0.0.1", again.port);
  const auto r = c.Get(("/api/runs/" + id + "/vtk").c_str());
  EXPECT_EQ(r->status, 409);
  EXPECT_NE(json::parse(r->body)["error"].get<std::string>().find("no recorded frames"),
            std::string::npos)
      << r->body;
}

TEST(RestVtk, TarHeadersFollowUstar) {
  // POSIX ustar: name at 0, mode 100, size at 124 (11 octal digits and NUL), typeflag '0' at
  // 156, magic "ustar\0" "00" at 257; the checksum at 148 is the byte sum with its own field
  // as spaces, in six octal digits, NUL, space.
  const std::string h = tarHeader("a.vtu", 1000, 1700000000);
  ASSERT_EQ(h.size(), 512u);
  EXPECT_EQ(h.substr(0, 6), std::string("a.vtu\0", 6));
  EXPECT_EQ(h.substr(124, 12), std::string("00000001750\0", 12));
  EXPECT_EQ(h[156], '0');
  EXPECT_EQ(h.substr(257, 8), std::string("ustar\0"
                                          "00",
                                          8));
  unsigned sum = 0;
  for (int i = 0; i < 512; ++i)
    sum += (i >= 148 && i < 156) ? ' ' : static_cast<unsigned char>(h[i]);
  EXPECT_EQ(std::stoul(h.substr(148, 6), nullptr, 8), sum);
  EXPECT_EQ(h.substr(154, 2), std::string("\0 ", 2));
  EXPECT_EQ(tarPadding(1000).size(), 24u);
  EXPECT_EQ(tarPadding(1024).size(), 0u);
  EXPECT_THROW(tarHeader(std::string(100, 'x'), 1, 0), std::invalid_argument);
}

}  // namespace
}  // namespace flexmbd::server
