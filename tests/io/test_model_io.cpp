// core/io/model_io.cpp: whole models, the file as a whole, the solver section, --set overrides,
// readFile. Bodies and links have their own test files.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "io/model_io.h"
#include "io/model_io_test_util.h"

namespace flexmbd::io {
namespace {

using namespace flexmbd::io::testing;
using spec::BodyType;

// Every body type, joint type, force type and sensor type, and every solver key.
const char* kFullModel = R"json({
  "name": "everything",
  "description": "one of each",
  "gravity": [0, -9.8, 0],
  "bodies": [
    { "name": "ball", "type": "rigid", "mass": 0.02, "inertia": [1.58e-6, 1.58e-6, 1.58e-6],
      "position": [0.402, 0, 0], "orientation": [0, 1, 0, 0],
      "velocity": [1, 2, 3], "angular_velocity": [4, 5, 6],
      "shape": { "type": "sphere", "radius": 0.014 } },
    { "name": "brick", "type": "rigid", "shape": { "type": "box", "size": [0.1, 0.2, 0.3] },
      "density": 2000 },
    { "name": "can", "type": "rigid", "density": 1000,
      "shape": { "type": "cylinder", "radius": 0.05, "length": 0.2 } },
    { "name": "beam", "type": "beam", "from": [0, 0, 0], "to": [2, 0, 0], "up": [0, 1, 0],
      "section": { "shape": "rectangle", "width": 0.1, "height": 0.01 },
      "material": { "density": 7700, "youngs_modulus": 207e9, "poisson_ratio": 0.3,
                    "damping": { "stiffness_proportional": 1e-4, "mass_proportional": 0.5 } },
      "formulation": { "type": "ancf-beam", "elements": 8 },
      "velocity": [0, 0, 1], "angular_velocity": [0, 0, 2] },
    { "name": "rod", "type": "beam", "from": [0, 1, 0], "to": [0, 1, 1], "up": [1, 0, 0],
      "section": { "shape": "circle", "diameter": 0.02 },
      "material": { "density": 2700, "youngs_modulus": 70e9 },
      "formulation": { "type": "modal", "modes": 6, "fe_elements": 30, "mode_set": "craig-bampton",
                       "geometric_stiffening": true, "modes_file": "rod.modes" } },
    { "name": "cable", "type": "beam", "from": [0, 2, 0], "to": [3, 2, 0],
      "section": { "area": 1e-4, "Iy": 2e-9, "Iz": 3e-9, "J": 4e-9 },
      "material": { "density": 7800, "youngs_modulus": 2e11 },
      "formulation": { "type": "ancf-cable", "elements": 16 } },
    { "name": "stick", "type": "beam", "from": [0, 3, 0], "to": [1, 3, 0],
      "section": { "shape": "circle", "diameter": 0.01 },
      "material": { "density": 7800, "youngs_modulus": 2e11 },
      "formulation": { "type": "rigid" } },
    { "name": "sheet", "type": "plate", "origin": [0, 0, 1], "u": [0.3, 0, 0], "v": [0, 0.3, 0],
      "thickness": 0.001, "material": { "density": 7800, "youngs_modulus": 2e11, "poisson_ratio": 0.3 },
      "formulation": { "type": "ancf-plate", "elements": [4, 3] },
      "velocity": [0, 0, -1], "angular_velocity": [1, 0, 0] },
    { "name": "panel", "type": "plate", "origin": [0, 0, 2], "u": [0.5, 0, 0], "v": [0, 0.4, 0],
      "thickness": 0.002, "material": { "density": 2700, "youngs_modulus": 7e10 },
      "formulation": { "type": "modal", "modes": 5, "fe_elements": [10, 8], "mode_set": "free" } }
  ],
  "joints": [
    { "name": "left", "type": "spherical", "a": { "body": "beam", "s": 0 }, "b": { "body": "ground" } },
    { "name": "hinge", "type": "revolute", "a": { "body": "ball", "point": [0, 0, 0.01] },
      "b": { "body": "ground", "point": [0.402, 0, 0.01] }, "axis": [0, 1, 0] },
    { "name": "slide", "type": "prismatic", "a": { "body": "brick" }, "b": { "body": "ground" },
      "axis": [1, 0, 0] },
    { "name": "tube", "type": "cylindrical", "a": { "body": "can" }, "b": { "body": "rod", "s": 1 } },
    { "name": "weld", "type": "fixed", "a": { "body": "sheet", "uv": [0, 0.5] }, "b": { "body": "ground" } },
    { "name": "drive", "type": "motion", "a": { "body": "brick" }, "b": { "body": "ground" },
      "dof": "x", "value": "0.1*sin(2*pi*t)" },
    { "name": "lift", "type": "motion", "a": { "body": "panel", "uv": [1, 1] }, "b": { "body": "ground" },
      "dof": "rz", "value": 0.25 }
  ],
  "forces": [
    { "name": "excite", "type": "point_force", "at": { "body": "beam", "s": 0.5 },
      "direction": [0, 0, 1], "value": "100*sin(20*t)" },
    { "name": "spin", "type": "torque", "at": { "body": "ball" }, "axis": [0, 0, 1], "value": 2 },
    { "name": "spring", "type": "spring_damper", "a": { "body": "ball" }, "b": { "body": "ground", "point": [0, 0, 1] },
      "stiffness": 100, "damping": 0.5, "free_length": 0.3 }
  ],
  "sensors": [
    { "name": "mid", "type": "position", "at": { "body": "beam", "s": 0.5 } },
    { "name": "vz", "type": "velocity", "at": { "body": "sheet", "uv": [0.5, 0.5] }, "component": "z" },
    { "name": "q", "type": "orientation", "body": "ball", "component": "w" },
    { "name": "modes", "type": "modal_coordinates", "body": "rod" },
    { "name": "force", "type": "reaction", "joint": "left", "component": "x" },
    { "name": "e", "type": "energy", "component": "strain" },
    { "name": "c", "type": "constraint_violation", "component": "velocity" }
  ],
  "solver": { "analysis": "dynamic", "t_end": 2.5, "integrator": "abm-pece", "step": 1e-4,
              "rtol": 1e-6, "atol": 1e-9, "output_step": 1e-3, "load_steps": 20,
              "alpha": -0.2, "max_iterations": 30, "tolerance": 1e-10, "linear_solver": "umfpack",
              "max_constraint_violation": 0.05 }
})json";

