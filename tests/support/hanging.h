// A small model for each registered formulation (bodies/registry.h): one soft, damped beam
// or plate hung from the ground by a joint, loaded by a force and a torque, with sensors.
#pragma once

#include <string>

#include "bodies/registry.h"

namespace flexmbd::test {

// The formulation object of `f` with small counts (2 of each, 2 x 2 on plates).
inline std::string formulationJson(const FormulationDescriptor& f) {
  std::string j = R"J({"type": ")J" + f.name + "\"";
  if (f.count.size == 1) j += ", \"" + f.count.key + "\": 2";
  if (f.count.size == 2) j += ", \"" + f.count.key + "\": [2, 2]";
  return j + "}";
}

// A soft beam or plate of formulation `f` with mass-proportional damping (the stiffness-
// proportional kind's q-derivative is left out of ANCF Newton matrices by design:
// element_assembly.h) that hangs from the ground by `joint` at
// its start, carries a point force at its far end and a torque in its middle, and has a
// position sensor (and an orientation sensor when it has a frame).
inline std::string hangingModel(const FormulationDescriptor& f, spec::BodyType type,
                                const std::string& joint) {
  const bool beam = type == spec::BodyType::Beam;
  // A point on the body: at s on a beam, at uv on a plate.
  auto at = [&](const std::string& s, const std::string& uv) {
    return R"J({"body": "b", )J" + (beam ? R"J("s": )J" + s : R"J("uv": )J" + uv) + "}";
  };
  const std::string body =
      std::string(beam ? R"J("type": "beam", "from": [0, 0, 0], "to": [0.8, 0.1, -0.2],
                         "section": {"shape": "rectangle", "width": 0.02, "height": 0.01})J"
                       : R"J("type": "plate", "origin": [0, 0, 0], "u": [0.4, 0, 0],
                         "v": [0, 0.3, 0.05], "thickness": 0.005)J") +
      R"J(, "material": {"density": 1000, "youngs_modulus": 1e5,
                       "damping": {"mass_proportional": 0.1}},
         "formulation": )J" + formulationJson(f);
  const std::string hinge = R"J({"name": "hinge", "type": ")J" + joint +
                            R"J(", "a": {"body": "ground", "point": [0, 0, 0]}, "b": )J" +
                            at("0", "[0, 0]") +
                            (joint == "revolute" ? R"J(, "axis": [0, 1, 0]})J" : "}");
  const std::string forces =
      R"J({"name": "push", "type": "point_force", "at": )J" + at("1", "[1, 1]") +
      R"J(, "direction": [0.3, 0, -1], "value": "20 + sin(t)"},
        {"name": "twist", "type": "torque", "at": )J" + at("0.5", "[0.5, 0.5]") +
      R"J(, "axis": [1, 0.5, 0.2], "value": "5*cos(t)"})J";
  std::string sensors =
      R"J({"name": "pos", "type": "position", "at": )J" + at("0.7", "[0.7, 0.4]") + "}";
  if (f.has_frame) sensors += R"J(, {"name": "turn", "type": "orientation", "body": "b"})J";
  return R"J({"bodies": [{"name": "b", )J" + body + "}], \"joints\": [" + hinge +
         "], \"forces\": [" + forces + "], \"sensors\": [" + sensors +
         R"J(], "solver": {"t_end": 0.001, "step": 0.001}})J";
}

// Where the position sensor's point is at t = 0 (the spec's geometry).
inline Vec3 sensorPoint(spec::BodyType type) {
  if (type == spec::BodyType::Beam) return 0.7 * Vec3(0.8, 0.1, -0.2);
  return 0.7 * Vec3(0.4, 0, 0) + 0.4 * Vec3(0, 0.3, 0.05);
}

}  // namespace flexmbd::test
