// core/io/model_io_bodies.cpp: every rule of rigid bodies, beams and plates.
#include <gtest/gtest.h>

#include <cmath>

#include "io/model_io_test_util.h"

namespace flexmbd::io {
namespace {

using namespace flexmbd::io::testing;

// A rigid body "ball" with extra keys (a leading comma included).
std::string rigid(const std::string& keys) {
  return withBodies(R"({ "name": "ball", "type": "rigid")" + keys + " }");
}
std::string rigidWithMass(const std::string& keys) {
  return rigid(R"(, "mass": 1, "inertia": [1, 1, 1])" + keys);
}

// A beam "beam" whose keys are replaced or added by `keys` (JSON object members, or "").
std::string beam(const std::string& section, const std::string& material,
                 const std::string& formulation, const std::string& keys = "") {
  return withBodies(R"({ "name": "beam", "type": "beam", )" +
                    std::string(keys.empty() ? R"("from": [0, 0, 0], "to": [1, 0, 0])" : keys) +
                    ", \"section\": " + section + ", \"material\": " + material +
                    ", \"formulation\": " + formulation + " }");
}
const char* kSection = R"({ "shape": "rectangle", "width": 0.1, "height": 0.01 })";
const char* kMaterial = R"({ "density": 7800, "youngs_modulus": 2e11 })";
const char* kFormulation = R"({ "type": "ancf-beam", "elements": 4 })";

std::string beamSection(const std::string& section) {
  return beam(section, kMaterial, kFormulation);
}
std::string beamMaterial(const std::string& material) {
  return beam(kSection, material, kFormulation);
}
std::string beamFormulation(const std::string& formulation) {
  return beam(kSection, kMaterial, formulation);
}
std::string beamGeometry(const std::string& keys) {
  return beam(kSection, kMaterial, kFormulation, keys);
}

// A plate "sheet" with the given geometry and formulation.
std::string plate(const std::string& geometry,
                  const std::string& formulation = R"({ "type": "ancf-plate" })") {
  return withBodies(
      R"({ "name": "sheet", "type": "plate", )" + geometry +
      R"(, "material": { "density": 7800, "youngs_modulus": 2e11 }, "formulation": )" +
      formulation + " }");
}
const char* kPlateGeometry =
    R"("origin": [0, 0, 0], "u": [1, 0, 0], "v": [0, 1, 0], "thickness": 0.001)";

// Common to every body.

TEST(ModelIoBodies, TypeRequiredAndKnown) {
  EXPECT_TRUE(
      onlyIssue(withBodies(R"({ "name": "x", "mass": 1 })"), "bodies.x.type", "is required"));
  EXPECT_TRUE(onlyIssue(withBodies(R"({ "name": "x", "type": "rigi" })"), "bodies.x.type",
                        "must be one of rigid, beam, plate"));
}

TEST(ModelIoBodies, Names) {
  EXPECT_TRUE(onlyIssue(withBodies(R"({ "type": "rigid", "mass": 1, "inertia": [1, 1, 1] })"),
                        "bodies[0].name", "is required"));
  EXPECT_TRUE(
      onlyIssue(withBodies(R"({ "name": "", "type": "rigid", "mass": 1, "inertia": [1, 1, 1] })"),
                "bodies[0].name", "must not be empty"));
  EXPECT_TRUE(
      onlyIssue(withBodies(R"({ "name": 7, "type": "rigid", "mass": 1, "inertia": [1, 1, 1] })"),
                "bodies[0].name", "must be a string"));
  EXPECT_TRUE(onlyIssue(
      withBodies(R"({ "name": "a.b", "type": "rigid", "mass": 1, "inertia": [1, 1, 1] })"),
      "bodies[0].name", "must not contain '.'"));
  EXPECT_TRUE(onlyIssue(
      withBodies(R"({ "name": "ground", "type": "rigid", "mass": 1, "inertia": [1, 1, 1] })"),
      "bodies.ground", "the name 'ground' is reserved"));
}

TEST(ModelIoBodies, DuplicateNamesAddressLaterItemsByIndex) {
  const char* text = R"({ "bodies": [
    { "name": "ball", "type": "rigid", "mass": 1, "inertia": [1, 1, 1] },
    { "name": "ball", "type": "rigid", "mass": -1, "inertia": [1, 1, 1] } ] })";
  const Issues issues = parse(text);
  EXPECT_EQ(issues.size(), 2u) << listIssues(issues);
  EXPECT_TRUE(hasIssue(issues, "bodies[1].name", "duplicate body name 'ball'"));
  EXPECT_TRUE(hasIssue(issues, "bodies[1].mass", "must be > 0"));
}