const spec::Body& bodyNamed(const spec::Model& m, const std::string& name) {
  for (const auto& b : m.bodies) {
    if (b.name == name) return b;
  }
  throw std::out_of_range("no body " + name);
}

TEST(ModelIo, FullModelTopLevelAndSolver) {
  spec::Model m;
  ASSERT_TRUE(valid(kFullModel, m));
  EXPECT_EQ(m.name, "everything");
  EXPECT_EQ(m.description, "one of each");
  EXPECT_EQ(m.gravity, (spec::Vec3{0, -9.8, 0}));
  EXPECT_EQ(m.bodies.size(), 9u);
  EXPECT_EQ(m.joints.size(), 7u);
  EXPECT_EQ(m.forces.size(), 3u);
  EXPECT_EQ(m.sensors.size(), 7u);
  const spec::Solver& s = m.solver;
  EXPECT_EQ(s.analysis, "dynamic");
  EXPECT_EQ(s.t_end, 2.5);
  EXPECT_EQ(s.integrator, "abm-pece");
  EXPECT_EQ(s.step, 1e-4);
  EXPECT_EQ(s.rtol, 1e-6);
  EXPECT_EQ(s.atol, 1e-9);
  EXPECT_EQ(s.output_step, 1e-3);
  EXPECT_EQ(s.load_steps, 20);
  EXPECT_EQ(s.alpha, -0.2);
  EXPECT_EQ(s.max_iterations, 30);
  EXPECT_EQ(s.tolerance, 1e-10);
  EXPECT_EQ(s.linear_solver, "umfpack");
  EXPECT_EQ(s.max_constraint_violation, 0.05);
}

TEST(ModelIo, FullModelRigidBodies) {
  spec::Model m;
  ASSERT_TRUE(valid(kFullModel, m));
  const spec::Body& ball = bodyNamed(m, "ball");
  EXPECT_EQ(ball.path, "bodies.ball");
  EXPECT_EQ(ball.type, BodyType::Rigid);
  EXPECT_EQ(ball.mass, 0.02);
  ASSERT_TRUE(ball.inertia);
  EXPECT_EQ(*ball.inertia, (std::array<double, 9>{1.58e-6, 0, 0, 0, 1.58e-6, 0, 0, 0, 1.58e-6}));
  EXPECT_EQ(ball.position, (spec::Vec3{0.402, 0, 0}));
  EXPECT_EQ(ball.orientation, (spec::Quat{0, 1, 0, 0}));
  EXPECT_EQ(ball.velocity, (spec::Vec3{1, 2, 3}));
  EXPECT_EQ(ball.angular_velocity, (spec::Vec3{4, 5, 6}));
  EXPECT_EQ(ball.shape.type, "sphere");
  EXPECT_EQ(ball.shape.radius, 0.014);
  EXPECT_FALSE(ball.density);

  const spec::Body& brick = bodyNamed(m, "brick");
  EXPECT_FALSE(brick.mass);
  EXPECT_FALSE(brick.inertia);
  EXPECT_EQ(brick.density, 2000.0);
  EXPECT_EQ(brick.shape.type, "box");
  EXPECT_EQ(brick.shape.size, (spec::Vec3{0.1, 0.2, 0.3}));

  const spec::Body& can = bodyNamed(m, "can");
  EXPECT_EQ(can.shape.type, "cylinder");
  EXPECT_EQ(can.shape.radius, 0.05);
  EXPECT_EQ(can.shape.length, 0.2);
  EXPECT_EQ(can.density, 1000.0);
}

