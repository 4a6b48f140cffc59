// core/io/tradeoff_plan_io.cpp: trade-off plans from JSON and formulation shorthands.
// Reference: the plan's keys and messages in docs/tradeoff.md.
#include "io/tradeoff_plan_io.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace flexmbd::io {
namespace {

TEST(TradeoffPlanIo, EveryProblemIsReportedWithItsPath) {
  std::vector<spec::Issue> issues;
  TradeoffPlan p;
  EXPECT_FALSE(readTradeoffPlan(R"J({"steps": [1e-3, -1], "tolerance": 0,
      "formulations": {"beam": ["modal"]}, "reference": {"step": "x"}, "colour": 1})J",
                                p, issues));
  std::vector<std::string> paths;
  for (const auto& i : issues) paths.push_back(i.path);
  EXPECT_EQ(paths, (std::vector<std::string>{"colour", "steps[1]", "tolerance",
                                             "formulations.beam[0]", "reference.step"}));
  issues.clear();
  EXPECT_FALSE(readTradeoffPlan("[1]", p, issues));
  EXPECT_EQ(issues.at(0).message, "the plan must be an object");
}

TEST(TradeoffPlanIo, AValidPlanFillsEveryField) {
  std::vector<spec::Issue> issues;
  TradeoffPlan p;
  ASSERT_TRUE(readTradeoffPlan(R"J({"model": "m", "integrators": ["hht"], "steps": [2e-3],
      "rtols": [1e-4], "sensors": ["tip"], "tolerance": 1e-3, "repeat": 3,
      "formulations": {"beam": ["rigid", {"type": "modal", "modes": 3}]},
      "reference": {"integrator": "rk45", "rtol": 1e-9}, "set": {"solver.t_end": 0.5}})J",
                               p, issues))
      << issues.front().path << ": " << issues.front().message;
  EXPECT_EQ(p.integrators, std::vector<std::string>{"hht"});
  EXPECT_EQ(p.steps, std::vector<double>{2e-3});
  EXPECT_EQ(p.rtols, std::vector<double>{1e-4});
  EXPECT_EQ(p.tolerance, 1e-3);
  EXPECT_EQ(p.repeat, 3);
  ASSERT_EQ(p.formulations.size(), 1u);
  EXPECT_EQ(p.formulations[0].second.at(1).label, "modal:3");
  EXPECT_EQ(p.reference_integrator, "rk45");
  EXPECT_EQ(p.reference_rtol, 1e-9);
  ASSERT_EQ(p.sets.size(), 1u);
  EXPECT_EQ(p.sets[0], (std::pair<std::string, std::string>{"solver.t_end", "0.5"}));
}

TEST(TradeoffPlanIo, FormulationShorthands) {
  EXPECT_THROW(formulationChoice("ancf-plate:4"), std::invalid_argument);
  EXPECT_THROW(formulationChoice("modal"), std::invalid_argument);
  EXPECT_THROW(formulationChoice("rigid:2"), std::invalid_argument);
  const FormulationChoice plate = formulationChoice("ancf-plate:4x2");
  EXPECT_EQ(plate.object, R"({"elements":[4,2],"type":"ancf-plate"})");
  EXPECT_EQ(plate.label, "ancf-plate:4x2");
  EXPECT_EQ(plate.type, "ancf-plate");
  EXPECT_EQ(plate.keys, (std::vector<std::pair<std::string, std::string>>{
                            {"elements", "[4,2]"}, {"type", "\"ancf-plate\""}}));
  EXPECT_EQ(formulationChoice("modal:4").label, "modal:4");
  EXPECT_EQ(formulationChoice(R"({"type": "ancf-cable", "elements": 6})").label, "ancf-cable:6");
}

}  // namespace
}  // namespace flexmbd::io
