// core/analysis/tradeoff.cpp: the trade-off grid against a reference (analytic, or the
// model's own refined and extrapolated one), its measures, formulation switches, failed runs,
// bad plans, and the verdict.
#include "analysis/tradeoff.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "io/csv.h"
#include "io/tradeoff_plan_io.h"
#include "support/pendulum.h"
#include "model_loader.h"

namespace flexmbd {
namespace {

// A loaded spec of model text that must be valid.
spec::Model spec(const std::string& text) {
  LoadedModel m = loadModel(text, ".", {}, Compile::No);
  EXPECT_TRUE(m.ok()) << m.issues.front().path << ": " << m.issues.front().message;
  return m.spec;
}


// The analytic motion of that pendulum (Lindstedt-Poincare to third order in the amplitude e):
// theta = e cos(w t) - e^3/192 (cos 3wt - cos wt), w = w0 (1 - e^2/16), w0^2 = m g l / I_pivot,
// I_pivot = m l^2 + I_cm = 1.001 kg m^2. Its error is O(e^5): for e = 0.05, below 1e-8 rad.
std::string analyticCsv(double e, double t_end, double dt) {
  const double w0 = std::sqrt(9.81 / 1.001), w = w0 * (1 - e * e / 16);
  std::ostringstream out;
  io::CsvWriter csv(out);
  csv.header({"ball.x", "ball.y", "ball.z"});
  for (int k = 0; k * dt <= t_end + 1e-12; ++k) {
    const double t = k * dt;
    const double th = e * std::cos(w * t) - e * e * e / 192 * (std::cos(3 * w * t) - std::cos(w * t));
    csv.row(t, std::vector<double>{std::sin(th), 0.0, -std::cos(th)});
  }
  return out.str();
}

const TradeoffRow& find(const TradeoffReport& r, const std::string& integrator, double step) {
  for (const auto& row : r.rows)
    if (row.integrator == integrator && std::abs(row.step - step) < 1e-12 && !row.rtol) return row;
  throw std::runtime_error("no row " + integrator);
}

TEST(Tradeoff, AgainstAnAnalyticReferenceTheOrdersShow) {
  TradeoffPlan plan;
  plan.integrators = {"generalized-alpha", "rk45"};
  plan.steps = {8e-3, 4e-3, 2e-3};
  plan.tolerance = 1e-3;
  plan.reference_csv = analyticCsv(0.05, 2.0, 0.005);
  TradeoffReport rep;
  std::vector<spec::Issue> issues;
  ASSERT_TRUE(runTradeoff(spec(test::tradeoffPendulum(0.05, 2.0)), ".", plan, rep, issues)) << issues.front().message;
  ASSERT_EQ(rep.rows.size(), 6u);
  EXPECT_EQ(rep.sensors, std::vector<std::string>{"ball"});
  EXPECT_TRUE(std::isnan(rep.reference_check));  // a given CSV: no self-check
  for (const auto& row : rep.rows) {
    EXPECT_EQ(row.status, "ok") << row.error;
    EXPECT_LT(row.constraint_drift, 1e-6);
  }
  // CPU time is the run's own (thread) time: four times the steps of the same integrator take
  // more of it, whatever else the machine runs.
  for (const char* integrator : {"generalized-alpha", "rk45"})
    EXPECT_GT(find(rep, integrator, 2e-3).cpu_s, find(rep, integrator, 8e-3).cpu_s) << integrator;
  // Generalized-alpha is second order: halving the step quarters the error (2.5 .. 6 allows
  // for the reference's and the interpolation's share).
  const double g8 = find(rep, "generalized-alpha", 8e-3).error_rel;
  const double g4 = find(rep, "generalized-alpha", 4e-3).error_rel;
  const double g2 = find(rep, "generalized-alpha", 2e-3).error_rel;
  EXPECT_GT(g8 / g4, 2.5);
  EXPECT_LT(g8 / g4, 6.0);
  EXPECT_GT(g4 / g2, 2.5);
  EXPECT_LT(g4 / g2, 6.0);
  // rk45 (5th order) at 2e-3 is at the analytic reference's own accuracy (~1e-6 of the excursion).
  EXPECT_LT(find(rep, "rk45", 2e-3).error_rel, 1e-5);
  // The named setting, by the definition of docs/tradeoff.md on the rows' raw measures: it
  // ran, its error meets the tolerance, and no row that ran and meets it took less CPU time.
  ASSERT_GE(rep.cheapest, 0);
  const TradeoffRow& best = rep.rows[rep.cheapest];
  EXPECT_EQ(best.status, "ok");
  EXPECT_LE(best.error_rel, 1e-3);
  for (const auto& row : rep.rows)
    if (row.status == "ok" && row.error_rel <= 1e-3) EXPECT_GE(row.cpu_s, best.cpu_s);
  EXPECT_NE(rep.verdict.find(best.integrator), std::string::npos) << rep.verdict;
}

TEST(Tradeoff, DefaultReferenceIsRefinedAndExtrapolated) {
  // The model's own reference: generalized-alpha halved until it agrees with twice its step.
  // The large-amplitude (1 rad) pendulum: its reference must still match the 5th-order rk45 at
  // a small step far better than the tolerance.
  TradeoffPlan plan;
  plan.integrators = {"rk45", "hht"};
  plan.steps = {2e-3, 1e-3};
  plan.tolerance = 1e-3;
  TradeoffReport rep;
  std::vector<spec::Issue> issues;
  ASSERT_TRUE(runTradeoff(spec(test::tradeoffPendulum(1.0, 1.0)), ".", plan, rep, issues));
  EXPECT_NE(rep.reference.find("generalized-alpha"), std::string::npos) << rep.reference;
  EXPECT_NE(rep.reference.find("Richardson"), std::string::npos) << rep.reference;
  EXPECT_LE(rep.reference_check, 1e-3 / 20);
  EXPECT_LT(find(rep, "rk45", 1e-3).error_rel, 1e-5);
  EXPECT_GT(find(rep, "hht", 2e-3).error_rel, find(rep, "rk45", 2e-3).error_rel);
  // The reference ran at a quarter of the smallest step or less (and twice, to check itself):
  // more CPU time than the row at that smallest step.
  EXPECT_GT(rep.reference_cpu_s, find(rep, "hht", 1e-3).cpu_s);
}

TEST(Tradeoff, FormulationsAreSwitchedPerBody) {
  // A soft 1 m aluminium strip pinned at one end, falling from the horizontal for 0.15 s; the
  // reference is the model as given (ANCF, 4 elements). The rigid strip cannot bend: its tip
  // error is the strip's deflection, far above the ANCF rows'.
  const std::string model = R"J({"name": "strip", "gravity": [0, 0, -9.81],
    "bodies": [{"name": "strip", "type": "beam", "from": [0, 0, 0], "to": [1, 0, 0],
      "up": [0, 0, 1], "section": {"shape": "rectangle", "width": 0.02, "height": 0.004},
      "material": {"density": 2700, "youngs_modulus": 7e10, "poisson_ratio": 0.33},
      "formulation": {"type": "ancf-beam", "elements": 4}}],
    "joints": [{"name": "pin", "type": "revolute", "axis": [0, 1, 0],
                "a": {"body": "strip", "s": 0}, "b": {"body": "ground"}}],
    "sensors": [{"name": "tip", "type": "position", "at": {"body": "strip", "s": 1}}],
    "solver": {"t_end": 0.15, "integrator": "generalized-alpha", "step": 1e-3,
               "output_step": 5e-3}})J";
  TradeoffPlan plan;
  plan.integrators = {"generalized-alpha"};
  plan.steps = {1e-3};
  plan.formulations = {{"strip", {io::formulationChoice("rigid"), io::formulationChoice("modal:2"),
                                  io::formulationChoice("ancf-beam:4")}}};
  TradeoffReport rep;
  std::vector<spec::Issue> issues;
  ASSERT_TRUE(runTradeoff(spec(model), ".", plan, rep, issues))
      << issues.front().path << ": " << issues.front().message;
  ASSERT_EQ(rep.rows.size(), 3u);
  EXPECT_EQ(rep.rows[0].formulation.front().second, "rigid");
  EXPECT_EQ(rep.rows[1].formulation.front().second, "modal:2");
  EXPECT_EQ(rep.rows[2].formulation.front().second, "ancf-beam:4");
  // Coordinates: rigid 7 (position + Euler parameters), modal 7 + 2, ANCF 5 nodes x 12.
  EXPECT_EQ(rep.rows[0].coordinates, 7);
  EXPECT_EQ(rep.rows[1].coordinates, 9);
  EXPECT_EQ(rep.rows[2].coordinates, 60);
  for (const auto& row : rep.rows) ASSERT_EQ(row.status, "ok") << row.error;
  EXPECT_GT(rep.rows[0].error_rel, 10 * rep.rows[2].error_rel);
}

