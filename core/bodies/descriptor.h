// What the rest of the code knows about a body formulation, asked of its descriptor instead of
// tested on its name: which spec bodies it applies to and which formulation keys it reads
// there (io, schema), the count of the trade-off's shorthands ("modal:4"), how it is built
// (spec body -> Body), what the run checks about it (analysis/formulation_check.h) and how the
// page draws it (Drawing, streamed by server/scene.cpp). One descriptor per formulation, next
// to it (bodies/rigid, modal, ancf); the table is bodies/registry.h.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bodies/formulation.h"
#include "model/spec.h"

namespace flexmbd {

// A point where a joint or force attaches to a body: (s, 0) on beams, (u, v) on plates, and
// whether that element uses the marker's orientation (frame axes, a torque, the angular
// velocity) or only its position (a spherical joint, a point force, a spring).
struct Attachment {
  std::array<double, 2> at{};
  bool rotations = true;
};

// What a body's construction may need from the rest of the model: its attachments, for
// Craig-Bampton modes (one per joint or force side on the body; a point may repeat).
struct BodyContext {
  std::vector<Attachment> attachments;
};

// How the page draws a body from the streamed q (interfaces.md, the scene message): `kind`
// names the drawing code, the other fields are what it needs (unset ones are not sent).
struct Drawing {
  // "pose": a frame r, p and a rigid shape or reference nodes; "modal-mesh": a frame and FE
  // nodes moved by modes; "hermite-curve": nodal r, r_x (cubic Hermite) along a beam;
  // "adini-surface": nodal r, r_x, r_y, r_z on a plate grid.
  std::string kind;
  // Frame bodies: offsets in q of the frame origin (3, world) and Euler parameters (w, x, y, z).
  std::optional<int> pose_position, pose_quaternion;
  // Frame bodies: reference node positions (body axes, m), ordered along a beam by `line`, or
  // u fastest on a `grid` of nu x nv nodes.
  std::vector<Vec3> node_points;
  std::optional<std::vector<int>> line;
  std::optional<std::array<int, 2>> grid;
  // Modal: offset in q of the modal coordinates, and per mode k the displacement phi[k] and
  // rotation psi[k] of every node (3 per node, body axes), with its frequency (Hz).
  std::optional<int> modal_coordinates, modes;
  std::vector<std::vector<double>> phi, psi;
  std::vector<double> frequencies_hz;
  // Nodal bodies: nodes (count), coordinates per node from the body's offset, their layout
  // ("r,r_x"), element length (m) or size along u, v (m), and the interpolation.
  std::optional<int> nodes, coordinates_per_node;
  std::string node_layout, interpolation;
  std::optional<double> element_length;
  std::optional<std::array<double, 2>> element_size;
  // Beams: the `up` direction (body axes for frame bodies, world for nodal ones).
  std::optional<Vec3> up;
};

// "rigid", "beam", "plate": the body's "type" in the model format.
inline const char* bodyTypeName(spec::BodyType t) {
  return t == spec::BodyType::Rigid ? "rigid" : t == spec::BodyType::Beam ? "beam" : "plate";
}

// The spec bodies a formulation applies to, and the formulation keys (besides "type") it
// reads there.
struct FormulationUse {
  spec::BodyType body_type;
  std::vector<std::string> keys;
};

// The count a shorthand gives ("modal:4", "ancf-plate:2x2"): the formulation key it sets and
// how many integers it holds (1, or 2 written NxM); none for a formulation without one.
struct CountKey {
  std::string key;  // "" = no count
  int size = 0;
  int spec::Formulation::*one = nullptr;                 // size 1
  std::array<int, 2> spec::Formulation::*two = nullptr;  // size 2
};

// What the run watches (analysis/formulation_check.h): a rigid beam's estimated bending, a
// linear-modes body's elastic deflection, or nothing (a large-deflection formulation).
enum class DeflectionCheck { None, RigidBending, LinearModes };

// What a body will need, from its spec alone, before anything is built (the size check of
// analysis/model_size.h): its coordinates, its blocks' nonzeros in the KKT matrix, the
// coordinates a joint's point on it depends on, and the bytes it holds or needs while built
// (element data, an FE model and its modes). About, not exact.
struct SizeEstimate {
  double coordinates = 7;
  double nonzeros = 49;
  double marker_coordinates = 7;
  double bytes = 0;
  std::string key;   // the formulation key that makes it large ("elements"), "" if none
  std::string what;  // that key's value in words ("100000000 elements")
};

struct FormulationDescriptor {
  std::string name;  // the value of "formulation": {"type": ...}
  std::vector<FormulationUse> uses;
  CountKey count;
  std::string drawing;  // Drawing::kind of its bodies
  // A body frame (origin and axes) that a torque or orientation sensor can act on as a whole.
  bool has_frame = false;
  // Builds the body, or returns nullptr after adding issues (with paths) to `errors`.
  std::unique_ptr<Body> (*make)(const spec::Body& b, const BodyContext& context,
                                std::vector<spec::Issue>& errors) = nullptr;
  // The body's drawing; `body` is what `make` built from `b`, with its offset set.
  Drawing (*draw)(const spec::Body& b, const Body& body) = nullptr;
  DeflectionCheck deflection_check = DeflectionCheck::None;
  // LinearModes: the largest elastic displacement (m) of the body at its coordinates q.
  double (*elastic_deflection)(const Body& body, const CRefVec& q) = nullptr;
  // The body's size from its spec; null: a rigid body's (7 coordinates).
  SizeEstimate (*size)(const spec::Body& b) = nullptr;
  // Warnings about the spec before a run (keys it cannot honour); may be null.
  void (*warnings)(const spec::Body& b, std::vector<std::string>& out) = nullptr;

  // True when it applies to bodies of type `t`, and when it reads `key` there.
  bool appliesTo(spec::BodyType t) const;
  bool reads(spec::BodyType t, const std::string& key) const;
};

inline bool FormulationDescriptor::appliesTo(spec::BodyType t) const {
  for (const auto& u : uses)
    if (u.body_type == t) return true;
  return false;
}

inline bool FormulationDescriptor::reads(spec::BodyType t, const std::string& key) const {
  for (const auto& u : uses)
    if (u.body_type == t)
      for (const auto& k : u.keys)
        if (k == key) return true;
  return false;
}

}  // namespace flexmbd
