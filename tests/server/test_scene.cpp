// server/scene.cpp: the scene message draws every registered formulation by its descriptor's
// drawing kind, with the keys docs/streaming.md gives that kind.
#include "scene.h"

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

}  // namespace
}  // namespace flexmbd::server