TEST(Tradeoff, FailedRunsAreRowsButNeverTheVerdict) {
  // A 1 kg mass on a 1e8 N/m spring (w = 1e4 rad/s): abm-pece with w h = 10 is far beyond its
  // stability limit and must fail; generalized-alpha is stable at any step.
  const std::string model = R"J({"name": "stiff", "gravity": [0, 0, 0],
    "bodies": [{"name": "m", "type": "rigid", "mass": 1, "inertia": [1, 1, 1], "position": [1.001, 0, 0]}],
    "forces": [{"name": "k", "type": "spring_damper", "a": {"body": "m"},
                "b": {"body": "ground", "point": [0, 0, 0]}, "stiffness": 1e8, "damping": 0,
                "free_length": 1}],
    "sensors": [{"name": "p", "type": "position", "at": {"body": "m"}}],
    "solver": {"t_end": 0.05, "integrator": "generalized-alpha", "step": 1e-3, "output_step": 1e-3}})J";
  TradeoffPlan plan;
  plan.integrators = {"abm-pece", "generalized-alpha"};
  plan.steps = {1e-3};
  plan.reference_step = 1e-5;
  plan.tolerance = 10;  // anything that ran counts
  TradeoffReport rep;
  std::vector<spec::Issue> issues;
  ASSERT_TRUE(runTradeoff(spec(model), ".", plan, rep, issues));
  const TradeoffRow& abm = find(rep, "abm-pece", 1e-3);
  EXPECT_EQ(abm.status, "failed");
  EXPECT_FALSE(abm.error.empty());
  EXPECT_FALSE(abm.within);
  ASSERT_GE(rep.cheapest, 0);
  EXPECT_EQ(rep.rows[rep.cheapest].integrator, "generalized-alpha");
}

