// The pendulums the integrator and trade-off tests share.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

#include "io/csv.h"

namespace flexmbd::test {

// The large-amplitude pendulum of the integrator tests: a 1 kg ball (inertia 0.001 kg m^2)
// 1 m from a revolute about y, released at rest theta0 (rad) from the downward vertical;
// sensor p: x of the ball. `solver` is the solver object's JSON text. Period
// T = 4 sqrt(I_O / (m g L)) K(sin(theta0 / 2)), I_O = 1.001 kg m^2.
inline std::string largePendulum(double theta0, const std::string& solver) {
  auto exact = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return std::string(buf);
  };
  const double x = std::sin(theta0), z = -std::cos(theta0);
  return R"({
    "bodies": [{"name": "ball", "type": "rigid", "mass": 1.0, "inertia": [0.001, 0.001, 0.001],
                "position": [)" + exact(x) + ", 0, " + exact(z) + R"(]}],
    "joints": [{"name": "pivot", "type": "revolute", "axis": [0, 1, 0],
                "a": {"body": "ball", "point": [)" + exact(-x) + ", 0, " + exact(-z) + R"(]},
                "b": {"body": "ground"}}],
    "sensors": [{"name": "p", "type": "position", "at": {"body": "ball"}, "component": "x"}],
    "solver": )" + solver + "}";
}

// The trade-off tests' compound pendulum: 1 kg ball 1 m from a revolute pivot (axis y) at the
// origin, released at rest THETA0 from the downward vertical; sensor "ball" (x, y, z), hht at
// 1 ms, output every 10 ms.
inline std::string tradeoffPendulum(double theta0, double t_end) {
  return R"J({"name": "small-pendulum", "gravity": [0, 0, -9.81],
  "bodies": [{"name": "ball", "type": "rigid", "mass": 1, "inertia": [0.001, 0.001, 0.001],
              "position": [)J" + io::formatNumber(std::sin(theta0)) + ", 0, " +
         io::formatNumber(-std::cos(theta0)) + R"J(]}],
  "joints": [{"name": "pivot", "type": "revolute", "axis": [0, 1, 0],
              "a": {"body": "ball", "point": [)J" + io::formatNumber(-std::sin(theta0)) +
         ", 0, " + io::formatNumber(std::cos(theta0)) + R"J(]}, "b": {"body": "ground"}}],
  "sensors": [{"name": "ball", "type": "position", "at": {"body": "ball"}}],
  "solver": {"t_end": )J" + io::formatNumber(t_end) +
         R"J(, "integrator": "hht", "step": 1e-3, "output_step": 0.01}})J";
}

}  // namespace flexmbd::test
