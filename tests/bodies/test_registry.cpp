// Mass properties of bodies built from geometry, against textbook formulas.
#include <gtest/gtest.h>

#include <cmath>

#include "bodies/rigid/rigid_body.h"
#include "support/fixture.h"

namespace flexmbd {
namespace {

const RigidBodyData& dataOf(Simulation& sim, const std::string& name) {
  auto& b = *sim.compiledModel().bodies[sim.compiledModel().bodyIndex(name)];
  return dynamic_cast<const RigidBody&>(b).data();
}

TEST(BodyRegistry, RigidBeamAndPlateAndShapesHaveTextbookMassProperties) {
  auto sim = test::build(R"J({"bodies": [
    {"name": "rod", "type": "beam", "from": [0, 0, 0], "to": [0, 2, 0], "up": [0, 0, 1],
     "section": {"shape": "rectangle", "width": 0.1, "height": 0.02},
     "material": {"density": 1000, "youngs_modulus": 1e9}, "formulation": {"type": "rigid"}},
    {"name": "sheet", "type": "plate", "origin": [0, 0, 0], "u": [0.4, 0, 0], "v": [0, 0.2, 0],
     "thickness": 0.01, "material": {"density": 500, "youngs_modulus": 1e9},
     "formulation": {"type": "rigid"}},
    {"name": "ball", "type": "rigid", "density": 1000, "shape": {"type": "sphere", "radius": 0.1}},
    {"name": "can", "type": "rigid", "density": 1000,
     "shape": {"type": "cylinder", "radius": 0.1, "length": 0.5}}]})J");
  // Rod: m = rho A L; about its axis rho L (Iy + Iz); transverse m L^2/12 + rho L I.
  const auto& rod = dataOf(*sim, "rod");
  const double m = 1000 * 0.1 * 0.02 * 2;
  EXPECT_NEAR(rod.mass, m, 1e-12);
  EXPECT_NEAR(rod.inertia(0, 0), 1000 * 2 * (0.1 * std::pow(0.02, 3) + 0.02 * std::pow(0.1, 3)) / 12, 1e-12);
  // About the width axis (body y) the height counts: Iy = w h^3 / 12; about up: Iz = h w^3 / 12.
  EXPECT_NEAR(rod.inertia(1, 1), m * 4 / 12 + 1000 * 2 * 0.1 * std::pow(0.02, 3) / 12, 1e-12);
  EXPECT_NEAR(rod.inertia(2, 2), m * 4 / 12 + 1000 * 2 * 0.02 * std::pow(0.1, 3) / 12, 1e-12);
  EXPECT_TRUE(rod.r0.isApprox(Vec3(0, 1, 0)));
  // Plate a x b x t: I_normal = m (a^2 + b^2) / 12.
  const auto& sheet = dataOf(*sim, "sheet");
  const double mp = 500 * 0.4 * 0.2 * 0.01;
  EXPECT_NEAR(sheet.mass, mp, 1e-12);
  EXPECT_NEAR(sheet.inertia(2, 2), mp * (0.16 + 0.04) / 12, 1e-12);
  EXPECT_NEAR(sheet.inertia(0, 0), mp * (0.04 + 1e-4) / 12, 1e-12);
  // Sphere 2/5 m r^2; cylinder m r^2 / 2 about its axis, m (3 r^2 + L^2) / 12 across.
  const auto& ball = dataOf(*sim, "ball");
  EXPECT_NEAR(ball.mass, 1000 * 4.0 / 3 * M_PI * 1e-3, 1e-12);
  EXPECT_NEAR(ball.inertia(1, 1), 0.4 * ball.mass * 0.01, 1e-12);
  const auto& can = dataOf(*sim, "can");
  EXPECT_NEAR(can.inertia(2, 2), 0.5 * can.mass * 0.01, 1e-12);
  EXPECT_NEAR(can.inertia(0, 0), can.mass * (0.03 + 0.25) / 12, 1e-12);
}

TEST(BodyRegistry, ModalBeamsAndPlatesHaveAFrameAndOneCoordinatePerMode) {
  // Reference: the FFRF layout, q = [r (3), p (4), a (modes)], one normalization row.
  auto sim = test::build(R"J({"bodies": [
    {"name": "rod", "type": "beam", "from": [0, 0, 0], "to": [1, 0, 0], "up": [0, 0, 1],
     "section": {"shape": "circle", "diameter": 0.01},
     "material": {"density": 7800, "youngs_modulus": 2e11},
     "formulation": {"type": "modal", "modes": 4}},
    {"name": "sheet", "type": "plate", "origin": [0, 0, 1], "u": [0.3, 0, 0], "v": [0, 0.2, 0],
     "thickness": 0.002, "material": {"density": 7800, "youngs_modulus": 2e11},
     "formulation": {"type": "modal", "modes": 3, "fe_elements": [4, 4]}}]})J");
  const auto& bodies = sim->compiledModel().bodies;
  EXPECT_EQ(bodies[1]->formulation(), "modal");
  EXPECT_EQ(bodies[1]->size(), 7 + 4);
  EXPECT_EQ(bodies[2]->size(), 7 + 3);
  EXPECT_EQ(bodies[1]->intrinsicRows(), 1);
  // The frame sits at the centroid with the reference axes.
  Vec3 r;
  Eigen::Vector4d p;
  VecX q(11), v(11);
  bodies[1]->initialState(q, v);
  ASSERT_TRUE(bodies[1]->framePose(q, r, p));
  EXPECT_LT((r - Vec3(0.5, 0, 0)).norm(), 1e-15);
}

}  // namespace
}  // namespace flexmbd
