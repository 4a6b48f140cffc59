// Compile: the attachments a modal body's Craig-Bampton modes are built on, and which of them
// need their rotations. Reference: the count of the set, modes + (3 or 6 per point) - 6, and
// + 1 when every point only translates: the points lie on the beam's axis and leave the spin
// about it free (craig_bampton.h).
#include <gtest/gtest.h>

#include <string>

#include "bodies/modal/modal_body.h"
#include "support/fixture.h"

namespace flexmbd {
namespace {

// A 1 m modal beam along x (4 fixed-interface modes) with `joints` and `forces` (JSON arrays).
std::string beamWith(const std::string& joints, const std::string& forces) {
  return R"J({"gravity": [0, 0, 0],
    "bodies": [{"name": "bar", "type": "beam", "from": [0, 0, 0], "to": [1, 0, 0], "up": [0, 0, 1],
      "section": {"shape": "rectangle", "width": 0.02, "height": 0.005},
      "material": {"density": 7800, "youngs_modulus": 2e11},
      "formulation": {"type": "modal", "modes": 4, "fe_elements": 10, "mode_set": "craig-bampton"}}],
    "joints": )J" + joints + R"J(, "forces": )J" + forces + R"J(,
    "solver": {"t_end": 0.01, "integrator": "hht", "step": 1e-3}})J";
}

int modalCoordinates(const std::string& json) {
  auto sim = test::build(json);
  const auto* b = dynamic_cast<const ModalBody*>(sim->compiledModel().bodies[1].get());
  EXPECT_NE(b, nullptr);
  return b ? b->modes() : -1;
}

const std::string kPin =
    R"J({"name": "pin", "type": "spherical", "a": {"body": "bar", "s": 0}, "b": {"body": "ground"}})J";

TEST(Compile, PointsThatOnlyTransmitForcesGetTranslationalConstraintModes) {
  // Spherical joint and point force: 4 + 3 + 3 + 1 - 6.
  const std::string push =
      R"J({"name": "f", "type": "point_force", "at": {"body": "bar", "s": 1}, "direction": [0, 0, 1], "value": "1"})J";
  EXPECT_EQ(modalCoordinates(beamWith("[" + kPin + "]", "[" + push + "]")), 5);
  // A spring, and a frictionless contact's sphere, use only their points' positions.
  const std::string spring =
      R"J({"name": "k", "type": "spring_damper", "a": {"body": "bar", "s": 1}, "b": {"body": "ground", "point": [1, 0, -1]}, "stiffness": 10})J";
  EXPECT_EQ(modalCoordinates(beamWith("[" + kPin + "]", "[" + spring + "]")), 5);
  const std::string contact =
      R"J({"name": "c", "type": "contact", "a": {"body": "bar", "s": 1}, "b": {"body": "ground"}, "radius": 0.01, "stiffness": 1e5, "normal": [0, 0, 1]})J";
  EXPECT_EQ(modalCoordinates(beamWith("[" + kPin + "]", "[" + contact + "]")), 5);
  // Side a of an inline joint: a's point on b's line.
  const std::string inline_a =
      R"J({"name": "l", "type": "inline", "a": {"body": "bar", "s": 1}, "b": {"body": "ground"}, "axis": [1, 0, 0]})J";
  EXPECT_EQ(modalCoordinates(beamWith("[" + kPin + ", " + inline_a + "]", "[]")), 5);
}

TEST(Compile, PointsWhoseOrientationIsUsedKeepRotationalConstraintModes) {
  // A torque at s = 1: 4 + 3 + 6 - 6. A revolute joint instead of the pin: the same.
  const std::string twist =
      R"J({"name": "t", "type": "torque", "at": {"body": "bar", "s": 1}, "axis": [0, 1, 0], "value": "1"})J";
  EXPECT_EQ(modalCoordinates(beamWith("[" + kPin + "]", "[" + twist + "]")), 7);
  const std::string hinge =
      R"J({"name": "h", "type": "revolute", "a": {"body": "bar", "s": 0}, "b": {"body": "ground"}, "axis": [0, 1, 0]})J";
  const std::string push =
      R"J({"name": "f", "type": "point_force", "at": {"body": "bar", "s": 1}, "direction": [0, 0, 1], "value": "1"})J";
  EXPECT_EQ(modalCoordinates(beamWith("[" + hinge + "]", "[" + push + "]")), 7);
  // The line's side of an inline joint carries the line.
  const std::string inline_b =
      R"J({"name": "l", "type": "inline", "a": {"body": "ground", "point": [1, 0, 0]}, "b": {"body": "bar", "s": 1}, "axis": [1, 0, 0]})J";
  EXPECT_EQ(modalCoordinates(beamWith("[" + kPin + ", " + inline_b + "]", "[]")), 7);
  // A point shared by a spherical joint and a torque needs its rotations.
  EXPECT_EQ(modalCoordinates(beamWith("[" + kPin + "]",
                                      R"J([{"name": "t", "type": "torque", "at": {"body": "bar", "s": 0}, "axis": [0, 1, 0], "value": "1"}])J")),
            4 + 6 - 6);
}

TEST(Compile, TheSeedBeamKeepsEightModalCoordinates) {
  // models/seed-modal-beam.json: two spherical joints and a point force, all on the axis:
  // 4 fixed-interface + 3 x 3 translational + 1 rotational constraint modes - 6 rigid.
  EXPECT_EQ(modalCoordinates(test::readModel("seed-modal-beam.json")), 8);
}

}  // namespace
}  // namespace flexmbd