TEST(Tradeoff, BadPlansRunNothingAndNameThePath) {
  TradeoffPlan plan;
  plan.integrators = {"euler"};
  plan.formulations = {{"nobody", {io::formulationChoice("rigid")}}};
  TradeoffReport rep;
  std::vector<spec::Issue> issues;
  EXPECT_FALSE(runTradeoff(spec(test::tradeoffPendulum(0.1, 0.1)), ".", plan, rep, issues));
  ASSERT_FALSE(issues.empty());
  EXPECT_EQ(issues[0].path, "plan.integrators[0]");
  EXPECT_TRUE(rep.rows.empty());

  plan = TradeoffPlan{};
  plan.sensors = {"nothing"};
  plan.steps = {1e-3};
  plan.integrators = {"hht"};
  plan.reference_step = 1e-3;
  issues.clear();
  // The sensor is checked against the reference: the reference runs, the rows then fail.
  ASSERT_TRUE(runTradeoff(spec(test::tradeoffPendulum(0.1, 0.05)), ".", plan, rep, issues));
  EXPECT_EQ(rep.rows.at(0).status, "failed");
  EXPECT_NE(rep.rows[0].error.find("sensor 'nothing'"), std::string::npos) << rep.rows[0].error;

}

// A hand-built table whose answer is known: the verdict is read off it, not recomputed.
TradeoffRow row(const std::string& integrator, const std::string& status, double cpu_s,
                double error_rel) {
  TradeoffRow r;
  r.integrator = integrator;
  r.step = 1e-3;
  r.status = status;
  r.cpu_s = cpu_s;
  r.error_rel = error_rel;
  return r;
}

TEST(Tradeoff, TheVerdictNamesTheFastestRowWithinTheTolerance) {
  // Reference: the table below, read by hand. Within 1e-2: b (0.5 s, error 1e-2, at the
  // tolerance) beats c (0.9 s); a is faster but too inaccurate, d faster but failed, e faster
  // but has no error (not comparable). Within 1e-4: only c.
  TradeoffReport rep;
  rep.rows = {row("a", "ok", 0.1, 0.2), row("b", "ok", 0.5, 1e-2), row("c", "ok", 0.9, 1e-5),
              row("d", "failed", 0.01, 1e-6), row("e", "ok", 0.05, NAN)};
  rep.most_accurate = 2;
  EXPECT_EQ(cheapestWithin(rep, 1e-2), 1);
  EXPECT_EQ(cheapestWithin(rep, 1e-4), 2);
  EXPECT_EQ(cheapestWithin(rep, 1e-6), -1);
  EXPECT_EQ(verdictWithin(rep, 1e-2), "b h = 0.001: 0.5 s, error 0.01");
  EXPECT_EQ(verdictWithin(rep, 1e-6),
            "nothing within 1e-06; the most accurate: c h = 0.001: 0.9 s, error 1e-05");
  rep.most_accurate = -1;
  rep.rows = {row("d", "failed", 0.01, 1e-6)};
  EXPECT_EQ(verdictWithin(rep, 1e-2), "no run succeeded");
}

}  // namespace
}  // namespace flexmbd