TEST(ModelIoBodies, UnnamedItemsAddressedByIndex) {
  const char* text = R"({ "bodies": [
    { "name": "a", "type": "rigid", "mass": 1, "inertia": [1, 1, 1] },
    { "name": "b", "type": "rigid", "mass": 1, "inertia": [1, 1, 1] },
    { "name": "", "type": "rigid", "mass": 0, "inertia": [1, 1, 1] } ] })";
  const Issues issues = parse(text);
  EXPECT_EQ(issues.size(), 2u) << listIssues(issues);
  EXPECT_TRUE(hasIssue(issues, "bodies[2].mass", "must be > 0"));
}

TEST(ModelIoBodies, KeysOfOtherTypesAreNotUsed) {
  EXPECT_TRUE(onlyIssue(rigidWithMass(R"(, "thickness": 0.1)"), "bodies.ball.thickness",
                        "not used by a rigid body (only by plate)"));
  EXPECT_TRUE(
      onlyIssue(rigidWithMass(R"(, "colour": "red")"), "bodies.ball.colour", "unknown key"));
  EXPECT_TRUE(onlyIssue(beamGeometry(R"("from": [0, 0, 0], "to": [1, 0, 0], "mass": 1)"),
                        "bodies.beam.mass", "not used by a beam body (only by rigid)"));
}

// Rigid bodies.

TEST(ModelIoBodies, RigidMassAndVectors) {
  EXPECT_TRUE(
      onlyIssue(rigid(R"(, "mass": 0, "inertia": [1, 1, 1])"), "bodies.ball.mass", "must be > 0"));
  EXPECT_TRUE(onlyIssue(rigid(R"(, "mass": "heavy", "inertia": [1, 1, 1])"), "bodies.ball.mass",
                        "must be a number"));
  EXPECT_TRUE(onlyIssue(rigid(R"(, "mass": 1e999, "inertia": [1, 1, 1])"), "bodies.ball.mass",
                        "must be finite"));
  EXPECT_TRUE(onlyIssue(rigidWithMass(R"(, "position": [0, 0])"), "bodies.ball.position",
                        "must be an array of 3 numbers"));
  EXPECT_TRUE(onlyIssue(rigidWithMass(R"(, "velocity": [0, 0, 1e999])"), "bodies.ball.velocity[2]",
                        "must be finite"));
  EXPECT_TRUE(onlyIssue(rigidWithMass(R"(, "angular_velocity": {})"),
                        "bodies.ball.angular_velocity", "must be an array of 3 numbers"));
}

TEST(ModelIoBodies, RigidNeedsMassAndInertiaOrShapeAndDensity) {
  const std::string words = "needs mass and inertia, or shape and density";
  EXPECT_TRUE(onlyIssue(rigid(""), "bodies.ball", words));
  EXPECT_TRUE(onlyIssue(rigid(R"(, "mass": 1)"), "bodies.ball", "inertia is missing"));
  EXPECT_TRUE(onlyIssue(rigid(R"(, "inertia": [1, 1, 1])"), "bodies.ball", "mass is missing"));
  EXPECT_TRUE(onlyIssue(rigid(R"(, "shape": { "type": "sphere", "radius": 1 })"), "bodies.ball",
                        "density is missing"));
  EXPECT_TRUE(onlyIssue(rigid(R"(, "density": 1000)"), "bodies.ball", "shape is missing"));
  // With mass and inertia given, a density (for the display shape) is allowed and unused.
  EXPECT_TRUE(valid(rigidWithMass(R"(, "density": 1000)")));
  EXPECT_TRUE(onlyIssue(rigid(R"(, "density": 0, "shape": { "type": "sphere", "radius": 1 })"),
                        "bodies.ball.density", "must be > 0"));
}

