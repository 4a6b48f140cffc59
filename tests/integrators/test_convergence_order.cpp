// Every integrator converges at its nominal order (issue 13): the observed order by step
// halving, p = log2(|y_h - y_h/2| / |y_h/2 - y_h/4|) over the final coordinates q (max norm),
// on (a) a torque-free asymmetric rigid body (Euler parameters, configuration-dependent mass
// matrix), (b) a double pendulum (two rigid bodies, revolute joints: index-3 constraints) and
// a slider-crank spun up by a torque (a closed loop), and (c) a flexible ANCF cable pendulum
// and a modal beam pendulum. The reference is the integrator's own sequence of halved steps (self-
// convergence: the difference of two runs falls as h^p when both are in the asymptotic range).
// Nominal orders: hht and generalized-alpha 2, fixed-step abm-pece 4 (AB4-AM4), rk45 5.
//
// Measured orders of the finer pair (Release, the steps below; docs/tradeoff.md):
//   scene             hht (before issue 13)   generalized-alpha   abm-pece   rk45
//   free body         1.99 (1.00)             2.00                4.12       5.09
//   double pendulum   2.00 (1.55)             2.00                3.90       5.57
//   slider-crank      2.00 (1.92)             2.00                4.15       5.31
//   ANCF cable        1.88 (1.88)             1.92                3.93       4.99
//   modal beam        1.92 (2.04)             1.95                4.74       4.90
#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <sstream>

#include "integrators/integrator.h"
#include "support/fixture.h"
#include "support/names.h"

namespace flexmbd {
namespace {

using test::build;

struct Scene {
  const char* name;
  std::string json;  // model without "solver"
  double t_end;      // s
  // The largest of the halved steps (s) for hht and generalized-alpha, abm-pece, rk45: in the
  // asymptotic range (the stiffest mode resolved, omega h < 0.5) and far above round-off.
  double h_implicit, h_abm, h_rk45;
};

std::string asymmetricBody() {
  // Free body, principal inertias 1, 2, 3 kg m^2, spinning about a direction near the major
  // axis with components on all three (nutation and precession), no gravity.
  return R"("gravity": [0, 0, 0],
    "bodies": [{"name": "b", "type": "rigid", "mass": 2.0, "inertia": [1, 2, 3],
                "angular_velocity": [0.4, 0.7, 2.0]}])";
}

std::string doublePendulum() {
  // Two 1 m steel rods on revolutes about y, released from 30 degrees above the horizontal.
  return R"("gravity": [0, 0, -9.81],
    "bodies": [
      {"name": "upper", "type": "beam", "from": [0, 0, 0], "to": [0.866, 0, 0.5], "up": [0, 1, 0],
       "section": {"shape": "circle", "diameter": 0.02},
       "material": {"density": 7800, "youngs_modulus": 2.1e11}, "formulation": {"type": "rigid"}},
      {"name": "lower", "type": "beam", "from": [0.866, 0, 0.5], "to": [1.866, 0, 0.5], "up": [0, 1, 0],
       "section": {"shape": "circle", "diameter": 0.02},
       "material": {"density": 7800, "youngs_modulus": 2.1e11}, "formulation": {"type": "rigid"}}],
    "joints": [
      {"name": "shoulder", "type": "revolute", "axis": [0, 1, 0],
       "a": {"body": "upper", "s": 0}, "b": {"body": "ground"}},
      {"name": "elbow", "type": "revolute", "axis": [0, 1, 0],
       "a": {"body": "lower", "s": 0}, "b": {"body": "upper", "s": 1}}])";
}

std::string sliderCrank() {
  // models/slider-crank.json's mechanism with a constant 0.5 N m torque on the crank instead
  // of the driver: the loop (revolute, two spherical joints, prismatic) spins up under it and
  // gravity.
  return R"("gravity": [0, -9.81, 0],
    "bodies": [
      {"name": "crank", "type": "beam", "from": [0, 0, 0], "to": [0.1, 0, 0], "up": [0, 0, 1],
       "section": {"shape": "rectangle", "width": 0.02, "height": 0.01},
       "material": {"density": 7800, "youngs_modulus": 2.1e11}, "formulation": {"type": "rigid"}},
      {"name": "rod", "type": "beam", "from": [0.1, 0, 0], "to": [0.4, 0, 0], "up": [0, 0, 1],
       "section": {"shape": "circle", "diameter": 0.015},
       "material": {"density": 7800, "youngs_modulus": 2.1e11}, "formulation": {"type": "rigid"}},
      {"name": "slider", "type": "rigid", "mass": 0.35, "inertia": [1e-4, 1e-4, 1e-4],
       "position": [0.4, 0, 0]}],
    "joints": [
      {"name": "main", "type": "revolute", "axis": [0, 0, 1],
       "a": {"body": "crank", "s": 0}, "b": {"body": "ground"}},
      {"name": "crankpin", "type": "spherical", "a": {"body": "rod", "s": 0}, "b": {"body": "crank", "s": 1}},
      {"name": "wristpin", "type": "spherical", "a": {"body": "rod", "s": 1}, "b": {"body": "slider"}},
      {"name": "guide", "type": "prismatic", "axis": [1, 0, 0], "a": {"body": "slider"}, "b": {"body": "ground"}}],
    "forces": [{"name": "spin", "type": "torque", "at": {"body": "crank"}, "axis": [0, 0, 1],
                "value": "0.5"}])";
}

