// server/tradeoff.cpp and work_precision_svg.cpp: the trade-off report as a table and a plot,
// and `flexmbd tradeoff` as a process (the analysis is tested in tests/analysis/test_tradeoff.cpp).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "io/csv.h"
#include "support/pendulum.h"
#include "tradeoff.h"

namespace flexmbd::server {
namespace {


// A report of three rows over one switched body, one of them failed (built by hand).
TradeoffReport stripReport() {
  TradeoffReport rep;
  rep.model = "strip";
  rep.sensors = {"tip"};
  rep.tolerance = 1e-2;
  const char* labels[] = {"rigid", "modal:2", "ancf-beam:4"};
  for (int i = 0; i < 3; ++i) {
    TradeoffRow r;
    r.formulation = {{"strip", labels[i]}};
    r.integrator = "generalized-alpha";
    r.step = 1e-3;
    r.status = i == 2 ? "failed" : "ok";
    r.cpu_s = 0.1 * (i + 1);
    r.error_rel = i == 2 ? NAN : 0.1 / (i + 1);
    rep.rows.push_back(r);
  }
  rep.cheapest = 1;
  return rep;
}

TEST(TradeoffReport, TheTableHasAColumnPerSwitchedBodyAndThePlotAMarkerPerRow) {
  // Reference: stripReport(), two rows that ran and one that failed.
  const TradeoffReport rep = stripReport();
  const std::string csv = tradeoffCsv(rep);
  EXPECT_EQ(csv.rfind("formulation.strip,integrator,step,", 0), 0u) << csv.substr(0, 80);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
  const std::string svg = workPrecisionSvg(rep);
  size_t points = 0;
  for (size_t p = svg.find("class='point'"); p != std::string::npos; p = svg.find("class='point'", p + 1))
    ++points;
  EXPECT_EQ(points, 2u);
  EXPECT_NE(svg.find("strip modal:2"), std::string::npos);
  EXPECT_NE(svg.find("class='failed'"), std::string::npos);
  const auto j = tradeoffJson(rep);
  EXPECT_EQ(j["rows"][1]["label"], "strip: modal, 2 modes; generalized-alpha h = 0.001");
  EXPECT_EQ(j["cheapest"], 1);
}

// The command line: outputs written only after success; exit 2 for an invalid model.
std::string tempPath(const std::string& name) {
  return ::testing::TempDir() + "/" + std::to_string(getpid()) + "_" + name;
}

int runCli(const std::string& args, std::string& err) {
  const std::string e = tempPath("tradeoff_err.txt");
  const int st = std::system((std::string(FLEXMBD_BINARY) + " tradeoff " + args + " >/dev/null 2>" + e).c_str());
  std::ifstream f(e);
  std::stringstream s;
  s << f.rdbuf();
  err = s.str();
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

TEST(TradeoffCli, WritesTableReportAndPlot) {
  const std::string model = tempPath("tradeoff_pendulum.json"), csv = tempPath("t.csv"),
                    svg = tempPath("t.svg"), json = tempPath("t.json");
  std::ofstream(model) << test::tradeoffPendulum(0.3, 0.5);
  std::string err;
  ASSERT_EQ(runCli(model + " --integrators hht,rk45 --steps 4e-3,2e-3 --tolerance 1e-2 --out " +
                       csv + " --svg " + svg + " --json " + json,
                   err),
            0)
      << err;
  std::ifstream c(csv), s(svg), j(json);
  std::stringstream cs, ss, js;
  cs << c.rdbuf();
  ss << s.rdbuf();
  js << j.rdbuf();
  const std::string table = cs.str();
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 5);  // header + 4 rows
  EXPECT_NE(ss.str().find("<svg"), std::string::npos);
  const auto report = nlohmann::json::parse(js.str());
  EXPECT_EQ(report["rows"].size(), 4u);
  EXPECT_TRUE(report["cheapest"].is_number());
  std::string last = err.substr(0, err.find_last_not_of('\n') + 1);
  last = last.substr(last.rfind('\n') + 1);  // the JSON summary line
  EXPECT_EQ(nlohmann::json::parse(last)["runs"], 4);
  EXPECT_NE(last.find("\"verdict\""), std::string::npos) << err;
  for (const auto& p : {model, csv, svg, json}) std::remove(p.c_str());
}

TEST(TradeoffCli, InvalidModelIsExit2AndWritesNothing) {
  const std::string model = tempPath("tradeoff_bad.json"), csv = tempPath("bad.csv");
  std::ofstream(model) << R"({"name": "bad", "bodies": [{"name": "b", "type": "rigid", "mass": -1}]})";
  std::remove(csv.c_str());
  std::string err;
  EXPECT_EQ(runCli(model + " --out " + csv, err), 2);
  EXPECT_NE(err.find("bodies.b.mass"), std::string::npos) << err;
  EXPECT_FALSE(std::ifstream(csv).good());
  EXPECT_EQ(runCli(model + " --formulation beam=modal", err), 1);  // bad usage: modal needs a count
  std::remove(model.c_str());
}

}  // namespace
}  // namespace flexmbd::server