TEST(ModelIoBodies, RigidFromShapeAndDensity) {
  spec::Model m;
  ASSERT_TRUE(
      valid(rigid(R"(, "density": 1000, "shape": { "type": "sphere", "radius": 0.1 })"), m));
  EXPECT_FALSE(m.bodies[0].mass);
  EXPECT_FALSE(m.bodies[0].inertia);
  EXPECT_EQ(m.bodies[0].density, 1000.0);
  EXPECT_EQ(m.bodies[0].shape.type, "sphere");
  EXPECT_EQ(m.bodies[0].shape.radius, 0.1);
}

TEST(ModelIoBodies, InertiaPrincipal) {
  spec::Model m;
  ASSERT_TRUE(valid(rigid(R"(, "mass": 1, "inertia": [1, 2, 3])"), m));
  EXPECT_EQ(*m.bodies[0].inertia, (std::array<double, 9>{1, 0, 0, 0, 2, 0, 0, 0, 3}));
  // The triangle inequality holds with equality for a flat disc (Iz = Ix + Iy).
  EXPECT_TRUE(valid(rigid(R"(, "mass": 1, "inertia": [1, 1, 2])")));
  EXPECT_TRUE(onlyIssue(rigid(R"(, "mass": 1, "inertia": [1, 1, 2.1])"), "bodies.ball.inertia",
                        "principal moments violate the triangle inequality"));
  EXPECT_TRUE(onlyIssue(rigid(R"(, "mass": 1, "inertia": [1, 0, 1])"), "bodies.ball.inertia",
                        "principal moments must be > 0"));
  EXPECT_TRUE(onlyIssue(rigid(R"(, "mass": 1, "inertia": [1, 1, 1, 1])"), "bodies.ball.inertia",
                        "must be an array of 3 or 9 numbers"));
  EXPECT_TRUE(onlyIssue(rigid(R"(, "mass": 1, "inertia": 1)"), "bodies.ball.inertia",
                        "must be an array of 3 or 9 numbers"));
}

TEST(ModelIoBodies, InertiaFullTensor) {
  spec::Model m;
  ASSERT_TRUE(valid(rigid(R"(, "mass": 1, "inertia": [2, -0.5, 0, -0.5, 2, 0, 0, 0, 3])"), m));
  EXPECT_EQ(*m.bodies[0].inertia, (std::array<double, 9>{2, -0.5, 0, -0.5, 2, 0, 0, 0, 3}));
  EXPECT_TRUE(onlyIssue(rigid(R"(, "mass": 1, "inertia": [2, -0.5, 0, -0.4, 2, 0, 0, 0, 3])"),
                        "bodies.ball.inertia", "must be symmetric"));
  EXPECT_TRUE(onlyIssue(rigid(R"(, "mass": 1, "inertia": [1, 2, 0, 2, 1, 0, 0, 0, 1])"),
                        "bodies.ball.inertia", "must be positive definite"));
  // Principal moments 1, 1, 3 seen in rotated axes (45 degrees about z): still violating.
  EXPECT_TRUE(onlyIssue(rigid(R"(, "mass": 1, "inertia": [1, 0, 0, 0, 2, 1, 0, 1, 2])"),
                        "bodies.ball.inertia",
                        "principal moments violate the triangle inequality"));
}

