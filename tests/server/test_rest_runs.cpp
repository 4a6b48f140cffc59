// Runs and batches of `flexmbd serve` over REST against a real server on loopback
// (interfaces.md section 3): stored and inline models with overrides, status, results as CSV
// and JSON, failed runs that keep their rows, cancel, the queue limit (429), a batch sweep and
// its summary table, the schema, and every error path with a 4xx and a message.
#include "live_server.h"
#include "test_models.h"

#include <gtest/gtest.h>

#include <httplib.h>

#include <chrono>
#include <cmath>
#include <sstream>
#include <nlohmann/json.hpp>

namespace flexmbd::server {
namespace {

using nlohmann::json;
using testing::LiveServer;

const std::string kPendulum = testing::pendulum();

// A stiff spring integrated explicitly past its stability limit (omega h = 1.6): diverges
// after a few steps (as in the CLI's failed-run test).
const char* kDiverging = R"J({"gravity": [0, 0, 0],
  "bodies": [{"name": "m", "type": "rigid", "mass": 1.0, "inertia": [0.01, 0.01, 0.01], "position": [1.01, 0, 0]}],
  "forces": [{"name": "s", "type": "spring_damper", "a": {"body": "m"}, "b": {"body": "ground"},
              "stiffness": 1e5, "free_length": 1.0}],
  "sensors": [{"name": "p", "type": "position", "at": {"body": "m"}}],
  "solver": {"t_end": 1.0, "integrator": "abm-pece", "step": 5e-3}})J";

json post(httplib::Client& c, const std::string& path, const json& body, int expect) {
  auto r = c.Post(path.c_str(), body.dump(), "application/json");
  EXPECT_TRUE(r);
  if (!r) return json();
  EXPECT_EQ(r->status, expect) << r->body;
  return json::parse(r->body);
}

// Polls a run until it has ended; its last status.
json waitRun(httplib::Client& c, const std::string& id, double seconds = 60) {
  json st;
  for (int i = 0; i < seconds * 50; ++i) {
    auto r = c.Get(("/api/runs/" + id).c_str());
    if (!r) break;
    st = json::parse(r->body);
    const std::string s = st["status"];
    if (s == "done" || s == "failed" || s == "cancelled") return st;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ADD_FAILURE() << "run " << id << " did not end: " << st.dump();
  return st;
}

TEST(RestRuns, AStoredModelRunsWithOverridesAndGivesItsResultsAsCsvAndJson) {
  LiveServer s;
  s.writeModel("pend", kPendulum);
  httplib::Client c("127.0.0.1", s.port);
  const auto wall0 = std::chrono::steady_clock::now();
  const json started = post(c, "/api/runs", {{"model", "pend"}, {"set", {{"solver.t_end", 0.3}}}}, 202);
  const std::string id = started["id"];
  // A 0.3 s pendulum may already have ended by the time the answer is written.
  const std::string first = started["status"];
  EXPECT_TRUE(first == "queued" || first == "running" || first == "done") << started;
  const json st = waitRun(c, id);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  EXPECT_EQ(st["status"], "done") << st;
  EXPECT_DOUBLE_EQ(st["t"].get<double>(), 0.3);  // the override took
  EXPECT_EQ(st["t_end"], 0.3);
  EXPECT_GT(st["steps"].get<long>(), 290);
  // cpu_s is the CPU time of the one thread that ran it: positive, and no more than the wall
  // time this test saw pass from the request to the end.
  const double cpu = st["cpu_s"].get<double>();
  EXPECT_GT(cpu, 0.0);
  EXPECT_LE(cpu, wall);
  EXPECT_TRUE(st["error"].is_null());
  EXPECT_EQ(st["rows"], 31);

  auto r = c.Get(("/api/runs/" + id + "/result?format=csv").c_str());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->get_header_value("Content-Type"), "text/csv");
  EXPECT_EQ(r->body.substr(0, r->body.find('\n')),
            "t,ball.x,ball.y,ball.z,e.kinetic,e.potential,e.strain,e.total");
  EXPECT_EQ(std::count(r->body.begin(), r->body.end(), '\n'), 32);
  // The same through Accept, and as JSON columns.
  r = c.Get(("/api/runs/" + id + "/result").c_str(), {{"Accept", "text/csv"}});
  EXPECT_EQ(r->get_header_value("Content-Type"), "text/csv");
  r = c.Get(("/api/runs/" + id + "/result").c_str());
  const json res = json::parse(r->body);
  EXPECT_EQ(res["columns"][0], "t");
  const auto& t = res["t"];
  const auto& x = res["ball.x"];
  const auto& z = res["ball.z"];
  ASSERT_EQ(t.size(), 31u);
  EXPECT_EQ(t[0], 0.0);
  EXPECT_DOUBLE_EQ(t[30].get<double>(), 0.3);
  // Reference: the ball stays on its 1 m circle about the pivot (the revolute joint).
  for (std::size_t i = 0; i < t.size(); ++i)
    EXPECT_NEAR(std::hypot(x[i].get<double>(), z[i].get<double>()), 1.0, 1e-6);
  // And the energy is conserved by HHT to its numerical damping (small over 0.3 s).
  EXPECT_NEAR(res["e.total"][30].get<double>(), 0.0, 1e-3);
  // Listed.
  const json list = json::parse(c.Get("/api/runs")->body);
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0]["id"], id);
  EXPECT_EQ(list[0]["model"], "pend");
}

