// server/scene.cpp: the scene message draws every registered formulation by its descriptor's
// drawing kind, with the keys docs/streaming.md gives that kind.
#include "scene.h"

#include <array>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "support/fixture.h"
#include "support/hanging.h"

namespace flexmbd::server {
namespace {

using nlohmann::json;

TEST(Scene, EveryFormulationIsDrawnByItsDescriptorsKindWithTheKeysOfThatKind) {
  // Reference: the registry (bodies/registry.h) and docs/streaming.md's keys per drawing:
  // frame bodies a pose inside their coordinates, modal ones their modal coordinates and one
  // phi per mode, nodal ones nodes x coordinates per node = their size.
  for (const FormulationDescriptor* f : formulations()) {
    for (const FormulationUse& use : f->uses) {
      SCOPED_TRACE(f->name + " " + bodyTypeName(use.body_type));
      auto sim = test::build(test::hangingModel(*f, use.body_type, "fixed"));
      const json scene = json::parse(sceneMessage(*sim, "r1", "m"));
      ASSERT_EQ(scene.at("bodies").size(), 1u);
      const json& b = scene["bodies"][0];
      EXPECT_EQ(b.at("drawing"), f->drawing);
      EXPECT_EQ(b.at("formulation"), f->name);
      EXPECT_EQ(b.at("kind"), bodyTypeName(use.body_type));
      const int offset = b.at("offset"), size = b.at("size");
      if (f->has_frame) {
        EXPECT_GE(b.at("pose").at("position").get<int>(), offset);
        EXPECT_LE(b.at("pose").at("quaternion").get<int>() + 4, offset + size);
      } else {
        EXPECT_FALSE(b.contains("pose"));
      }
      if (b.contains("modal_coordinates")) {
        EXPECT_EQ(b.at("modal_coordinates").get<int>() + b.at("modes").get<int>(), offset + size);
        EXPECT_EQ(b.at("phi").size(), b.at("modes").get<std::size_t>());
      }
      if (b.contains("coordinates_per_node")) {
        const int per = b.at("coordinates_per_node");
        const int nodes = b.contains("grid") ? b["grid"][0].get<int>() * b["grid"][1].get<int>()
                                             : b.at("nodes").get<int>();
        EXPECT_EQ(nodes * per, size);
      }
    }
  }
  // A rigid body: a pose and its shape.
  auto sim = test::build(R"({"bodies": [{"name": "ball", "type": "rigid", "density": 1000,
                              "shape": {"type": "sphere", "radius": 0.1}}]})");
  const json ball = json::parse(sceneMessage(*sim, "r1", "m"))["bodies"][0];
  EXPECT_EQ(ball.at("drawing"), "pose");
  EXPECT_EQ(ball.at("shape").at("type"), "sphere");
  EXPECT_EQ(ball.at("pose").at("quaternion"), 3);
}

// A link hanging from the ground by a revolute joint and an ANCF beam hanging from the link by
// a spherical joint at the beam's first end: the pendulum of tests/web/joints.test.mjs.
const char* const kLinkAndBeam = R"J({
  "bodies": [
    {"name": "link", "type": "rigid", "mass": 1, "inertia": [0.01, 0, 0, 0, 0.01, 0, 0, 0, 0.001],
     "position": [0, 0, -0.25], "orientation": [0.7071067811865476, 0, 0, 0.7071067811865476],
     "shape": {"type": "box", "size": [0.04, 0.04, 0.5]}},
    {"name": "rod", "type": "beam", "from": [0, 0, -0.5], "to": [0.5, 0, -0.5], "up": [0, 0, 1],
     "section": {"shape": "rectangle", "width": 0.02, "height": 0.01},
     "material": {"density": 2700, "youngs_modulus": 7e9},
     "formulation": {"type": "ancf-beam", "elements": 4}}],
  "joints": [
    {"name": "pivot", "type": "revolute", "axis": [0, 2, 0],
     "a": {"body": "link", "point": [0, 0, 0.25]}, "b": {"body": "ground"}},
    {"name": "tip", "type": "spherical", "a": {"body": "rod", "s": 0},
     "b": {"body": "link", "point": [0, 0, -0.25]}}]
})J";