TEST(ModelIoBodies, Orientation) {
  EXPECT_TRUE(onlyIssue(rigidWithMass(R"(, "orientation": [0, 0, 0, 0])"),
                        "bodies.ball.orientation", "must be nonzero"));
  EXPECT_TRUE(onlyIssue(rigidWithMass(R"(, "orientation": [2, 0, 0, 0])"),
                        "bodies.ball.orientation", "must be a unit quaternion (norm 2)"));
  EXPECT_TRUE(onlyIssue(rigidWithMass(R"(, "orientation": [1, 0, 0])"), "bodies.ball.orientation",
                        "must be an array of 4 numbers"));
  // Within 1e-6 of unit: normalized.
  spec::Model m;
  ASSERT_TRUE(valid(rigidWithMass(R"(, "orientation": [0.7071068, 0, 0, 0.7071068])"), m));
  const auto& q = m.bodies[0].orientation;
  EXPECT_NEAR(std::hypot(q[0], q[3]), 1.0, 1e-15);
  EXPECT_DOUBLE_EQ(q[0], q[3]);
  // Default: identity.
  ASSERT_TRUE(valid(rigidWithMass(""), m));
  EXPECT_EQ(m.bodies[0].orientation, (spec::Quat{1, 0, 0, 0}));
}

TEST(ModelIoBodies, Shapes) {
  auto shaped = [](const std::string& shape) {
    return rigid(R"(, "density": 1000, "shape": )" + shape);
  };
  EXPECT_TRUE(onlyIssue(shaped(R"({ "type": "cone" })"), "bodies.ball.shape.type",
                        "must be one of sphere, box, cylinder"));
  EXPECT_TRUE(onlyIssue(shaped(R"({ "radius": 1 })"), "bodies.ball.shape.type", "is required"));
  EXPECT_TRUE(onlyIssue(shaped(R"({ "type": "sphere", "radius": 0 })"), "bodies.ball.shape.radius",
                        "must be > 0"));
  EXPECT_TRUE(
      onlyIssue(shaped(R"({ "type": "sphere" })"), "bodies.ball.shape.radius", "is required"));
  EXPECT_TRUE(onlyIssue(shaped(R"({ "type": "box", "size": [1, -1, 1] })"),
                        "bodies.ball.shape.size[1]", "must be > 0"));
  EXPECT_TRUE(onlyIssue(shaped(R"({ "type": "box", "size": [1, 1] })"), "bodies.ball.shape.size",
                        "must be an array of 3 numbers"));
  EXPECT_TRUE(onlyIssue(shaped(R"({ "type": "cylinder", "radius": 1 })"),
                        "bodies.ball.shape.length", "is required"));
  EXPECT_TRUE(onlyIssue(shaped(R"({ "type": "sphere", "radius": 1, "size": [1, 1, 1] })"),
                        "bodies.ball.shape.size", "not used by a sphere shape (only by box)"));
  EXPECT_TRUE(onlyIssue(shaped("3"), "bodies.ball.shape", "must be an object"));
}

// Beams.

TEST(ModelIoBodies, BeamGeometry) {
  EXPECT_TRUE(onlyIssue(beamGeometry(R"("from": [1, 0, 0], "to": [1, 0, 0])"), "bodies.beam.to",
                        "must differ from 'from'"));
  EXPECT_TRUE(onlyIssue(beamGeometry(R"("from": [0, 0, 0], "to": [1, 0, 0], "up": [-2, 0, 0])"),
                        "bodies.beam.up", "must not be parallel to to - from"));
  EXPECT_TRUE(onlyIssue(beamGeometry(R"("from": [0, 0, 0], "to": [0, 0, 1])"), "bodies.beam.up",
                        "the default up is [0, 0, 1]"));
  EXPECT_TRUE(onlyIssue(beamGeometry(R"("from": [0, 0, 0], "to": [1, 0, 0], "up": [0, 0, 0])"),
                        "bodies.beam.up", "must be nonzero"));
  EXPECT_TRUE(onlyIssue(beamGeometry(R"("from": [0, 0, 0])"), "bodies.beam.to", "is required"));
  EXPECT_TRUE(onlyIssue(beamGeometry(R"("to": [1, 0, 0])"), "bodies.beam.from", "is required"));
  // Nearly parallel but not quite: accepted.
  EXPECT_TRUE(valid(beamGeometry(R"("from": [0, 0, 0], "to": [1, 0, 0], "up": [1, 1e-6, 0])")));
}

