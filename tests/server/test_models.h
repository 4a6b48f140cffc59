// Scenes the server tests share (as JSON text).
#pragma once

#include <string>

#include "io/csv.h"

namespace flexmbd::server::testing {

// The compound pendulum of models/pendulum.json (a 1 kg ball 1 m from a revolute pivot about
// y, released from the horizontal), with the ball's position and the energies as sensors.
inline std::string pendulum(double t_end = 0.5, double output_step = 1e-2) {
  return R"J({"name": "pend",
  "bodies": [{"name": "ball", "type": "rigid", "mass": 1, "inertia": [0.001, 0.001, 0.001],
              "position": [1, 0, 0], "shape": {"type": "sphere", "radius": 0.05}}],
  "joints": [{"name": "pivot", "type": "revolute", "axis": [0, 1, 0],
              "a": {"body": "ball", "point": [-1, 0, 0]}, "b": {"body": "ground"}}],
  "sensors": [{"name": "ball", "type": "position", "at": {"body": "ball"}},
              {"name": "e", "type": "energy"}],
  "solver": {"t_end": )J" +
         io::formatNumber(t_end) + R"J(, "integrator": "hht", "step": 1e-3, "output_step": )J" +
         io::formatNumber(output_step) + "}}";
}

}  // namespace flexmbd::server::testing