TEST(Scene, JointsGiveTheirTypeWorldPointAxisAndWhereThePointIsOnEachBody) {
  // Reference: the model above. The link's frame is its CM at (0, 0, -0.25) turned a quarter
  // turn about z, so the world y axis is its body x axis; a point given in body axes is kept;
  // ground's point is a's at t = 0; the beam's reference frame (x along from -> to, z up) has
  // the world y axis as its second director r_y.
  auto sim = test::build(kLinkAndBeam);
  const json joints = json::parse(sceneMessage(*sim, "r1", "m")).at("joints");
  ASSERT_EQ(joints.size(), 2u);
  const auto near = [](const json& a, std::initializer_list<double> b) {
    ASSERT_EQ(a.size(), b.size()) << a.dump();
    int i = 0;
    for (double x : b) EXPECT_NEAR(a[i++].get<double>(), x, 1e-12) << a.dump();
  };
  const json& pivot = joints[0];
  EXPECT_EQ(pivot.at("name"), "pivot");
  EXPECT_EQ(pivot.at("a"), "link");
  EXPECT_EQ(pivot.at("b"), "ground");
  EXPECT_EQ(pivot.at("type"), "revolute");
  near(pivot.at("position"), {0, 0, 0});
  near(pivot.at("axis"), {0, 1, 0});  // normalized
  near(pivot.at("at_a").at("local"), {0, 0, 0.25});
  near(pivot.at("at_a").at("axis"), {1, 0, 0});
  near(pivot.at("at_b").at("world"), {0, 0, 0});
  near(pivot.at("at_b").at("axis"), {0, 1, 0});

  const json& tip = joints[1];
  EXPECT_EQ(tip.at("type"), "spherical");
  near(tip.at("position"), {0, 0, -0.5});
  EXPECT_FALSE(tip.contains("axis"));
  EXPECT_EQ(tip.at("at_a").at("s"), 0.0);
  EXPECT_FALSE(tip.at("at_a").contains("local"));
  near(tip.at("at_b").at("local"), {0, 0, -0.25});
}

TEST(Scene, AJointOnAnAncfBeamCarriesItsAxisAlongTheDirectorsAndAFreePointIsCoincident) {
  // Reference: as above, with a revolute joint about world y at the beam's far end (s = 1,
  // world (0.5, 0, -0.5)) to the ground at no given point: the ground's point is that one, and
  // world y is the beam's director r_y at t = 0, components (0, 1, 0).
  std::string model = kLinkAndBeam;
  const std::string last = R"J("b": {"body": "link", "point": [0, 0, -0.25]}})J";
  model.replace(model.find(last), last.size(), last + R"J(,
    {"name": "end", "type": "revolute", "axis": [0, 1, 0], "a": {"body": "rod", "s": 1},
     "b": {"body": "ground"}})J");
  auto sim = test::build(model);
  const json end = json::parse(sceneMessage(*sim, "r1", "m")).at("joints").at(2);
  EXPECT_EQ(end.at("name"), "end");
  EXPECT_EQ(end.at("at_a").at("s"), 1.0);
  const json& axis = end.at("at_a").at("axis");
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(axis[i].get<double>(), i == 1 ? 1 : 0, 1e-12);
  const json& world = end.at("at_b").at("world");
  const std::array<double, 3> expected{0.5, 0, -0.5};
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(world[i].get<double>(), expected[i], 1e-12);
}

