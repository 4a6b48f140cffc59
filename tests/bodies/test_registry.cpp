// core/bodies/registry.cpp: mass properties of bodies built from geometry against textbook
// formulas; every registered formulation inside an assembled finite-difference check; the
// formulation shorthands.
#include "bodies/registry.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "bodies/rigid/rigid_body.h"
#include "support/dae.h"
#include "support/fixture.h"
#include "support/hanging.h"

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

TEST(BodyRegistry, EveryFormulationPassesAnAssembledJacobianCheckWithAJointATorqueAndAForce) {
  // Reference: central differences of the assembled residual M a + Phi_q^T lambda - Q and of
  // Phi, at a state off the reference (random q deformation and v, seed 11), for each
  // formulation on each body type it applies to, hung by a revolute joint (a spherical one on
  // a body whose markers carry only a tangent) and by a fixed joint.
  int checked = 0;
  for (const FormulationDescriptor* f : formulations()) {
    for (const FormulationUse& use : f->uses) {
      // The body says whether its markers carry a full frame (a fixed joint needs none).
      auto clamped = test::build(test::hangingModel(*f, use.body_type, "fixed"));
      const Body& body = *clamped->compiledModel().bodies[clamped->compiledModel().bodyIndex("b")];
      const std::string hinge = body.frameAxes() == 3 ? "revolute" : "spherical";
      for (const std::string& joint : {hinge, std::string("fixed")}) {
        SCOPED_TRACE(f->name + " " + bodyTypeName(use.body_type) + " " + joint);
        auto sim = test::build(test::hangingModel(*f, use.body_type, joint));
        test::DaeAtStart start = test::daeOf(*sim);
        const int n = start.dae.numCoordinates(), m = start.dae.numConstraints();
        std::mt19937 rng(11);
        std::uniform_real_distribution<double> u(-1, 1);
        auto random = [&](int size, double scale) {
          return VecX(VecX::NullaryExpr(size, [&] { return scale * u(rng); }));
        };
        const VecX q = start.q0 + random(n, 0.02), v = random(n, 0.5);
        test::checkDaeJacobians(start.dae, 0.37, q, v, random(n, 1.0), random(m, 10.0));
        // At t = 0 the position sensor is where the spec puts its point.
        RunResult r;
        const auto rows = test::runRows(test::hangingModel(*f, use.body_type, joint), r);
        ASSERT_FALSE(rows.empty());
        const auto& columns = sim->columns();
        const auto x = std::find(columns.begin(), columns.end(), "pos.x") - columns.begin();
        ASSERT_LT(x + 2, static_cast<long>(columns.size()));
        const Vec3 p(rows[0][1 + x], rows[0][2 + x], rows[0][3 + x]);
        EXPECT_LT((p - test::sensorPoint(use.body_type)).norm(), 1e-9);
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 2 * static_cast<int>(formulations().size()));
}

TEST(BodyRegistry, NamesAreUniqueAndFoundAndEveryFormulationCanBeBuiltAndDrawn) {
  // Reference: the table itself; a body built by a descriptor reports its name.
  std::set<std::string> names;
  for (const FormulationDescriptor* f : formulations()) {
    EXPECT_TRUE(names.insert(f->name).second) << f->name;
    EXPECT_EQ(findFormulation(f->name), f);
    EXPECT_FALSE(f->uses.empty()) << f->name;
    EXPECT_FALSE(f->drawing.empty()) << f->name;
    ASSERT_TRUE(f->make && f->draw) << f->name;
    EXPECT_EQ(f->deflection_check == DeflectionCheck::LinearModes, f->elastic_deflection != nullptr);
    for (const FormulationUse& use : f->uses) {
      auto sim = test::build(test::hangingModel(*f, use.body_type, "fixed"));
      const Body& body = *sim->compiledModel().bodies[sim->compiledModel().bodyIndex("b")];
      EXPECT_EQ(body.formulation(), f->name);
      spec::Body b = sim->model().bodies[0];
      EXPECT_EQ(formulationOf(b), f);
      const Drawing d = f->draw(b, body);
      EXPECT_EQ(d.kind, f->drawing);
      EXPECT_EQ(d.pose_position.has_value(), f->has_frame) << f->name;
    }
  }
  EXPECT_EQ(findFormulation("no-such"), nullptr);
  spec::Body plate;
  plate.type = spec::BodyType::Plate;
  plate.formulation.type = "ancf-cable";  // a beam formulation
  EXPECT_EQ(formulationOf(plate), nullptr);
  spec::Body ball;
  EXPECT_EQ(formulationOf(ball), findFormulation("rigid"));
}

TEST(BodyRegistry, ShorthandsOfEveryFormulationReadAndWriteBack) {
  // Reference: the shorthand grammar (registry.h): NAME, NAME:N or NAME:NxM by CountKey.
  for (const FormulationDescriptor* f : formulations()) {
    const std::string text = f->name + (f->count.size == 1   ? ":3"
                                        : f->count.size == 2 ? ":3x2"
                                                             : "");
    const FormulationShorthand s = parseFormulationShorthand(text);
    EXPECT_EQ(s.formulation, f);
    EXPECT_EQ(static_cast<int>(s.counts.size()), f->count.size);
    spec::Formulation base;
    base.type = f->name;
    base.mode_set = "craig-bampton";
    const spec::Formulation same = applyShorthand(s, base);
    EXPECT_EQ(formulationShorthand(same), text);
    EXPECT_EQ(same.mode_set, "craig-bampton");  // the same type keeps its other keys
    base.type = f->name == "rigid" ? "modal" : "rigid";
    EXPECT_EQ(applyShorthand(s, base).mode_set, "free");  // another type starts from defaults
    if (f->count.size > 0) {
      EXPECT_THROW(parseFormulationShorthand(f->name), std::invalid_argument);
      EXPECT_THROW(parseFormulationShorthand(f->name + ":0"), std::invalid_argument);
      EXPECT_THROW(parseFormulationShorthand(f->name + ":x"), std::invalid_argument);
    } else {
      EXPECT_THROW(parseFormulationShorthand(f->name + ":2"), std::invalid_argument);
    }
  }
  EXPECT_EQ(applyShorthand(parseFormulationShorthand("modal:4"), {}).modes, 4);
  EXPECT_EQ(applyShorthand(parseFormulationShorthand("ancf-plate:4x2"), {}).elements_uv,
            (std::array<int, 2>{4, 2}));
  EXPECT_THROW(parseFormulationShorthand("ancf-plate:4"), std::invalid_argument);
  EXPECT_THROW(parseFormulationShorthand("bogus:4"), std::invalid_argument);
}

}  // namespace
}  // namespace flexmbd