TEST(ModelIoBodies, BeamRequiresSectionAndMaterialAndDefaultsToRigid) {
  EXPECT_TRUE(onlyIssue(withBodies(R"({ "name": "beam", "type": "beam", "from": [0, 0, 0],
      "to": [1, 0, 0], "section": { "shape": "circle", "diameter": 0.1 },
      "formulation": { "type": "rigid" } })"),
                        "bodies.beam.material", "is required"));
  EXPECT_TRUE(onlyIssue(withBodies(R"({ "name": "beam", "type": "beam", "from": [0, 0, 0],
      "to": [1, 0, 0], "material": { "density": 1, "youngs_modulus": 1 },
      "formulation": { "type": "rigid" } })"),
                        "bodies.beam.section", "is required"));
  spec::Model m;
  ASSERT_TRUE(valid(withBodies(R"({ "name": "beam", "type": "beam", "from": [0, 0, 0],
      "to": [1, 0, 0], "material": { "density": 1, "youngs_modulus": 1 },
      "section": { "shape": "circle", "diameter": 0.1 } })"), m));
  EXPECT_EQ(m.bodies[0].formulation.type, "rigid");
}

TEST(ModelIoBodies, Sections) {
  EXPECT_TRUE(onlyIssue(beamSection(R"({ "shape": "rectangle", "width": 0, "height": 0.01 })"),
                        "bodies.beam.section.width", "must be > 0"));
  EXPECT_TRUE(onlyIssue(beamSection(R"({ "shape": "rectangle", "width": 0.1 })"),
                        "bodies.beam.section.height", "is required"));
  EXPECT_TRUE(onlyIssue(beamSection(R"({ "shape": "circle" })"), "bodies.beam.section.diameter",
                        "is required"));
  EXPECT_TRUE(onlyIssue(beamSection(R"({ "shape": "circle", "diameter": -1 })"),
                        "bodies.beam.section.diameter", "must be > 0"));
  EXPECT_TRUE(onlyIssue(beamSection(R"({ "shape": "square", "width": 1 })"),
                        "bodies.beam.section.shape", "must be one of rectangle, circle, explicit"));
  EXPECT_TRUE(
      onlyIssue(beamSection(R"({ "width": 1 })"), "bodies.beam.section.shape", "is required"));
  EXPECT_TRUE(
      onlyIssue(beamSection(R"({ "shape": "rectangle", "width": 1, "height": 1, "diameter": 1 })"),
                "bodies.beam.section.diameter", "not used by a rectangle section"));
  // Explicit: recognized by "area" without "shape".
  EXPECT_TRUE(onlyIssue(beamSection(R"({ "area": 1e-4, "Iy": 1e-9, "Iz": 1e-9 })"),
                        "bodies.beam.section.J", "is required"));
  EXPECT_TRUE(onlyIssue(beamSection(R"({ "area": 1e-4, "Iy": 0, "Iz": 1e-9, "J": 1e-9 })"),
                        "bodies.beam.section.Iy", "must be > 0"));
  EXPECT_TRUE(
      onlyIssue(beamSection(R"({ "area": 1e-4, "Iy": 1e-9, "Iz": 1e-9, "J": 1e-9, "width": 1 })"),
                "bodies.beam.section.width", "not used by an explicit section"));
  spec::Model m;
  ASSERT_TRUE(valid(beamSection(R"({ "area": 1e-4, "Iy": 1e-9, "Iz": 2e-9, "J": 3e-9 })"), m));
  EXPECT_EQ(m.bodies[0].section.shape, "explicit");
  EXPECT_EQ(m.bodies[0].section.Iz, 2e-9);
}