TEST(Scene, ForceElementsGiveWhereTheyActOnEachBodyInTheTermsOfAJointsSides) {
  // Reference: the model above plus a spring from the link's point (0.1, 0, 0) (body axes) to
  // the beam's s = 1 end, a point force at the link's CM, and a bushing and a spring from the
  // same link point to the ground at no given point. The link's body x axis is world
  // y (a quarter turn about z, CM at (0, 0, -0.25)), so its point is at world (0, 0.1, -0.25);
  // the beam's s = 1 end is at world (0.5, 0, -0.5).
  std::string model = kLinkAndBeam;
  const std::string last = R"J("b": {"body": "link", "point": [0, 0, -0.25]}})J";
  const std::size_t at = model.find(last) + last.size();
  const std::size_t close = model.find(']', at);
  model.insert(close + 1, R"J(,
  "forces": [{"name": "spring", "type": "spring_damper", "stiffness": 10,
              "a": {"body": "link", "point": [0.1, 0, 0]}, "b": {"body": "rod", "s": 1}},
             {"name": "push", "type": "point_force", "direction": [1, 0, 0], "value": "1",
              "at": {"body": "link"}},
             {"name": "mount", "type": "bushing", "stiffness": [1, 1, 1, 1, 1, 1],
              "a": {"body": "link", "point": [0.1, 0, 0]}, "b": {"body": "ground"}},
             {"name": "tether", "type": "spring_damper", "stiffness": 1,
              "a": {"body": "link", "point": [0.1, 0, 0]}, "b": {"body": "ground"}}])J");
  auto sim = test::build(model);
  const json forces = json::parse(sceneMessage(*sim, "r1", "m")).at("forces");
  ASSERT_EQ(forces.size(), 4u) << forces.dump();
  const auto near = [](const json& a, std::initializer_list<double> b) {
    ASSERT_EQ(a.size(), b.size()) << a.dump();
    int i = 0;
    for (double x : b) EXPECT_NEAR(a[i++].get<double>(), x, 1e-12) << a.dump();
  };
  const json& spring = forces[0];
  EXPECT_EQ(spring.at("type"), "spring_damper");
  EXPECT_EQ(spring.at("a"), "link");
  EXPECT_EQ(spring.at("b"), "rod");
  near(spring.at("position"), {0, 0.1, -0.25});
  near(spring.at("position_b"), {0.5, 0, -0.5});
  near(spring.at("at_a").at("local"), {0.1, 0, 0});
  EXPECT_EQ(spring.at("at_b").at("s"), 1.0);
  const json& push = forces[1];
  EXPECT_EQ(push.at("type"), "point_force");
  EXPECT_EQ(push.at("body"), "link");
  near(push.at("at").at("local"), {0, 0, 0});
  near(push.at("position"), {0, 0, -0.25});
  // Ground points given no location, as compile.cpp places them: a bushing's is a's point, a
  // spring's the world origin.
  near(forces[2].at("position_b"), {0, 0.1, -0.25});
  near(forces[2].at("at_b").at("world"), {0, 0.1, -0.25});
  near(forces[3].at("position_b"), {0, 0, 0});
}

TEST(Scene, TheGearTrainsJointsNameTheirTypesAndTheGearNamesTheJointsItRelates) {
  // Reference: models/gear-train.json: a gear and a coupler carry their related joints' names
  // and no point; the revolutes carry their axis (world z).
  auto sim = test::build(test::readModel("gear-train.json"));
  const json joints = json::parse(sceneMessage(*sim, "r1", "gear-train")).at("joints");
  ASSERT_EQ(joints.size(), 6u);
  for (const json& j : joints) {
    const std::string type = j.at("type");
    if (type == "gear" || type == "coupler") {
      EXPECT_EQ(j.at("joints").size(), 2u) << j.dump();
      EXPECT_EQ(j.at("joints")[0], "pinion_axle") << j.dump();
      EXPECT_FALSE(j.contains("position")) << j.dump();
    } else {
      EXPECT_TRUE(j.contains("position")) << j.dump();
    }
    if (type == "revolute") EXPECT_NEAR(j.at("axis")[2].get<double>(), 1.0, 1e-12) << j.dump();
  }
  EXPECT_EQ(joints[3].at("type"), "gear");
  EXPECT_EQ(joints[3].at("joints")[1], "arm_axle");
}

}  // namespace
}  // namespace flexmbd::server
