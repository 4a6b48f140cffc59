// core/analysis/formulation_check.cpp: the deflection checks of rigid and modal beams, through
// whole runs.
#include <gtest/gtest.h>

#include <cmath>

#include "io/csv.h"
#include "io/model_io.h"
#include "model_loader.h"
#include "simulation.h"

namespace flexmbd {
namespace {

// A horizontal 1 m steel strip (20 x 2 mm, bending about the width under gravity) clamped at
// s = 0, with the given formulation and Young's modulus.
std::string cantilever(const std::string& formulation, double E, double t_end = 0.2) {
  return R"J({"name": "cantilever", "gravity": [0, 0, -9.81],
    "bodies": [{"name": "strip", "type": "beam", "from": [0, 0, 0], "to": [1, 0, 0], "up": [0, 0, 1],
      "section": {"shape": "rectangle", "width": 0.02, "height": 0.002},
      "material": {"density": 7800, "youngs_modulus": )J" + io::formatNumber(E) +
         R"J(, "poisson_ratio": 0.3}, "formulation": )J" + formulation + R"J(}],
    "joints": [{"name": "clamp", "type": "fixed", "a": {"body": "strip", "s": 0}, "b": {"body": "ground"}}],
    "sensors": [{"name": "tip", "type": "position", "at": {"body": "strip", "s": 1}}],
    "solver": {"t_end": )J" + io::formatNumber(t_end) +
         R"J(, "integrator": "generalized-alpha", "step": 1e-3, "output_step": 1e-3}})J";
}

RunResult run(const std::string& text) {
  LoadedModel m = loadModel(text, ".");
  auto sim = std::move(m.sim);
  EXPECT_TRUE(sim) << (m.ok() ? "" : m.issues[0].message);
  return sim->run([](double, const std::vector<double>&) {});
}

// Euler-Bernoulli: the clamped-free strip's static tip deflection under its weight,
// w L^4 / (8 E I), w = rho A g, I = b h^3 / 12.
double staticTip(double E) {
  const double A = 0.02 * 0.002, I = 0.02 * std::pow(0.002, 3) / 12;
  return 7800 * A * 9.81 / (8 * E * I);
}

TEST(FormulationCheck, RigidBeamEstimateIsTheCantileverFormula) {
  // Held at rest by the clamp: the load is its weight alone, and the estimate is exactly the
  // clamped-free static deflection (0.0957 m for steel: 9.6 % of its length, warned).
  const RunResult r = run(cantilever(R"({"type": "rigid"})", 2e11));
  ASSERT_EQ(r.status, "ok") << r.error;
  ASSERT_EQ(r.deflections.size(), 1u);
  EXPECT_EQ(r.deflections[0].formulation, "rigid");
  EXPECT_NEAR(r.deflections[0].deflection, staticTip(2e11), 1e-6 * staticTip(2e11));
  EXPECT_DOUBLE_EQ(r.deflections[0].length, 1.0);
  bool warned = false;
  for (const auto& w : r.warnings) warned |= w.find("bodies.strip: the rigid beam would bend") == 0;
  EXPECT_TRUE(warned);
  // A stiffer strip (E x 100, 0.1 % of its length) is not warned about.
  const RunResult stiff = run(cantilever(R"({"type": "rigid"})", 2e13));
  for (const auto& w : stiff.warnings) EXPECT_EQ(w.find("bodies.strip"), std::string::npos) << w;
}

TEST(FormulationCheck, ModalBeamDeflectionScalesAsLinearElasticityAndIsWarnedWhenLarge) {
  // The modal check measures the FE nodes' elastic displacement relative to the body frame,
  // |Phi a|: what the linear modes assume small. Released from rest under its weight, a
  // linear modal strip responds in proportion to load / stiffness (reference: linear
  // elasticity), so the peak deflection times E is the same for E = 2e11 and 2e12 Pa (the
  // frame held by the clamp); 0.7 s and 0.25 s cover a period of the first mode of each.
  const std::string modal = R"({"type": "modal", "modes": 4, "mode_set": "craig-bampton"})";
  const RunResult steel = run(cantilever(modal, 2e11, 0.7));
  const RunResult stiff = run(cantilever(modal, 2e12, 0.25));
  ASSERT_EQ(steel.status, "ok") << steel.error;
  ASSERT_EQ(steel.deflections.size(), 1u);
  EXPECT_EQ(steel.deflections[0].formulation, "modal");
  const double d11 = steel.deflections[0].deflection, d12 = stiff.deflections[0].deflection;
  EXPECT_GT(d11, 1e-3);
  EXPECT_NEAR(d11 * 2e11 / (d12 * 2e12), 1.0, 0.05);
  // Neither exceeds 5 % of the length (d11 is about 4 %): no warning. Ten times softer
  // (E = 2e10) deflects ten times as much: warned, with the body's path.
  for (const auto& w : steel.warnings) EXPECT_EQ(w.find("bodies.strip"), std::string::npos) << w;
  const RunResult soft = run(cantilever(modal, 2e10, 2.0));
  EXPECT_GT(soft.deflections[0].deflection, 0.05);
  bool warned = false;
  for (const auto& w : soft.warnings) warned |= w.find("bodies.strip: the modal body deflects") == 0;
  EXPECT_TRUE(warned);
}

}  // namespace
}  // namespace flexmbd