std::string cablePendulum() {
  // A soft 1 m rubber-like rod (E = 2e7 Pa, 2 cm round), 4 ANCF cable elements, pinned at one
  // end, released horizontal: large bending during the swing.
  return R"("gravity": [0, 0, -9.81],
    "bodies": [{"name": "rod", "type": "beam", "from": [0, 0, 0], "to": [1, 0, 0], "up": [0, 0, 1],
       "section": {"shape": "circle", "diameter": 0.02},
       "material": {"density": 1100, "youngs_modulus": 2e7, "poisson_ratio": 0.45},
       "formulation": {"type": "ancf-cable", "elements": 4}}],
    "joints": [{"name": "pin", "type": "spherical", "a": {"body": "rod", "s": 0}, "b": {"body": "ground"}}])";
}

std::string modalPendulum() {
  // A 1 m aluminium strip (30 x 3 mm), 3 free-free modes, pinned at one end about y, released
  // horizontal: the floating frame rotates a quarter turn while the strip vibrates.
  return R"("gravity": [0, 0, -9.81],
    "bodies": [{"name": "strip", "type": "beam", "from": [0, 0, 0], "to": [1, 0, 0], "up": [0, 0, 1],
       "section": {"shape": "rectangle", "width": 0.03, "height": 0.003},
       "material": {"density": 2700, "youngs_modulus": 7e10, "poisson_ratio": 0.33},
       "formulation": {"type": "modal", "modes": 3}}],
    "joints": [{"name": "pin", "type": "revolute", "axis": [0, 1, 0],
       "a": {"body": "strip", "s": 0}, "b": {"body": "ground"}}])";
}

// Final coordinates of a fixed-step run of `integrator` with step h.
Eigen::VectorXd finalState(const Scene& sc, const std::string& integrator, double h) {
  std::ostringstream j;
  j << std::setprecision(17) << "{" << sc.json << R"(, "solver": {"t_end": )" << sc.t_end
    << R"(, "integrator": ")" << integrator << R"(", "step": )" << h
    << R"(, "output_step": )" << sc.t_end << R"(, "tolerance": 1e-13, "max_iterations": 30}})";
  auto sim = build(j.str());
  const RunResult r = sim->run([](double, const std::vector<double>&) {});
  EXPECT_EQ(r.status, "ok") << sc.name << " " << integrator << " h = " << h << ": " << r.error;
  return sim->state().q;
}

// Observed orders from runs at h, h/2, h/4, h/8: log2 of the ratios of successive differences.
std::vector<double> observedOrders(const Scene& sc, const std::string& integrator, double h) {
  std::vector<Eigen::VectorXd> q;
  for (int k = 0; k < 4; ++k) q.push_back(finalState(sc, integrator, h / (1 << k)));
  std::vector<double> d, p;
  for (int k = 0; k + 1 < 4; ++k) d.push_back((q[k] - q[k + 1]).lpNorm<Eigen::Infinity>());
  for (int k = 0; k + 1 < 3; ++k) p.push_back(std::log2(d[k] / d[k + 1]));
  std::cout << "  " << sc.name << " " << integrator << " h = " << h << ": differences";
  for (double x : d) std::cout << " " << x;
  std::cout << "; orders";
  for (double x : p) std::cout << " " << x;
  std::cout << "\n";
  return p;
}

std::vector<Scene> scenes() {
  return {
      {"free-body", asymmetricBody(), 2.0, 0.02, 0.02, 0.04},
      {"double-pendulum", doublePendulum(), 1.0, 0.01, 0.005, 0.01},
      {"slider-crank", sliderCrank(), 0.2, 2e-3, 2e-3, 4e-3},
      {"ancf-cable", cablePendulum(), 0.2, 5e-4, 1e-4, 4e-4},
      {"modal-beam", modalPendulum(), 0.2, 5e-4, 2e-4, 1e-3},
  };
}

class ConvergenceOrder : public ::testing::TestWithParam<std::string> {};

TEST_P(ConvergenceOrder, ObservedOrderByStepHalvingIsTheNominalOne) {
  const std::string integrator = GetParam();
  const IntegratorTraits& traits = *integratorTraits(integrator);
  const int p = traits.order;
  for (const Scene& sc : scenes()) {
    const double h = traits.implicit ? sc.h_implicit : p == 4 ? sc.h_abm : sc.h_rk45;
    const std::vector<double> orders = observedOrders(sc, integrator, h);
    // The finer pair is the asymptotic one: at least the nominal order less 0.3, and not far
    // above it (higher-order error terms still settling push the explicit ones up to +0.6).
    EXPECT_GE(orders.back(), p - 0.3) << sc.name << " " << integrator;
    EXPECT_LE(orders.back(), p + 0.75) << sc.name << " " << integrator;
  }
}

INSTANTIATE_TEST_SUITE_P(Registered, ConvergenceOrder,
                         ::testing::ValuesIn(registeredIntegrators()),
                         [](const auto& info) { return test::testName(info.param); });

}  // namespace
}  // namespace flexmbd
