// The REST models API of `flexmbd serve` against a real server on loopback (an ephemeral
// port): list, read, validated atomic write (400 with every error and its path, the stored
// file untouched), delete, name validation, unknown endpoints, body size limit, static files.
// Runs and batches: tests/server/test_rest_runs.cpp.
#include "live_server.h"

#include <gtest/gtest.h>

#include <httplib.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

namespace flexmbd::server {
namespace {

using nlohmann::json;

const char* kPendulum = R"J({"name": "p", "description": "a pendulum",
  "bodies": [{"name": "ball", "type": "rigid", "mass": 1, "inertia": [0.1, 0.1, 0.1],
              "position": [1, 0, 0]}],
  "joints": [{"name": "pin", "type": "spherical", "a": {"body": "ball", "point": [-1, 0, 0]},
              "b": {"body": "ground"}}]})J";

using testing::LiveServer;

TEST(Rest, ModelsCanBeWrittenListedReadAndDeleted) {
  LiveServer s;
  ASSERT_GT(s.port, 0);
  httplib::Client c("127.0.0.1", s.port);
  auto r = c.Put("/api/models/pendulum", kPendulum, "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 201) << r->body;
  EXPECT_EQ(s.file("pendulum.json"), kPendulum);
  r = c.Get("/api/models");
  ASSERT_TRUE(r);
  const json list = json::parse(r->body);
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0]["name"], "pendulum");
  EXPECT_EQ(list[0]["description"], "a pendulum");
  EXPECT_EQ(list[0]["bodies"], json::array({"ball"}));
  r = c.Get("/api/models/pendulum");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(r->body, kPendulum);
  EXPECT_EQ(c.Put("/api/models/pendulum", kPendulum, "application/json")->status, 200);
  EXPECT_EQ(c.Delete("/api/models/pendulum")->status, 204);
  EXPECT_EQ(c.Delete("/api/models/pendulum")->status, 404);
  EXPECT_EQ(c.Get("/api/models/pendulum")->status, 404);
  const json config = json::parse(c.Get("/api/config")->body);
  EXPECT_EQ(config["ws_port"], s.ws_port);
  EXPECT_EQ(config["executors"], json::array({"local"}));  // no spool: local only
  EXPECT_EQ(config["executor"], "local");
}

TEST(Rest, AnInvalidModelIsRefusedWithEveryErrorAndTheFileIsKept) {
  LiveServer s;
  httplib::Client c("127.0.0.1", s.port);
  ASSERT_EQ(c.Put("/api/models/m", kPendulum, "application/json")->status, 201);
  // Two problems: a negative mass and an unknown key.
  std::string bad = kPendulum;
  bad.replace(bad.find("\"mass\": 1"), 9, "\"mass\": -1, \"colour\": 3");
  auto r = c.Put("/api/models/m", bad, "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  const json errors = json::parse(r->body)["errors"];
  ASSERT_GE(errors.size(), 2u) << r->body;
  std::string paths;
  for (const auto& e : errors) paths += e["path"].get<std::string>() + " ";
  EXPECT_NE(paths.find("bodies.ball.mass"), std::string::npos) << paths;
  EXPECT_NE(paths.find("bodies.ball.colour"), std::string::npos) << paths;
  EXPECT_EQ(s.file("m.json"), kPendulum);
  // Not JSON at all.
  r = c.Put("/api/models/m", "{oops", "application/json");
  EXPECT_EQ(r->status, 400);
  EXPECT_EQ(s.file("m.json"), kPendulum);
  // Not UTF-8 (a string with a bad byte, and a body of bad bytes): a 400 whose error is
  // well-formed JSON (the bad bytes replaced), not a 500; nothing written.
  for (const std::string& body : {std::string("{\"name\": \"a\xff\xfe\"}"), std::string("\xc3\x28\xff")}) {
    r = c.Put("/api/models/m", body, "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 400) << r->body;
    EXPECT_NO_THROW(json::parse(r->body)) << r->body;
    EXPECT_EQ(s.file("m.json"), kPendulum);
  }
  r = c.Put("/api/models/fresh", "{\"name\": \"\xff\"}", "application/json");
  EXPECT_EQ(r->status, 400);
  EXPECT_FALSE(std::filesystem::exists(s.dir + "/models/fresh.json"));
}

TEST(Rest, AModelTooLargeForTheServerIsRefusedBeforeItIsBuilt) {
  // Issue 15's case: the seed cantilever with 100000000 ANCF elements (about 1.6 TB) answers
  // 400 at the key that makes it large, and the file is not written; so does a run of it.
  LiveServer s;
  httplib::Client c("127.0.0.1", s.port);
  std::string text;
  {
    std::ifstream in(std::string(FLEXMBD_MODELS_DIR) + "/seed-flexible-cantilever.json");
    std::stringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  const std::string small = "\"elements\": 3";
  ASSERT_NE(text.find(small), std::string::npos);
  std::string huge = text;
  huge.replace(huge.find(small), small.size(), "\"elements\": 100000000");
  auto r = c.Put("/api/models/huge", huge, "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400) << r->body;
  const json errors = json::parse(r->body)["errors"];
  ASSERT_EQ(errors.size(), 1u) << r->body;
  EXPECT_EQ(errors[0]["path"], "bodies.beam.formulation.elements");
  EXPECT_NE(errors[0]["message"].get<std::string>().find("serve --max-model-gb"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(s.dir + "/models/huge.json"));
  ASSERT_EQ(c.Put("/api/models/cantilever", text, "application/json")->status, 201);
  r = c.Post("/api/runs", json{{"model", "cantilever"}, {"set", {{"bodies.beam.formulation.elements", 100000000}}}}.dump(),
             "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400) << r->body;
}

TEST(Rest, BadNamesUnknownEndpointsAndHugeBodiesGetAClearError) {
  ServerOptions o;
  o.max_body = 1000;
  LiveServer s(o);
  httplib::Client c("127.0.0.1", s.port);
  for (const std::string& name : std::vector<std::string>{"a.b", "x%20y", std::string(65, 'a')}) {
    auto r = c.Put("/api/models/" + name, kPendulum, "application/json");
    ASSERT_TRUE(r) << name;
    EXPECT_EQ(r->status, 400) << name;
    EXPECT_NE(json::parse(r->body)["error"].get<std::string>().find("invalid model name"),
              std::string::npos);
  }
  // A name that decodes to a path is no model endpoint at all; nothing is written anywhere.
  auto up = c.Put("/api/models/..%2Fescaped", kPendulum, "application/json");
  ASSERT_TRUE(up);
  EXPECT_EQ(up->status, 404);
  EXPECT_FALSE(json::parse(up->body)["error"].get<std::string>().empty());
  EXPECT_TRUE(s.file("../escaped.json").empty());
  EXPECT_EQ(c.Get("/api/nothing")->status, 404);
  auto r = c.Put("/api/models/big", std::string(5000, ' ') + kPendulum, "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413);
  EXPECT_TRUE(s.file("big.json").empty());
  // The page's static files.
  r = c.Get("/index.html");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->body, "<html>flexmbd</html>");
}

}  // namespace
}  // namespace flexmbd::server
