// A model for the threaded element loops: an ANCF cable cantilever (L = 1 m, steel, 0.01 m
// square, light stiffness-proportional damping) and a 0.3 m square, 1 mm steel ANCF plate
// hanging from a corner, under gravity, hht at h = 1e-3 on `threads` threads.
#pragma once

#include <string>

namespace flexmbd::test {

inline std::string cableAndPlate(int cable_elements, int plate_elements, int threads,
                                 double t_end = 1.0) {
  const std::string n = std::to_string(plate_elements);
  return R"({"bodies": [
      {"name": "cable", "type": "beam", "from": [0, 0, 0], "to": [1, 0, 0], "up": [0, 0, 1],
       "section": {"shape": "rectangle", "width": 0.01, "height": 0.01},
       "material": {"density": 7800, "youngs_modulus": 2e11, "damping": {"stiffness_proportional": 1e-5}},
       "formulation": {"type": "ancf-cable", "elements": )" +
         std::to_string(cable_elements) + R"(}},
      {"name": "sheet", "type": "plate", "origin": [0, 0, -1], "u": [0.3, 0, 0], "v": [0, 0.3, 0],
       "thickness": 0.001, "material": {"density": 7800, "youngs_modulus": 2e11},
       "formulation": {"type": "ancf-plate", "elements": [)" +
         n + ", " + n + R"(]}}],
    "joints": [{"name": "clamp", "type": "fixed", "a": {"body": "cable", "s": 0}, "b": {"body": "ground"}},
               {"name": "pin", "type": "spherical", "a": {"body": "sheet", "uv": [0, 0]}, "b": {"body": "ground"}}],
    "sensors": [{"name": "tip", "type": "position", "at": {"body": "cable", "s": 1}}],
    "solver": {"integrator": "hht", "step": 1e-3, "t_end": )" +
         std::to_string(t_end) + R"(, "threads": )" + std::to_string(threads) + "}}";
}

}  // namespace flexmbd::test