TEST(RestRuns, AnInlineModelRunsAndAFailedRunSaysWhyAndKeepsItsRows) {
  LiveServer s;
  httplib::Client c("127.0.0.1", s.port);
  const json inline_run = post(c, "/api/runs", {{"model", json::parse(kPendulum)}}, 202);
  EXPECT_EQ(waitRun(c, inline_run["id"])["status"], "done");
  const json failing = post(c, "/api/runs", {{"model", json::parse(kDiverging)}}, 202);
  const json st = waitRun(c, failing["id"]);
  EXPECT_EQ(st["status"], "failed");
  const std::string why = st["error"];
  EXPECT_NE(why.find("at t = "), std::string::npos) << why;
  EXPECT_GE(st["rows"].get<int>(), 2);
  const auto r = c.Get(("/api/runs/" + st["id"].get<std::string>() + "/result?format=csv").c_str());
  EXPECT_EQ(r->get_header_value("X-Run-Status"), "failed");
  EXPECT_GE(std::count(r->body.begin(), r->body.end(), '\n'), 3);
}

TEST(RestRuns, BadRequestsGetA4xxWithAMessage) {
  LiveServer s;
  s.writeModel("pend", kPendulum);
  httplib::Client c("127.0.0.1", s.port);
  auto message = [](const json& j) { return j.contains("error") ? j["error"].get<std::string>() : j.dump(); };
  EXPECT_NE(message(post(c, "/api/runs", json::array(), 400)).find("object"), std::string::npos);
  auto r = c.Post("/api/runs", "{not json", "application/json");
  EXPECT_EQ(r->status, 400);
  EXPECT_NE(message(json::parse(r->body)).find("not valid JSON"), std::string::npos);
  EXPECT_NE(message(post(c, "/api/runs", json::object(), 400)).find("model"), std::string::npos);
  post(c, "/api/runs", {{"model", "nothing-here"}}, 404);
  post(c, "/api/runs", {{"model", "../etc/passwd"}}, 400);
  post(c, "/api/runs", {{"model", 3}}, 400);
  post(c, "/api/runs", {{"model", "pend"}, {"colour", 1}}, 400);
  post(c, "/api/runs", {{"model", "pend"}, {"set", "solver.step=1"}}, 400);
  // An override path that names nothing, and one that makes the model invalid: every
  // problem with its path.
  json e = post(c, "/api/runs", {{"model", "pend"}, {"set", {{"bodies.nobody.mass", 1}}}}, 400);
  ASSERT_TRUE(e.contains("errors")) << e;
  EXPECT_NE(e["errors"][0]["path"].get<std::string>().find("bodies.nobody"), std::string::npos) << e;
  e = post(c, "/api/runs", {{"model", "pend"}, {"set", {{"bodies.ball.mass", -1}, {"solver.step", 0}}}}, 400);
  ASSERT_EQ(e["errors"].size(), 2u) << e;
  EXPECT_EQ(e["errors"][0]["path"], "bodies.ball.mass");
  EXPECT_EQ(e["errors"][1]["path"], "solver.step");
  // Unknown runs and batches.
  EXPECT_EQ(c.Get("/api/runs/r999")->status, 404);
  EXPECT_EQ(c.Get("/api/runs/r999/result")->status, 404);
  EXPECT_EQ(c.Delete("/api/runs/r999")->status, 404);
  EXPECT_EQ(c.Get("/api/batch/b999")->status, 404);
  // A run that would record more than the server keeps is refused up front.
  e = post(c, "/api/runs", {{"model", "pend"}, {"set", {{"solver.t_end", 1e6}, {"solver.output_step", 1e-3}}}}, 400);
  EXPECT_EQ(e["errors"][0]["path"], "solver.output_step") << e;
  // Nothing was queued by any of these.
  EXPECT_EQ(json::parse(c.Get("/api/runs")->body).size(), 0u);
}