TEST(ModelIoBodies, Materials) {
  EXPECT_TRUE(onlyIssue(beamMaterial(R"({ "density": 0, "youngs_modulus": 2e11 })"),
                        "bodies.beam.material.density", "must be > 0"));
  EXPECT_TRUE(onlyIssue(beamMaterial(R"({ "density": 7800 })"),
                        "bodies.beam.material.youngs_modulus", "is required"));
  EXPECT_TRUE(onlyIssue(beamMaterial(R"({ "density": 7800, "youngs_modulus": -1 })"),
                        "bodies.beam.material.youngs_modulus", "must be > 0"));
  EXPECT_TRUE(
      onlyIssue(beamMaterial(R"({ "density": 7800, "youngs_modulus": 1, "poisson_ratio": 0.5 })"),
                "bodies.beam.material.poisson_ratio", "must be in [0, 0.5)"));
  EXPECT_TRUE(
      onlyIssue(beamMaterial(R"({ "density": 7800, "youngs_modulus": 1, "poisson_ratio": -0.1 })"),
                "bodies.beam.material.poisson_ratio", "must be in [0, 0.5)"));
  EXPECT_TRUE(onlyIssue(beamMaterial(R"({ "density": 1, "youngs_modulus": 1,
                                          "damping": { "stiffness_proportional": -1 } })"),
                        "bodies.beam.material.damping.stiffness_proportional", "must be >= 0"));
  EXPECT_TRUE(onlyIssue(beamMaterial(R"({ "density": 1, "youngs_modulus": 1,
                                          "damping": { "mass_proportional": -1 } })"),
                        "bodies.beam.material.damping.mass_proportional", "must be >= 0"));
  EXPECT_TRUE(
      onlyIssue(beamMaterial(R"({ "density": 1, "youngs_modulus": 1, "damping": { "beta": 1 } })"),
                "bodies.beam.material.damping.beta", "unknown key"));
  EXPECT_TRUE(onlyIssue(beamMaterial(R"({ "density": 1, "youngs_modulus": 1, "colour": "grey" })"),
                        "bodies.beam.material.colour", "unknown key"));
  EXPECT_TRUE(valid(beamMaterial(R"({ "density": 1, "youngs_modulus": 1, "poisson_ratio": 0 })")));
}

TEST(ModelIoBodies, BeamFormulations) {
  const std::string f = "bodies.beam.formulation.";
  EXPECT_TRUE(onlyIssue(beamFormulation(R"({ "elements": 4 })"), f + "type", "is required"));
  EXPECT_TRUE(onlyIssue(beamFormulation(R"({ "type": "ancf-plate" })"), f + "type",
                        "must be one of rigid, modal, ancf-beam, ancf-cable"));
  EXPECT_TRUE(onlyIssue(beamFormulation(R"({ "type": "ancf-beam", "elements": 0 })"),
                        f + "elements", "must be >= 1"));
  EXPECT_TRUE(onlyIssue(beamFormulation(R"({ "type": "ancf-beam", "elements": 2.5 })"),
                        f + "elements", "must be an integer"));
  EXPECT_TRUE(onlyIssue(beamFormulation(R"({ "type": "ancf-beam", "elements": [2, 2] })"),
                        f + "elements", "must be an integer"));
  EXPECT_TRUE(onlyIssue(beamFormulation(R"({ "type": "ancf-beam", "elements": 1e10 })"),
                        f + "elements", "out of range"));
  EXPECT_TRUE(onlyIssue(beamFormulation(R"({ "type": "modal", "modes": -1 })"), f + "modes",
                        "must be >= 0"));
  EXPECT_TRUE(onlyIssue(beamFormulation(R"({ "type": "modal", "fe_elements": 0 })"),
                        f + "fe_elements", "must be >= 1"));
  EXPECT_TRUE(onlyIssue(beamFormulation(R"({ "type": "modal", "mode_set": "fixed" })"),
                        f + "mode_set", "must be one of free, craig-bampton"));
  EXPECT_TRUE(onlyIssue(beamFormulation(R"({ "type": "modal", "geometric_stiffening": "yes" })"),
                        f + "geometric_stiffening", "must be true or false"));
  EXPECT_TRUE(onlyIssue(beamFormulation(R"({ "type": "modal", "modes_file": 3 })"),
                        f + "modes_file", "must be a string"));
  EXPECT_TRUE(onlyIssue(beamFormulation(R"({ "type": "modal", "modes_file": "" })"),
                        f + "modes_file", "must not be empty"));
  EXPECT_TRUE(
      onlyIssue(beamFormulation(R"({ "type": "modal", "order": 2 })"), f + "order", "unknown key"));
  spec::Model m;
  ASSERT_TRUE(valid(beamFormulation(R"({ "type": "modal", "modes": 0 })"), m));
  EXPECT_EQ(m.bodies[0].formulation.modes, 0);
  EXPECT_EQ(m.bodies[0].formulation.fe_elements, 20);  // default
}