TEST(ModelIo, FullModelBeamsAndPlates) {
  spec::Model m;
  ASSERT_TRUE(valid(kFullModel, m));
  const spec::Body& beam = bodyNamed(m, "beam");
  EXPECT_EQ(beam.type, BodyType::Beam);
  EXPECT_EQ(beam.to, (spec::Vec3{2, 0, 0}));
  EXPECT_EQ(beam.up, (spec::Vec3{0, 1, 0}));
  EXPECT_EQ(beam.section.shape, "rectangle");
  EXPECT_EQ(beam.section.width, 0.1);
  EXPECT_EQ(beam.section.height, 0.01);
  EXPECT_EQ(beam.material.density, 7700);
  EXPECT_EQ(beam.material.youngs_modulus, 207e9);
  EXPECT_EQ(beam.material.damping.stiffness_proportional, 1e-4);
  EXPECT_EQ(beam.material.damping.mass_proportional, 0.5);
  EXPECT_EQ(beam.formulation.type, "ancf-beam");
  EXPECT_EQ(beam.formulation.elements, 8);
  EXPECT_EQ(beam.velocity, (spec::Vec3{0, 0, 1}));
  EXPECT_EQ(beam.angular_velocity, (spec::Vec3{0, 0, 2}));

  const spec::Body& rod = bodyNamed(m, "rod");
  EXPECT_EQ(rod.section.shape, "circle");
  EXPECT_EQ(rod.section.diameter, 0.02);
  EXPECT_EQ(rod.material.poisson_ratio, 0.3);  // default
  EXPECT_EQ(rod.formulation.type, "modal");
  EXPECT_EQ(rod.formulation.modes, 6);
  EXPECT_EQ(rod.formulation.fe_elements, 30);
  EXPECT_EQ(rod.formulation.mode_set, "craig-bampton");
  EXPECT_TRUE(rod.formulation.geometric_stiffening);
  EXPECT_EQ(rod.formulation.modes_file, "rod.modes");

  const spec::Body& cable = bodyNamed(m, "cable");
  EXPECT_EQ(cable.section.shape, "explicit");
  EXPECT_EQ(cable.section.area, 1e-4);
  EXPECT_EQ(cable.section.Iy, 2e-9);
  EXPECT_EQ(cable.section.Iz, 3e-9);
  EXPECT_EQ(cable.section.J, 4e-9);
  EXPECT_EQ(cable.formulation.type, "ancf-cable");
  EXPECT_EQ(cable.formulation.elements, 16);
  EXPECT_EQ(bodyNamed(m, "stick").formulation.type, "rigid");

  const spec::Body& sheet = bodyNamed(m, "sheet");
  EXPECT_EQ(sheet.type, BodyType::Plate);
  EXPECT_EQ(sheet.origin, (spec::Vec3{0, 0, 1}));
  EXPECT_EQ(sheet.u, (spec::Vec3{0.3, 0, 0}));
  EXPECT_EQ(sheet.v, (spec::Vec3{0, 0.3, 0}));
  EXPECT_EQ(sheet.thickness, 0.001);
  EXPECT_EQ(sheet.formulation.type, "ancf-plate");
  EXPECT_EQ(sheet.formulation.elements_uv, (std::array<int, 2>{4, 3}));
  EXPECT_EQ(sheet.velocity, (spec::Vec3{0, 0, -1}));
  EXPECT_EQ(sheet.angular_velocity, (spec::Vec3{1, 0, 0}));

  const spec::Body& panel = bodyNamed(m, "panel");
  EXPECT_EQ(panel.formulation.type, "modal");
  EXPECT_EQ(panel.formulation.modes, 5);
  EXPECT_EQ(panel.formulation.fe_elements_uv, (std::array<int, 2>{10, 8}));
  EXPECT_EQ(panel.formulation.mode_set, "free");
}

