// core/analysis/stiffest_mode.cpp: the largest natural frequency at the initial state, and the
// step warnings Simulation gives from it.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/initial_conditions.h"
#include "analysis/stiffest_mode.h"
#include "bodies/modal/modal_body.h"
#include "io/model_io.h"
#include "model_loader.h"
#include "simulation.h"

namespace flexmbd {
namespace {

std::unique_ptr<Simulation> compile(const std::string& text) {
  LoadedModel m = loadModel(text, ".");
  EXPECT_TRUE(m.ok()) << (m.ok() ? "" : m.issues[0].path + ": " + m.issues[0].message);
  return std::move(m.sim);
}

double estimate(Simulation& sim) {
  State s;
  consistentInitialConditions(sim.system(), s, "klu");
  return stiffestMode(sim.system(), s, "klu").omega;
}

// A 2 kg mass on a spring of stiffness K (N/m) to the origin (free length 1 m), at x0 on x.
std::string spring(double K, const std::string& joints, const std::string& solver, double x0 = 1.0) {
  return R"J({"name": "spring", "gravity": [0, 0, 0],
    "bodies": [{"name": "m", "type": "rigid", "mass": 2, "inertia": [0.1, 0.1, 0.1], "position": [)J" + std::to_string(x0) + R"J(, 0, 0]}],
    "joints": )J" + joints + R"J(,
    "forces": [{"name": "k", "type": "spring_damper", "a": {"body": "m"},
                "b": {"body": "ground", "point": [0, 0, 0]}, "stiffness": )J" + std::to_string(K) +
         R"J(, "damping": 0, "free_length": 1}],
    "sensors": [{"name": "p", "type": "position", "at": {"body": "m"}}],
    "solver": )J" + solver + "}";
}

TEST(StiffestMode, MassOnASpringIsSqrtKOverM) {
  // Reference: omega = sqrt(k / m) = sqrt(5e4 / 2) = 158.1 rad/s, on a prismatic joint (the
  // only motion) and free (the spring at its free length has no transverse stiffness, the
  // rotations none at all).
  for (const char* joints : {R"([{"name": "slide", "type": "prismatic", "a": {"body": "m"}, "b": {"body": "ground"}, "axis": [1, 0, 0]}])", "[]"}) {
    auto sim = compile(spring(5e4, joints, R"({"t_end": 0.01, "integrator": "hht", "step": 1e-3})"));
    ASSERT_TRUE(sim);
    EXPECT_NEAR(estimate(*sim), std::sqrt(5e4 / 2), 1e-3 * std::sqrt(5e4 / 2)) << joints;
  }
}

TEST(StiffestMode, FreeModalBeamIsItsHighestKeptMode) {
  // An unconstrained modal beam (free-free modes): at rest its modal coordinates decouple from
  // the frame, so the stiffest mode is the highest kept one (reference: the modal basis).
  auto sim = compile(R"J({"name": "free", "gravity": [0, 0, 0],
    "bodies": [{"name": "beam", "type": "beam", "from": [0, 0, 0], "to": [2, 0, 0], "up": [0, 0, 1],
      "section": {"shape": "rectangle", "width": 0.1, "height": 0.01},
      "material": {"density": 7700, "youngs_modulus": 2.07e11, "poisson_ratio": 0.3},
      "formulation": {"type": "modal", "modes": 6, "mode_set": "free"}}],
    "sensors": [], "solver": {"t_end": 0.01, "integrator": "hht", "step": 1e-3}})J");
  ASSERT_TRUE(sim);
  const auto* modal = dynamic_cast<const ModalBody*>(sim->compiledModel().bodies[sim->compiledModel().bodyIndex("beam")].get());
  ASSERT_TRUE(modal);
  const double highest = 2 * M_PI * modal->basis().frequencies_hz.maxCoeff();
  EXPECT_NEAR(estimate(*sim), highest, 0.02 * highest);
}

TEST(StiffestMode, StepsBeyondTheLimitAreWarnedAndExplicitOnesFail) {
  // omega = 158 rad/s. abm-pece at h = 0.02 (omega h = 3.2, beyond its limit of about 1):
  // warned, and the run diverges (fails loudly). generalized-alpha at the same step: stable,
  // warned that the mode is not resolved. At h = 1e-3 (omega h = 0.16): no warning.
  const std::string slide = R"([{"name": "slide", "type": "prismatic", "a": {"body": "m"}, "b": {"body": "ground"}, "axis": [1, 0, 0]}])";
  auto warned = [](const RunResult& r, const std::string& what) {
    for (const auto& w : r.warnings)
      if (w.find(what) != std::string::npos) return true;
    return false;
  };
  // Displaced 1 cm so that the spring moves.
  auto sim = compile(spring(5e4, slide, R"({"t_end": 20, "integrator": "abm-pece", "step": 0.02})", 1.01));
  RunResult r = sim->run([](double, const std::vector<double>&) {});
  EXPECT_TRUE(warned(r, "beyond abm-pece's stability limit")) << (r.warnings.empty() ? "" : r.warnings[0]);
  EXPECT_NEAR(r.stiffest_hz, std::sqrt(5e4 / 2) / (2 * M_PI), 0.01);
  EXPECT_EQ(r.status, "failed");
  sim = compile(spring(5e4, slide, R"({"t_end": 1, "integrator": "generalized-alpha", "step": 0.02})", 1.01));
  r = sim->run([](double, const std::vector<double>&) {});
  EXPECT_EQ(r.status, "ok") << r.error;
  EXPECT_TRUE(warned(r, "is not resolved by h = 0.02 s"));
  sim = compile(spring(5e4, slide, R"({"t_end": 0.1, "integrator": "abm-pece", "step": 1e-3})"));
  r = sim->run([](double, const std::vector<double>&) {});
  EXPECT_FALSE(warned(r, "stiffest"));
}

}  // namespace
}  // namespace flexmbd