// Plates.

TEST(ModelIoBodies, PlateGeometry) {
  EXPECT_TRUE(
      onlyIssue(plate(R"("origin": [0, 0, 0], "u": [0, 0, 0], "v": [0, 1, 0], "thickness": 0.001)"),
                "bodies.sheet.u", "must be nonzero"));
  EXPECT_TRUE(
      onlyIssue(plate(R"("origin": [0, 0, 0], "u": [1, 0, 0], "v": [3, 0, 0], "thickness": 0.001)"),
                "bodies.sheet.v", "must not be parallel to u"));
  EXPECT_TRUE(
      onlyIssue(plate(R"("origin": [0, 0, 0], "u": [1, 0, 0], "v": [0, 1, 0], "thickness": 0)"),
                "bodies.sheet.thickness", "must be > 0"));
  EXPECT_TRUE(onlyIssue(plate(R"("origin": [0, 0, 0], "u": [1, 0, 0], "v": [0, 1, 0])"),
                        "bodies.sheet.thickness", "is required"));
  EXPECT_TRUE(onlyIssue(plate(R"("u": [1, 0, 0], "v": [0, 1, 0], "thickness": 1)"),
                        "bodies.sheet.origin", "is required"));
}

TEST(ModelIoBodies, PlateFormulations) {
  const std::string f = "bodies.sheet.formulation.";
  EXPECT_TRUE(onlyIssue(plate(kPlateGeometry, R"({ "type": "ancf-beam" })"), f + "type",
                        "must be one of rigid, modal, ancf-plate"));
  EXPECT_TRUE(onlyIssue(plate(kPlateGeometry, R"({ "type": "ancf-plate", "elements": 4 })"),
                        f + "elements", "must be an array of 2 integers"));
  EXPECT_TRUE(onlyIssue(plate(kPlateGeometry, R"({ "type": "ancf-plate", "elements": [0, 4] })"),
                        f + "elements[0]", "must be >= 1"));
  EXPECT_TRUE(onlyIssue(plate(kPlateGeometry, R"({ "type": "modal", "fe_elements": [8, 1.5] })"),
                        f + "fe_elements[1]", "must be an integer"));
  EXPECT_TRUE(
      onlyIssue(plate(kPlateGeometry, R"({ "type": "modal", "geometric_stiffening": true })"),
                f + "geometric_stiffening", "unknown key"));
  spec::Model m;
  ASSERT_TRUE(
      valid(plate(kPlateGeometry, R"({ "type": "modal", "modes": 7, "fe_elements": [6, 5] })"), m));
  EXPECT_EQ(m.bodies[0].formulation.modes, 7);
  EXPECT_EQ(m.bodies[0].formulation.fe_elements_uv, (std::array<int, 2>{6, 5}));
}

}  // namespace
}  // namespace flexmbd::io