TEST(ModelIo, FullModelJoints) {
  using spec::JointType;
  spec::Model m;
  ASSERT_TRUE(valid(kFullModel, m));
  const auto& j = m.joints;
  EXPECT_EQ(j[0].path, "joints.left");
  EXPECT_EQ(j[0].name, "left");
  EXPECT_EQ(j[0].type, JointType::Spherical);
  EXPECT_EQ(j[0].a.path, "joints.left.a");
  EXPECT_EQ(j[0].a.body, "beam");
  EXPECT_EQ(j[0].a.s, 0.0);
  EXPECT_EQ(j[0].b.path, "joints.left.b");
  EXPECT_EQ(j[0].b.body, "ground");
  EXPECT_FALSE(j[0].b.point);  // ground without point: core decides
  EXPECT_EQ(j[1].type, JointType::Revolute);
  EXPECT_EQ(j[1].axis, (spec::Vec3{0, 1, 0}));
  EXPECT_EQ(j[1].a.point, (spec::Vec3{0, 0, 0.01}));
  EXPECT_EQ(j[1].b.point, (spec::Vec3{0.402, 0, 0.01}));
  EXPECT_EQ(j[2].type, JointType::Prismatic);
  EXPECT_EQ(j[2].axis, (spec::Vec3{1, 0, 0}));
  EXPECT_FALSE(j[2].a.point);  // rigid without point: the CM
  EXPECT_EQ(j[3].type, JointType::Cylindrical);
  EXPECT_EQ(j[3].axis, (spec::Vec3{0, 0, 1}));  // default
  EXPECT_EQ(j[3].b.s, 1.0);
  EXPECT_EQ(j[4].type, JointType::Fixed);
  ASSERT_TRUE(j[4].a.uv);
  EXPECT_EQ(*j[4].a.uv, (std::array<double, 2>{0, 0.5}));
  EXPECT_EQ(j[5].type, JointType::Motion);
  EXPECT_EQ(j[5].dof, "x");
  EXPECT_EQ(j[5].value.text, "0.1*sin(2*pi*t)");
  EXPECT_EQ(j[6].dof, "rz");
  EXPECT_EQ(j[6].value.text, "0.25");
}

TEST(ModelIo, FullModelForcesAndSensors) {
  using spec::ForceType;
  using spec::SensorType;
  spec::Model m;
  ASSERT_TRUE(valid(kFullModel, m));
  const auto& f = m.forces;
  EXPECT_EQ(f[0].path, "forces.excite");
  EXPECT_EQ(f[0].type, ForceType::PointForce);
  EXPECT_EQ(f[0].at.path, "forces.excite.at");
  EXPECT_EQ(f[0].at.s, 0.5);
  EXPECT_EQ(f[0].direction, (spec::Vec3{0, 0, 1}));
  EXPECT_EQ(f[0].value.text, "100*sin(20*t)");
  EXPECT_EQ(f[1].type, ForceType::Torque);
  EXPECT_EQ(f[1].at.body, "ball");
  EXPECT_EQ(f[1].value.text, "2");
  EXPECT_EQ(f[2].type, ForceType::SpringDamper);
  EXPECT_EQ(f[2].a.path, "forces.spring.a");
  EXPECT_EQ(f[2].b.point, (spec::Vec3{0, 0, 1}));
  EXPECT_EQ(f[2].stiffness, 100);
  EXPECT_EQ(f[2].damping, 0.5);
  EXPECT_EQ(f[2].free_length, 0.3);

  const auto& s = m.sensors;
  EXPECT_EQ(s[0].path, "sensors.mid");
  EXPECT_EQ(s[0].type, SensorType::Position);
  EXPECT_EQ(s[0].at.path, "sensors.mid.at");
  EXPECT_EQ(s[0].component, "");
  EXPECT_EQ(s[1].type, SensorType::Velocity);
  EXPECT_EQ(s[1].component, "z");
  EXPECT_EQ(s[2].type, SensorType::Orientation);
  EXPECT_EQ(s[2].body, "ball");
  EXPECT_EQ(s[2].component, "w");
  EXPECT_EQ(s[3].type, SensorType::ModalCoordinates);
  EXPECT_EQ(s[3].body, "rod");
  EXPECT_EQ(s[4].type, SensorType::Reaction);
  EXPECT_EQ(s[4].joint, "left");
  EXPECT_EQ(s[4].component, "fx");  // "x" normalized
  EXPECT_EQ(s[5].type, SensorType::Energy);
  EXPECT_EQ(s[5].component, "strain");
  EXPECT_EQ(s[6].type, SensorType::ConstraintViolation);
  EXPECT_EQ(s[6].component, "velocity");
}

TEST(ModelIo, EmptyObjectIsAValidModelWithDefaults) {
  spec::Model m;
  ASSERT_TRUE(valid("{}", m));
  EXPECT_EQ(m.gravity, (spec::Vec3{0, 0, -9.81}));
  EXPECT_TRUE(m.bodies.empty());
  EXPECT_EQ(m.solver.integrator, "generalized-alpha");
  EXPECT_FALSE(m.solver.output_step);
  EXPECT_FALSE(m.solver.rtol);
}

TEST(ModelIo, ParseResetsTheOutput) {
  spec::Model m;
  ASSERT_TRUE(valid(kFullModel, m));
  ASSERT_TRUE(valid(R"({ "name": "second" })", m));
  EXPECT_TRUE(m.bodies.empty());
  EXPECT_EQ(m.name, "second");
}

