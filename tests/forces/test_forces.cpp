// Force elements against closed-form motions: a damped mass-spring (linear oscillator),
// a constant point force off the CM (translation + spin-up), a torque about a principal axis.
#include <gtest/gtest.h>

#include <cmath>

#include "support/fixture.h"

namespace flexmbd {
namespace {

std::vector<std::vector<double>> rowsOf(const std::string& json) {
  RunResult r;
  const auto rows = test::runRows(json, r);
  EXPECT_EQ(r.status, "ok") << r.error;
  return rows;
}

TEST(Forces, SpringDamperIsALinearOscillator) {
  // Reference: x(t) = x0 e^{-zeta w t} (cos wd t + zeta w / wd sin wd t), w = sqrt(k/m),
  // zeta = c / (2 sqrt(k m)); the mass starts 0.1 m beyond the free length, no gravity.
  const double k = 400, c = 4, m = 1.0, x0 = 0.1;
  const auto rows = rowsOf(R"J({"gravity": [0, 0, 0],
    "bodies": [{"name": "m", "type": "rigid", "mass": 1.0, "inertia": [0.01, 0.01, 0.01],
                "position": [0.6, 0, 0]}],
    "joints": [{"name": "rail", "type": "prismatic", "axis": [1, 0, 0], "a": {"body": "m"},
                "b": {"body": "ground"}}],
    "forces": [{"name": "s", "type": "spring_damper", "a": {"body": "m"},
                "b": {"body": "ground", "point": [0, 0, 0]}, "stiffness": 400, "damping": 4,
                "free_length": 0.5}],
    "sensors": [{"name": "p", "type": "position", "at": {"body": "m"}, "component": "x"}],
    "solver": {"t_end": 1.0, "integrator": "abm-pece", "step": 1e-3, "output_step": 0.01}})J");
  const double w = std::sqrt(k / m), zeta = c / (2 * std::sqrt(k * m));
  const double wd = w * std::sqrt(1 - zeta * zeta);
  double err = 0;
  for (const auto& r : rows) {
    const double t = r[0];
    const double x = x0 * std::exp(-zeta * w * t) * (std::cos(wd * t) + zeta * w / wd * std::sin(wd * t));
    err = std::max(err, std::abs(r[1] - 0.5 - x));
  }
  EXPECT_LT(err, 1e-6 * x0 * 100);
}

TEST(Forces, PointForceOffTheCentreTranslatesAndSpinsUp) {
  // Reference: Newton-Euler for a constant force F y at r = 0.2 x from the CM of a free body:
  // v_CM = F t / m, and omega_z = (r x F)_z t / I_zz while the rotation stays small
  // (t = 0.05 s: angle 0.1 rad, so the world-fixed force still acts almost at 0.2 x).
  const auto rows = rowsOf(R"J({"gravity": [0, 0, 0],
    "bodies": [{"name": "plate", "type": "rigid", "mass": 2.0, "inertia": [0.1, 0.1, 0.1]}],
    "forces": [{"name": "push", "type": "point_force", "at": {"body": "plate", "point": [0.2, 0, 0]},
                "direction": [0, 1, 0], "value": "10"}],
    "sensors": [{"name": "v", "type": "velocity", "at": {"body": "plate"}},
                {"name": "q", "type": "orientation", "body": "plate"}],
    "solver": {"t_end": 0.05, "integrator": "abm-pece", "step": 1e-4}})J");
  const auto& r = rows.back();
  // The CM velocity is exactly F t / m whatever the rotation (force fixed in world).
  EXPECT_NEAR(r[2], 10 * 0.05 / 2.0, 1e-9);
  // Rotation angle about z: theta = (r x F)_z t^2 / (2 I) = 2 * 0.0025 / 0.2 = 0.025 rad,
  // to first order (the moment arm shrinks as cos(theta): relative error ~ theta^2 / 6).
  const double theta = 2 * std::atan2(r[7], r[4]);
  EXPECT_NEAR(theta, 0.025, 0.025 * 2e-3);
}

TEST(Forces, TorqueSpinsUpAboutAPrincipalAxis) {
  // Reference: omega = T t / I about the torque's axis (a principal axis): angle T t^2 / (2 I).
  const auto rows = rowsOf(R"J({"gravity": [0, 0, 0],
    "bodies": [{"name": "wheel", "type": "rigid", "mass": 1.0, "inertia": [0.3, 0.3, 0.5]}],
    "forces": [{"name": "motor", "type": "torque", "at": {"body": "wheel"}, "axis": [0, 0, 1],
                "value": "2*t"}],
    "sensors": [{"name": "q", "type": "orientation", "body": "wheel"}],
    "solver": {"t_end": 1.0, "integrator": "hht", "step": 1e-3}})J");
  // T = 2 t: omega = t^2 / I, angle = t^3 / (3 I) = 1 / 1.5.
  const auto& r = rows.back();
  const double theta = 2 * std::atan2(r[4], r[1]);
  EXPECT_NEAR(theta, 1.0 / 1.5, 1e-5);
}

}  // namespace
}  // namespace flexmbd