TEST(RestRuns, ARunCanBeCancelledAndAFullQueueGets429) {
  ServerOptions o;
  o.runs.workers = 1;
  o.runs.max_queued = 2;
  LiveServer s(o);
  s.writeModel("pend", kPendulum);
  httplib::Client c("127.0.0.1", s.port);
  // A long run occupies the only worker; two more fill the queue; the fourth is refused.
  const json longer = {{"model", "pend"}, {"set", {{"solver.t_end", 1e4}, {"solver.output_step", 1.0}}}};
  const std::string running = post(c, "/api/runs", longer, 202)["id"];
  for (int i = 0; i < 100; ++i) {
    if (json::parse(c.Get(("/api/runs/" + running).c_str())->body)["status"] == "running") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const std::string q1 = post(c, "/api/runs", longer, 202)["id"];
  const std::string q2 = post(c, "/api/runs", longer, 202)["id"];
  auto r = c.Post("/api/runs", longer.dump(), "application/json");
  EXPECT_EQ(r->status, 429) << r->body;
  EXPECT_EQ(r->get_header_value("Retry-After"), "1");
  EXPECT_NE(json::parse(r->body)["error"].get<std::string>().find("queued"), std::string::npos);
  // A batch that does not fit is refused whole.
  r = c.Post("/api/batch", json{{"model", "pend"}, {"sweep", {{"solver.step", {1e-3, 2e-3}}}}}.dump(),
             "application/json");
  EXPECT_EQ(r->status, 429) << r->body;
  // Cancel: the queued one at once, the running one at its next step.
  const json cq = json::parse(c.Delete(("/api/runs/" + q1).c_str())->body);
  EXPECT_EQ(cq["status"], "cancelled");
  EXPECT_EQ(cq["rows"], 0);
  const auto del = c.Delete(("/api/runs/" + running).c_str());
  ASSERT_EQ(del->status, 200);
  const json at_cancel = json::parse(del->body);  // its status just after the flag was set
  EXPECT_EQ(at_cancel["cancel"], "requested");
  const json cr = waitRun(c, running);
  EXPECT_EQ(cr["status"], "cancelled");
  // Stopped at the next step: the status it answered with was refreshed at most 1000 steps
  // (1 s: every output step and every 1000 steps of h = 1e-3) before the request, and the
  // flag is polled every step. A cancel that did not stop the run would go on to t = 1e4.
  const double t_cancel = at_cancel["t"].get<double>(), t_end = cr["t"].get<double>();
  EXPECT_GE(t_end, t_cancel);
  EXPECT_LE(t_end, t_cancel + 1.0 + 1e-3) << at_cancel << cr;
  // What it computed is kept: the rows it had, at most one more, all in its result.
  const int rows = cr["rows"].get<int>();
  EXPECT_GT(rows, 0);
  EXPECT_GE(rows, at_cancel["rows"].get<int>());
  EXPECT_LE(rows, at_cancel["rows"].get<int>() + 1);
  const auto kept = c.Get(("/api/runs/" + running + "/result?format=csv").c_str());
  EXPECT_EQ(std::count(kept->body.begin(), kept->body.end(), '\n'), rows + 1);  // and the header
  EXPECT_NE(cr["error"].get<std::string>().find("cancelled at t = "), std::string::npos) << cr;
  // Cancelling an ended run changes nothing and says so (DELETE is idempotent).
  const auto again = c.Delete(("/api/runs/" + running).c_str());
  EXPECT_EQ(again->status, 200);
  EXPECT_EQ(json::parse(again->body)["status"], "cancelled");
  EXPECT_EQ(json::parse(again->body)["cancel"], "the run had already ended");
  EXPECT_EQ(c.Delete(("/api/runs/" + q2).c_str())->status, 200);
  EXPECT_EQ(waitRun(c, q2)["status"], "cancelled");
}

TEST(RestRuns, ABatchSweepsTheCartesianProductAndSummarizesEachRun) {
  LiveServer s;
  s.writeModel("pend", kPendulum);
  httplib::Client c("127.0.0.1", s.port);
  // The step and the integrator change the motion by their error only: the six runs agree
  // with each other to 1e-4 m (the integrators' own error tests are in tests/integrators).
  nlohmann::ordered_json sweep;
  sweep["solver.step"] = {1e-3, 5e-4, 2.5e-4};
  sweep["solver.integrator"] = {"hht", "abm-pece"};
  nlohmann::ordered_json body;
  body["model"] = "pend";
  body["set"] = {{"solver.t_end", 0.4}};
  body["sweep"] = sweep;
  body["sensors"] = {"ball"};
  const auto wall0 = std::chrono::steady_clock::now();
  auto r = c.Post("/api/batch", body.dump(), "application/json");
  ASSERT_EQ(r->status, 202) << r->body;
  const json started = json::parse(r->body);
  ASSERT_EQ(started["runs"].size(), 6u);
  for (const auto& id : started["runs"]) waitRun(c, id);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const json b = json::parse(c.Get(("/api/batch/" + started["id"].get<std::string>()).c_str())->body);
  EXPECT_EQ(b["status"], "done");
  EXPECT_EQ(b["paths"], json::array({"solver.step", "solver.integrator"}));
  ASSERT_EQ(b["rows"].size(), 6u);
  // The last path varies fastest.
  EXPECT_EQ(b["rows"][0]["values"]["solver.step"], 1e-3);
  EXPECT_EQ(b["rows"][0]["values"]["solver.integrator"], "hht");
  EXPECT_EQ(b["rows"][1]["values"]["solver.integrator"], "abm-pece");
  EXPECT_EQ(b["rows"][1]["solver.integrator"], "abm-pece");  // also flat, as in the CSV
  EXPECT_EQ(b["rows"][1]["ball.z"], b["rows"][1]["final"]["ball.z"]);
  EXPECT_EQ(b["rows"][5]["values"]["solver.step"], 2.5e-4);
  EXPECT_EQ(b["rows"][5]["steps"], 1600);
  const double z0 = b["rows"][0]["final"]["ball.z"];
  for (const auto& row : b["rows"]) {
    EXPECT_EQ(row["status"], "done");
    // The CPU time of the thread that ran it: positive, at most the batch's wall time.
    EXPECT_GT(row["cpu_s"].get<double>(), 0.0);
    EXPECT_LE(row["cpu_s"].get<double>(), wall);
    EXPECT_EQ(row["final"].size(), 3u);  // only the chosen sensor's columns
    EXPECT_NEAR(row["final"]["ball.z"].get<double>(), z0, 1e-4) << row;
  }
  // A quarter of the step is four times the steps of the same integrator: more CPU time.
  EXPECT_GT(b["rows"][4]["cpu_s"].get<double>(), b["rows"][0]["cpu_s"].get<double>()) << b;
  EXPECT_GT(b["rows"][5]["cpu_s"].get<double>(), b["rows"][1]["cpu_s"].get<double>()) << b;
  // The same table as CSV.
  r = c.Get(("/api/batch/" + started["id"].get<std::string>() + "?format=csv").c_str());
  EXPECT_EQ(r->body.substr(0, r->body.find('\n')),
            "run,solver.step,solver.integrator,status,cpu_s,t,steps,ball.x,ball.y,ball.z");
  EXPECT_EQ(std::count(r->body.begin(), r->body.end(), '\n'), 7);
  // A sweep with an invalid value is refused whole, naming the run and the path.
  nlohmann::ordered_json bad = body;
  bad["sweep"] = {{"bodies.ball.mass", {1.0, -1.0}}};
  r = c.Post("/api/batch", bad.dump(), "application/json");
  ASSERT_EQ(r->status, 400) << r->body;
  const json e = json::parse(r->body)["errors"];
  ASSERT_EQ(e.size(), 1u) << e;
  EXPECT_EQ(e[0]["run"], 1);
  EXPECT_EQ(e[0]["path"], "bodies.ball.mass");
  bad["sweep"] = {{"bodies.ball.mass", json::array()}};
  EXPECT_EQ(c.Post("/api/batch", bad.dump(), "application/json")->status, 400);
  bad.erase("sweep");
  EXPECT_EQ(c.Post("/api/batch", bad.dump(), "application/json")->status, 400);
}

TEST(RestRuns, ABatchReportedDoneNeverCarriesARowStillRunning) {
  // Polled as fast as it answers while its runs end: every reply counts no more runs ended
  // ("finished") than its rows show ended, so a batch reported done has every row done. (The
  // batch was once counted after its rows were read: a run ending in between gave a done
  // batch with a row still running, which a client comparing tables then saw.)
  LiveServer s;
  s.writeModel("pend", kPendulum);
  httplib::Client c("127.0.0.1", s.port);
  nlohmann::ordered_json body;
  body["model"] = "pend";
  body["set"] = {{"solver.t_end", 4.0}};
  body["sweep"] = {{"solver.step", {1e-3, 2e-3, 5e-4, 2.5e-3}}, {"bodies.ball.mass", {1, 2, 3, 4}}};
  const json started = post(c, "/api/batch", body, 202);
  const std::string path = "/api/batch/" + started["id"].get<std::string>();
  int replies = 0;
  json b;
  for (int i = 0; i < 20000; ++i) {
    auto r = c.Get(path.c_str());
    ASSERT_TRUE(r);
    b = json::parse(r->body);
    ++replies;
    std::size_t ended = 0;
    for (const auto& row : b["rows"]) ended += row["status"] != "running" && row["status"] != "queued";
    ASSERT_GE(ended, b["finished"].get<std::size_t>()) << b.dump(1);
    if (b["status"] != "running") break;
  }
  EXPECT_EQ(b["status"], "done");
  EXPECT_EQ(b["finished"], 16);
  EXPECT_GT(replies, 16) << "the batch ended before it was polled while running";
}

TEST(RestRuns, ABatchNamesItsExecutorAndADeleteCancelsEveryRunOfIt) {
  // docs/server.md, "Batches": the executor per request (local here: this server has no
  // spool, so slurm is a 400 and nothing is queued), DELETE /api/batch/{id}, and a swept
  // array quoted in the CSV table (RFC 4180).
  LiveServer s;
  s.writeModel("pend", kPendulum);
  httplib::Client c("127.0.0.1", s.port);
  json body{{"model", "pend"}, {"executor", "slurm"}, {"sweep", {{"bodies.ball.mass", {1, 2}}}}};
  EXPECT_NE(post(c, "/api/batch", body, 400)["error"].get<std::string>().find("no slurm executor"), std::string::npos);
  body["executor"] = "cluster";
  post(c, "/api/batch", body, 400);
  EXPECT_TRUE(json::parse(c.Get("/api/runs")->body).empty());  // nothing was queued
  json t{{"model", "pend"}, {"executor", "slurm"}, {"integrators", {"hht"}}, {"steps", {1e-3}}};
  EXPECT_NE(post(c, "/api/tradeoff", t, 400)["error"].get<std::string>().find("no slurm executor"), std::string::npos);
  // Local, named: long runs, cancelled by one DELETE.
  body["executor"] = "local";
  body["set"] = {{"solver.t_end", 1e4}};
  const json started = post(c, "/api/batch", body, 202);
  EXPECT_EQ(started["executor"], "local");
  const std::string id = started["id"];
  const auto del = c.Delete(("/api/batch/" + id).c_str());
  ASSERT_TRUE(del);
  EXPECT_EQ(del->status, 200) << del->body;
  EXPECT_EQ(json::parse(del->body)["runs"], 2);
  for (const auto& run : started["runs"]) EXPECT_EQ(waitRun(c, run)["status"], "cancelled");
  const json b = json::parse(c.Get(("/api/batch/" + id).c_str())->body);
  EXPECT_EQ(b["executor"], "local");
  EXPECT_EQ(b["finished"], 2);
  EXPECT_EQ(json::parse(c.Delete(("/api/batch/" + id).c_str())->body)["cancel"], "every run had already ended");
  EXPECT_EQ(c.Delete("/api/batch/b999")->status, 404);
  // An array value in the sweep: one quoted CSV field.
  const json vel = post(c, "/api/batch", {{"model", "pend"}, {"set", {{"solver.t_end", 0.01}}},
                                          {"sweep", {{"bodies.ball.velocity", {{0, 0, 0}, {0.1, 0, 0}}}}}}, 202);
  for (const auto& run : vel["runs"]) waitRun(c, run);
  const std::string csv = c.Get(("/api/batch/" + vel["id"].get<std::string>() + "?format=csv").c_str())->body;
  EXPECT_NE(csv.find("\n" + vel["runs"][1].get<std::string>() + ",\"[0.1,0,0]\",done,"), std::string::npos) << csv;
}

TEST(RestRuns, ABatchOverTheFormulationLinesUpColumnsThatOnlySomeRunsHave) {
  LiveServer s;
  // A cantilever with a tip sensor and a modal-coordinates sensor (columns only when modal).
  s.writeModel("arm", R"J({"name": "arm",
    "bodies": [{"name": "arm", "type": "beam", "from": [0, 0, 0], "to": [1, 0, 0],
      "section": {"shape": "rectangle", "width": 0.02, "height": 0.01},
      "material": {"density": 7800, "youngs_modulus": 2e11},
      "formulation": {"type": "modal", "modes": 2, "fe_elements": 6, "elements": 4}}],
    "joints": [{"name": "root", "type": "fixed", "a": {"body": "arm", "s": 0}, "b": {"body": "ground"}}],
    "sensors": [{"name": "modes", "type": "modal_coordinates", "body": "arm"},
                {"name": "tip", "type": "position", "at": {"body": "arm", "s": 1}, "component": "z"}],
    "solver": {"t_end": 0.01, "integrator": "hht", "step": 1e-3}})J");
  httplib::Client c("127.0.0.1", s.port);
  const json started = post(c, "/api/batch",
                            {{"model", "arm"},
                             {"sweep", {{"bodies.arm.formulation.type", {"ancf-cable", "modal"}}}}}, 202);
  for (const auto& id : started["runs"]) EXPECT_EQ(waitRun(c, id)["status"], "done");
  const std::string b = "/api/batch/" + started["id"].get<std::string>();
  const json table = json::parse(c.Get(b.c_str())->body);
  EXPECT_EQ(table["columns"], json::array({"tip.z", "modes.a1", "modes.a2"}));
  EXPECT_FALSE(table["rows"][0]["final"].contains("modes.a1"));
  EXPECT_TRUE(table["rows"][1]["final"].contains("modes.a1"));
  // Both ran the beam (the formulations themselves are compared in tests/bodies): the tip
  // has moved down under gravity in each.
  EXPECT_LT(table["rows"][0]["final"]["tip.z"].get<double>(), 0.0);
  EXPECT_LT(table["rows"][1]["final"]["tip.z"].get<double>(), 0.0);
  const std::string csv = c.Get((b + "?format=csv").c_str())->body;
  std::istringstream lines(csv);
  std::string line;
  std::vector<std::string> got;
  while (std::getline(lines, line)) got.push_back(line);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0], "run,bodies.arm.formulation.type,status,cpu_s,t,steps,tip.z,modes.a1,modes.a2");
  for (const auto& l : got) EXPECT_EQ(std::count(l.begin(), l.end(), ','), 8) << l;
  EXPECT_EQ(got[1].substr(got[1].size() - 2), ",,");  // the cable has no modal coordinates
}

TEST(RestRuns, TheSchemaDescribesTheModelFormat) {
  LiveServer s;
  httplib::Client c("127.0.0.1", s.port);
  const auto r = c.Get("/api/schema");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  const json schema = json::parse(r->body);
  ASSERT_TRUE(schema.contains("definitions"));
  EXPECT_TRUE(schema["definitions"].contains("solver"));
}

}  // namespace
}  // namespace flexmbd::server