// The file as a whole.

TEST(ModelIo, EmptyFile) {
  EXPECT_TRUE(onlyIssue("", "", "empty model file"));
  EXPECT_TRUE(onlyIssue("  \n\t \r\n", "", "empty model file"));
}

TEST(ModelIo, MalformedJsonGivesLineAndColumn) {
  const char* text = "{\n  \"name\": \"x\",\n  \"bodies\": [1, 2,\n  }\n";
  EXPECT_TRUE(onlyIssue(text, "", "line 4, column 3"));
  EXPECT_TRUE(onlyIssue("{\"a\": 1,}", "", "line 1, column 9"));
}

TEST(ModelIo, TopLevelMustBeAnObject) {
  EXPECT_TRUE(onlyIssue("[1, 2]", "", "must be a JSON object"));
  EXPECT_TRUE(onlyIssue("3", "", "must be a JSON object"));
}

TEST(ModelIo, UnknownTopLevelKey) {
  EXPECT_TRUE(onlyIssue(R"({ "name": "x", "colour": "red" })", "colour", "unknown key"));
}

TEST(ModelIo, TopLevelTypes) {
  EXPECT_TRUE(onlyIssue(R"({ "name": 3 })", "name", "must be a string"));
  EXPECT_TRUE(onlyIssue(R"({ "description": [] })", "description", "must be a string"));
  EXPECT_TRUE(onlyIssue(R"({ "gravity": "down" })", "gravity", "must be an array of 3 numbers"));
  EXPECT_TRUE(onlyIssue(R"({ "gravity": [0, 0] })", "gravity", "must be an array of 3 numbers"));
  EXPECT_TRUE(
      onlyIssue(R"({ "gravity": [0, "0", 1] })", "gravity", "must be an array of 3 numbers"));
  EXPECT_TRUE(onlyIssue(R"({ "bodies": {} })", "bodies", "must be an array"));
  EXPECT_TRUE(onlyIssue(R"({ "joints": 1 })", "joints", "must be an array"));
  EXPECT_TRUE(onlyIssue(R"({ "bodies": [3] })", "bodies[0]", "must be an object"));
  EXPECT_TRUE(onlyIssue(R"({ "solver": [] })", "solver", "must be an object"));
}

TEST(ModelIo, DeepNestingAndLongExpressionsAreRefusedBeforeTheyAreBuilt) {
  // 64 levels are accepted (a model needs fewer than ten); 65 are refused, at the byte where
  // the 65th opens, before the parser builds them. Brackets inside strings do not count.
  const auto nested = [](int levels) {
    return "{\"description\": \"[[[[{{{{\", \"x\": " + std::string(levels - 1, '[') +
           std::string(levels - 1, ']') + "}";
  };
  EXPECT_TRUE(onlyIssue(nested(64), "x", "unknown key"));
  EXPECT_TRUE(onlyIssue(nested(65), "", "nested deeper than 64"));
  EXPECT_TRUE(onlyIssue(std::string(100000, '[') + std::string(100000, ']'), "",
                        "nested deeper than 64 objects and arrays (at byte 64)"));
  // An expression of t: 1000 characters are accepted, 1001 are not (muParser never sees it).
  const auto force = [](const std::string& value) {
    return R"({"bodies": [{"name": "b", "type": "rigid", "mass": 1, "inertia": [1, 1, 1]}],
      "forces": [{"name": "f", "type": "point_force", "at": {"body": "b"}, "direction": [0, 0, 1], "value": ")" +
           value + R"("}]})";
  };
  const std::string ok = std::string(996, ' ') + "2*t";
  EXPECT_TRUE(parse(force(" " + ok)).empty()) << listIssues(parse(force(" " + ok)));
  EXPECT_TRUE(onlyIssue(force("  " + ok), "forces.f.value", "at most 1000"));
}

TEST(ModelIo, NonFiniteNumbers) {
  EXPECT_TRUE(onlyIssue(R"({ "gravity": [0, 0, -1e999] })", "gravity[2]", "must be finite"));
  EXPECT_TRUE(onlyIssue(R"({ "solver": { "step": 1e999 } })", "solver.step", "must be finite"));
  EXPECT_TRUE(
      onlyIssue(R"({ "solver": { "load_steps": 1e999 } })", "solver.load_steps", "must be finite"));
  // Every overflow is reported, and syntax errors after one are still located.
  const Issues issues = parse(R"({ "gravity": [1e999, 0, 0], "solver": { "t_end": 2e400 } })");
  EXPECT_EQ(issues.size(), 2u) << listIssues(issues);
  EXPECT_TRUE(hasIssue(issues, "gravity[0]", "must be finite"));
  EXPECT_TRUE(hasIssue(issues, "solver.t_end", "must be finite"));
  EXPECT_TRUE(onlyIssue("{ \"gravity\": [1e999, 0, 0],\n  \"x\": }", "", "line 2, column 8"));
}

TEST(ModelIo, DuplicateKeys) {
  EXPECT_TRUE(onlyIssue(R"({ "name": "a", "name": "b" })", "name", "duplicate key"));
  const char* text = R"({ "bodies": [ { "name": "ball", "type": "rigid", "mass": 1, "mass": 2,
                                       "inertia": [1, 1, 1] } ] })";
  EXPECT_TRUE(onlyIssue(text, "bodies.ball.mass", "duplicate key"));
}

TEST(ModelIo, SeveralErrorsAllReported) {
  const char* text = R"({
    "colour": 1,
    "gravity": [0, 0, "down"],
    "bodies": [
      { "name": "ball", "type": "rigid", "mass": -1, "inertia": [1, 1, 1], "spin": 3 },
      { "name": "beam", "type": "beam", "from": [0, 0, 0], "to": [1, 0, 0],
        "section": { "shape": "rectangle", "width": 0.1, "height": 0 },
        "material": { "density": 0, "youngs_modulus": 2e11 },
        "formulation": { "type": "ancf-beam", "elements": 0 } },
      { "type": "rigid", "mass": 1 }
    ],
    "joints": [ { "name": "j", "type": "spherical", "a": { "body": "beam", "s": 1.5 },
                  "b": { "body": "nowhere" } } ],
    "solver": { "step": 0, "integrator": "euler" }
  })";
  const Issues issues = parse(text);
  EXPECT_EQ(issues.size(), 13u) << listIssues(issues);
  EXPECT_TRUE(hasIssue(issues, "colour", "unknown key"));
  EXPECT_TRUE(hasIssue(issues, "gravity", "array of 3 numbers"));
  EXPECT_TRUE(hasIssue(issues, "bodies.ball.mass", "must be > 0"));
  EXPECT_TRUE(hasIssue(issues, "bodies.ball.spin", "unknown key"));
  EXPECT_TRUE(hasIssue(issues, "bodies.beam.section.height", "must be > 0"));
  EXPECT_TRUE(hasIssue(issues, "bodies.beam.material.density", "must be > 0"));
  EXPECT_TRUE(hasIssue(issues, "bodies.beam.formulation.elements", "must be >= 1"));
  EXPECT_TRUE(hasIssue(issues, "bodies[2].name", "is required"));
  EXPECT_TRUE(hasIssue(issues, "bodies[2]", "needs mass and inertia, or shape and density"));
  EXPECT_TRUE(hasIssue(issues, "joints.j.a.s", "must be in [0, 1]"));
  EXPECT_TRUE(hasIssue(issues, "joints.j.b.body", "names no body: 'nowhere'"));
  EXPECT_TRUE(hasIssue(issues, "solver.step", "must be > 0"));
  EXPECT_TRUE(hasIssue(issues, "solver.integrator", "abm-pece, hht, rk45, generalized-alpha"));
}

// Solver.

TEST(ModelIo, SolverRules) {
  auto solver = [](const std::string& keys) { return "{ \"solver\": { " + keys + " } }"; };
  EXPECT_TRUE(
      onlyIssue(solver(R"("analysis": "transient")"), "solver.analysis", "one of dynamic, static"));
  EXPECT_TRUE(onlyIssue(solver(R"("t_end": 0)"), "solver.t_end", "must be > 0"));
  EXPECT_TRUE(onlyIssue(solver(R"("integrator": "euler")"), "solver.integrator",
                        "one of abm-pece, hht, rk45, generalized-alpha"));
  EXPECT_TRUE(onlyIssue(solver(R"("integrator": 3)"), "solver.integrator", "must be a string"));
  EXPECT_TRUE(onlyIssue(solver(R"("step": -1e-3)"), "solver.step", "must be > 0"));
  EXPECT_TRUE(onlyIssue(solver(R"("step": "small")"), "solver.step", "must be a number"));
  EXPECT_TRUE(onlyIssue(solver(R"("rtol": 0)"), "solver.rtol", "must be > 0"));
  EXPECT_TRUE(onlyIssue(solver(R"("atol": 0)"), "solver.atol", "must be > 0"));
  EXPECT_TRUE(onlyIssue(solver(R"("output_step": 0)"), "solver.output_step", "must be > 0"));
  EXPECT_TRUE(onlyIssue(solver(R"("load_steps": 0)"), "solver.load_steps", "must be >= 1"));
  EXPECT_TRUE(onlyIssue(solver(R"("load_steps": 2.5)"), "solver.load_steps", "must be an integer"));
  EXPECT_TRUE(onlyIssue(solver(R"("alpha": -0.5)"), "solver.alpha", "in [-1/3, 0]"));
  EXPECT_TRUE(onlyIssue(solver(R"("alpha": 0.1)"), "solver.alpha", "in [-1/3, 0]"));
  EXPECT_TRUE(onlyIssue(solver(R"("max_iterations": 0)"), "solver.max_iterations", "must be >= 1"));
  EXPECT_TRUE(onlyIssue(solver(R"("tolerance": 0)"), "solver.tolerance", "must be > 0"));
  EXPECT_TRUE(
      onlyIssue(solver(R"("linear_solver": "lu")"), "solver.linear_solver", "one of auto, klu, umfpack"));
  EXPECT_TRUE(onlyIssue(solver(R"("max_constraint_violation": 0)"),
                        "solver.max_constraint_violation", "must be > 0"));
  EXPECT_TRUE(onlyIssue(solver(R"("colour": 0)"), "solver.colour", "unknown key"));
}

TEST(ModelIo, SolverAcceptsEveryIntegratorNameAndBounds) {
  for (const char* name : {"abm-pece", "hht", "rk45", "generalized-alpha"}) {
    spec::Model m;
    ASSERT_TRUE(valid(std::string(R"({ "solver": { "integrator": ")") + name + "\" } }", m));
    EXPECT_EQ(m.solver.integrator, name);
  }
  spec::Model m;
  ASSERT_TRUE(valid(R"({ "solver": { "alpha": -0.3333333333333333, "analysis": "static",
                                      "load_steps": 4.0 } })",
                    m));
  EXPECT_EQ(m.solver.alpha, -1.0 / 3.0);
  EXPECT_EQ(m.solver.analysis, "static");
  EXPECT_EQ(m.solver.load_steps, 4);
  EXPECT_TRUE(valid(R"({ "solver": { "alpha": 0 } })"));
}

// --set overrides.

const char* kOverrideModel = R"({
  "bodies": [
    { "name": "ball", "type": "rigid", "mass": 0.02, "inertia": [1, 1, 1] },
    { "name": "beam", "type": "beam", "from": [0, 0, 0], "to": [2, 0, 0],
      "section": { "shape": "rectangle", "width": 0.1, "height": 0.01 },
      "material": { "density": 7700, "youngs_modulus": 207e9 },
      "formulation": { "type": "ancf-beam", "elements": 4 } }
  ],
  "joints": [ { "name": "left", "type": "spherical", "a": { "body": "beam", "s": 0 },
                "b": { "body": "ground" } } ],
  "solver": { "step": 1e-3 }
})";

// Applies `sets` to kOverrideModel and parses the result, which must be valid.
spec::Model overridden(const std::vector<std::pair<std::string, std::string>>& sets) {
  std::string text = kOverrideModel;
  const Issues issues = applyOverrides(text, sets);
  EXPECT_TRUE(issues.empty()) << listIssues(issues);
  spec::Model m;
  EXPECT_TRUE(valid(text, m));
  return m;
}

TEST(ModelIoOverrides, ByNameAndNested) {
  const spec::Model m = overridden({{"bodies.beam.formulation.elements", "8"},
                                    {"bodies.beam.material.youngs_modulus", "2e11"},
                                    {"solver.step", "1e-4"},
                                    {"bodies.ball.mass", "0.5"}});
  EXPECT_EQ(m.bodies[1].formulation.elements, 8);
  EXPECT_EQ(m.bodies[1].material.youngs_modulus, 2e11);
  EXPECT_EQ(m.solver.step, 1e-4);
  EXPECT_EQ(m.bodies[0].mass, 0.5);
}

TEST(ModelIoOverrides, NumericIndex) {
  const spec::Model m = overridden({{"bodies.0.mass", "3"}, {"joints.0.a.s", "0.25"}});
  EXPECT_EQ(m.bodies[0].mass, 3.0);
  EXPECT_EQ(m.joints[0].a.s, 0.25);
  std::string text = R"({ "gravity": [0, 0, -9.81] })";
  ASSERT_TRUE(applyOverrides(text, {{"gravity.2", "-1.62"}}).empty());
  spec::Model moon;
  ASSERT_TRUE(valid(text, moon));
  EXPECT_EQ(moon.gravity, (spec::Vec3{0, 0, -1.62}));
}

TEST(ModelIoOverrides, JsonArrayAndObjectValues) {
  const spec::Model m = overridden({{"bodies.ball.velocity", "[0,0,0.01]"},
                                    {"bodies.beam.material.damping", R"({"mass_proportional": 2})"},
                                    {"gravity", "[0, 0, 0]"}});
  EXPECT_EQ(m.bodies[0].velocity, (spec::Vec3{0, 0, 0.01}));
  EXPECT_EQ(m.bodies[1].material.damping.mass_proportional, 2.0);
  EXPECT_EQ(m.gravity, (spec::Vec3{0, 0, 0}));
}

TEST(ModelIoOverrides, StringValues) {
  // Not JSON: taken as a string. Quoted JSON strings work too.
  const spec::Model m = overridden({{"solver.integrator", "rk45"},
                                    {"bodies.beam.formulation.type", "\"modal\""},
                                    {"joints.left.b.body", "ball"}});
  EXPECT_EQ(m.solver.integrator, "rk45");
  EXPECT_EQ(m.bodies[1].formulation.type, "modal");
  EXPECT_EQ(m.joints[0].b.body, "ball");
}

TEST(ModelIoOverrides, NewKeyOfAnExistingObject) {
  const spec::Model m =
      overridden({{"solver.output_step", "0.01"}, {"bodies.ball.position", "[1, 2, 3]"}});
  EXPECT_EQ(m.solver.output_step, 0.01);
  EXPECT_EQ(m.bodies[0].position, (spec::Vec3{1, 2, 3}));
  // An unknown new key is applied, then reported by validation.
  std::string text = kOverrideModel;
  ASSERT_TRUE(applyOverrides(text, {{"bodies.ball.colour", "red"}}).empty());
  EXPECT_TRUE(onlyIssue(text, "bodies.ball.colour", "unknown key"));
}

TEST(ModelIoOverrides, MissingSolverObjectIsCreated) {
  std::string text = R"({ "name": "x" })";
  ASSERT_TRUE(applyOverrides(text, {{"solver.t_end", "5"}}).empty());
  spec::Model m;
  ASSERT_TRUE(valid(text, m));
  EXPECT_EQ(m.solver.t_end, 5.0);
}

TEST(ModelIoOverrides, PathNamingNothing) {
  std::string text = kOverrideModel;
  const Issues issues = applyOverrides(text, {{"bodies.bem.mass", "1"},
                                              {"bodies.ball.mass", "2"},
                                              {"joints.right.a.s", "0.5"},
                                              {"solver.step.value", "1"},
                                              {"bodies.7.mass", "1"},
                                              {"colour.red", "1"},
                                              {"solver..step", "1"}});
  EXPECT_EQ(issues.size(), 6u) << listIssues(issues);
  EXPECT_TRUE(hasIssue(issues, "bodies.bem.mass", "names nothing in the model"));
  EXPECT_TRUE(hasIssue(issues, "joints.right.a.s", "names nothing in the model"));
  EXPECT_TRUE(hasIssue(issues, "solver.step.value", "names nothing in the model"));
  EXPECT_TRUE(hasIssue(issues, "bodies.7.mass", "names nothing in the model"));
  EXPECT_TRUE(hasIssue(issues, "colour.red", "names nothing in the model"));
  EXPECT_TRUE(hasIssue(issues, "solver..step", "names nothing in the model"));
  EXPECT_EQ(text, kOverrideModel);  // untouched on failure
}

TEST(ModelIoOverrides, InvalidModelTextIsReported) {
  std::string text = "{ \"bodies\": [ }";
  const Issues issues = applyOverrides(text, {{"solver.step", "1"}});
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_TRUE(hasIssue(issues, "", "line 1"));
  EXPECT_EQ(text, "{ \"bodies\": [ }");
}

TEST(ModelIoOverrides, NonFiniteValueReportedByValidation) {
  std::string text = kOverrideModel;
  ASSERT_TRUE(applyOverrides(text, {{"bodies.ball.mass", "1e999"}}).empty());
  EXPECT_TRUE(onlyIssue(text, "bodies.ball.mass", "must be finite"));
}

TEST(ModelIoOverrides, WholeItemByName) {
  const spec::Model m = overridden({{"joints.left", R"({ "name": "left", "type": "fixed",
      "a": { "body": "beam", "s": 1 }, "b": { "body": "ground" } })"}});
  EXPECT_EQ(m.joints[0].type, spec::JointType::Fixed);
  EXPECT_EQ(m.joints[0].a.s, 1.0);
}

// readFile.

TEST(ModelIoReadFile, ReadsWholeFile) {
  const std::string path = ::testing::TempDir() + "flexmbd_read_file_test.json";
  const std::string content = std::string("{ \"name\": \"x\" }\n") + std::string(1, '\0') + "tail";
  {
    std::ofstream out(path, std::ios::binary);
    out << content;
  }
  EXPECT_EQ(readFile(path), content);
  std::remove(path.c_str());
}

TEST(ModelIoReadFile, MissingFileThrowsNamingIt) {
  const std::string path = ::testing::TempDir() + "flexmbd_no_such_file.json";
  try {
    readFile(path);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_THROW(readFile(::testing::TempDir()), std::runtime_error);
}

}  // namespace
}  // namespace flexmbd::io
