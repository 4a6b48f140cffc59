#include "scene.h"

#include <cmath>
#include <cstring>
#include <map>
#include <optional>

#include <nlohmann/json.hpp>

#include "bodies/registry.h"
#include "bodies/spec_geometry.h"
#include "model/compile.h"
#include "simulation.h"

namespace flexmbd::server {

using nlohmann::json;

namespace {

json arr(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }
json arr(const spec::Vec3& v) { return json::array({v[0], v[1], v[2]}); }
Eigen::Vector3d vec(const spec::Vec3& v) { return {v[0], v[1], v[2]}; }

json sectionJson(const spec::Section& s) {
  if (s.shape == "circle") return {{"shape", "circle"}, {"diameter", s.diameter}};
  if (s.shape == "explicit")  // display as the circle of the same area
    return {{"shape", "circle"}, {"diameter", std::sqrt(4 * s.area / M_PI)}};
  return {{"shape", "rectangle"}, {"width", s.width}, {"height", s.height}};
}

// The drawing's fields that are set, under the scene message's keys (docs/streaming.md).
void drawingJson(const Drawing& d, json& out) {
  out["drawing"] = d.kind;
  if (d.pose_position && d.pose_quaternion)
    out["pose"] = {{"position", *d.pose_position}, {"quaternion", *d.pose_quaternion}};
  if (!d.node_points.empty()) {
    json nodes = json::array();
    for (const Eigen::Vector3d& x : d.node_points) nodes.push_back(arr(x));
    out["nodes"] = std::move(nodes);
  }
  if (d.nodes) out["nodes"] = *d.nodes;
  if (d.line) out["line"] = *d.line;
  if (d.grid) out["grid"] = *d.grid;
  if (d.modal_coordinates) out["modal_coordinates"] = *d.modal_coordinates;
  if (d.modes) {
    out["modes"] = *d.modes;
    out["phi"] = d.phi;
    out["psi"] = d.psi;
    out["frequencies_hz"] = d.frequencies_hz;
  }
  if (d.coordinates_per_node) out["coordinates_per_node"] = *d.coordinates_per_node;
  if (!d.node_layout.empty()) out["node_layout"] = d.node_layout;
  if (d.element_length) out["element_length"] = *d.element_length;
  if (d.element_size) out["element_size"] = *d.element_size;
  if (!d.interpolation.empty()) out["interpolation"] = d.interpolation;
  if (d.up) out["up"] = arr(*d.up);
}

json shapeJson(const spec::Shape& s) {
  if (s.type == "sphere") return {{"type", "sphere"}, {"radius", s.radius}};
  if (s.type == "box") return {{"type", "box"}, {"size", arr(s.size)}};
  if (s.type == "cylinder")
    return {{"type", "cylinder"}, {"radius", s.radius}, {"length", s.length}};
  return {{"type", "none"}};
}

// The axis a joint's side carries (world at t = 0): universal and perpendicular joints carry
// one axis on a and another on b; joints with one axis carry it on both sides (a motion
// joint: the axis of its dof); the others none.
std::optional<Eigen::Vector3d> sideAxis(const spec::Joint& jt, bool side_a) {
  using T = spec::JointType;
  switch (jt.type) {
    case T::Universal:
    case T::Perpendicular:
      return vec(side_a ? jt.axis_a : jt.axis_b).normalized();
    case T::Revolute: case T::Prismatic: case T::Cylindrical: case T::Screw: case T::Planar:
    case T::Inplane: case T::Inline: case T::ParallelAxes:
      return vec(jt.axis).normalized();
    case T::Motion: {
      const char c = jt.dof.empty() ? 'z' : jt.dof.back();
      return Eigen::Vector3d(c == 'x', c == 'y', c == 'z');
    }
    default:
      return std::nullopt;
  }
}

// One side of a joint: what the page needs to follow its point p_W (world at t = 0) and its
// axis on the body (docs/streaming.md, "joints"): the ground's world point; a point of a body
// with a frame in body axes (`local`, from the frame at t = 0); an ANCF beam's `s` and plate's
// `uv`. `axis` is in the same terms: world, body axes, or components along the ANCF directors
// (r_x, r_y, r_z) at t = 0 (none for a cable, whose markers carry only the tangent).
json jointSide(const Model& sys, const spec::Body* b, const spec::PointRef& p,
               const Eigen::Vector3d& p_W, const std::optional<Eigen::Vector3d>& axis_W) {
  json side = json::object();
  const Body* body = nullptr;
  for (const auto& x : sys.bodies)
    if (b && x->name() == b->name) body = x.get();
  if (!b || !body) {  // the ground
    side["world"] = arr(p_W);
    if (axis_W) side["axis"] = arr(*axis_W);
    return side;
  }
  Eigen::VectorXd q0(body->size()), v0(body->size());
  body->initialState(q0, v0);
  Eigen::Vector3d r0;
  Eigen::Vector4d quat0;
  if (body->framePose(q0, r0, quat0)) {
    side["local"] = arr(toBodyAxes(p_W, r0, quat0));
    if (axis_W) side["axis"] = arr(toBodyAxes(*axis_W, Eigen::Vector3d::Zero(), quat0));
    return side;
  }
  if (p.s) side["s"] = *p.s;
  if (p.uv) side["uv"] = *p.uv;
  if (axis_W && body->frameAxes() == 3) side["axis"] = arr(referenceFrame(*b).transpose() * *axis_W);
  return side;
}

// The scene's joints: name, type, the bodies, where the point is at t = 0 (world) and on each
// body, the axes; gear and coupler name the joints they relate instead.
json jointsJson(const Model& sys, const spec::Model& model,
                const std::map<std::string, const spec::Body*>& specs) {
  const auto specOf = [&](const std::string& name) -> const spec::Body* {
    const auto it = specs.find(name);
    return it == specs.end() ? nullptr : it->second;
  };
  json joints = json::array();
  for (const auto& jt : model.joints) {
    json j{{"name", jt.name}, {"a", jt.a.body}, {"b", jt.b.body},
           {"type", spec::jointTypeName(jt.type)}};
    if (jt.type == spec::JointType::Gear || jt.type == spec::JointType::Coupler) {
      j["joints"] = jt.joints;
      joints.push_back(std::move(j));
      continue;
    }
    // b's point without a location is the one coincident with a's at t = 0.
    const Eigen::Vector3d p_W = resolvePoint(model, jt.a, Mat3::Identity(), nullptr).p_W;
    const Eigen::Vector3d pb_W = resolvePoint(model, jt.b, Mat3::Identity(), &p_W).p_W;
    j["position"] = arr(p_W);
    using T = spec::JointType;
    if (jt.type == T::Universal || jt.type == T::Perpendicular) {
      j["axis_a"] = arr(*sideAxis(jt, true));
      j["axis_b"] = arr(*sideAxis(jt, false));
    } else if (const auto axis = sideAxis(jt, true)) {
      j["axis"] = arr(*axis);
    }
    j["at_a"] = jointSide(sys, specOf(jt.a.body), jt.a, p_W, sideAxis(jt, true));
    j["at_b"] = jointSide(sys, specOf(jt.b.body), jt.b, pb_W, sideAxis(jt, false));
    joints.push_back(std::move(j));
  }
  return joints;
}

// The scene's force elements: name, type, and where they act, in the terms of a joint's
// sides (`at` for a point force or torque; `at_a`, `at_b` for the elements between two points),
// with `position` (and `position_b`) world at t = 0. The page draws a shapeless rigid body's
// stick figure to these points too.
json forcesJson(const Model& sys, const spec::Model& model,
                const std::map<std::string, const spec::Body*>& specs) {
  const auto specOf = [&](const std::string& name) -> const spec::Body* {
    const auto it = specs.find(name);
    return it == specs.end() ? nullptr : it->second;
  };
  json forces = json::array();
  for (const auto& f : model.forces) {
    json j{{"name", f.name}, {"type", spec::forceTypeName(f.type)}};
    if (f.type == spec::ForceType::PointForce || f.type == spec::ForceType::Torque) {
      const Eigen::Vector3d p_W = resolvePoint(model, f.at, Mat3::Identity(), nullptr).p_W;
      j["body"] = f.at.body;
      j["position"] = arr(p_W);
      j["at"] = jointSide(sys, specOf(f.at.body), f.at, p_W, std::nullopt);
    } else {
      // As compile.cpp places them: b without a location is a's point for a rotational
      // spring-damper and a bushing, its body's reference point (CM, ground origin) otherwise.
      const bool coincident = f.type == spec::ForceType::RotationalSpringDamper ||
                              f.type == spec::ForceType::Bushing;
      const Eigen::Vector3d pa_W = resolvePoint(model, f.a, Mat3::Identity(), nullptr).p_W;
      const Eigen::Vector3d pb_W =
          resolvePoint(model, f.b, Mat3::Identity(), coincident ? &pa_W : nullptr).p_W;
      j["a"] = f.a.body;
      j["b"] = f.b.body;
      j["position"] = arr(pa_W);
      j["position_b"] = arr(pb_W);
      j["at_a"] = jointSide(sys, specOf(f.a.body), f.a, pa_W, std::nullopt);
      j["at_b"] = jointSide(sys, specOf(f.b.body), f.b, pb_W, std::nullopt);
    }
    forces.push_back(std::move(j));
  }
  return forces;
}

}  // namespace

std::string sceneMessage(Simulation& sim, const std::string& run_id,
                         const std::string& model_name) {
  const Model& sys = sim.compiledModel();
  const spec::Model& model = sim.model();
  const int n = sys.n;
  std::map<std::string, const spec::Body*> specs;
  for (const auto& b : model.bodies) specs[b.name] = &b;

  json bodies = json::array();
  for (const auto& body : sys.bodies) {
    if (body->size() == 0) continue;  // ground
    const auto it = specs.find(body->name());
    if (it == specs.end()) continue;
    const spec::Body& b = *it->second;
    json j{{"name", body->name()},
           {"formulation", body->formulation()},
           {"offset", body->offset()},
           {"size", body->size()}};
    j["kind"] = bodyTypeName(b.type);
    if (b.type == spec::BodyType::Beam) {
      j["section"] = sectionJson(b.section);
      j["length"] = (vec(b.to) - vec(b.from)).norm();
    }
    if (b.type == spec::BodyType::Plate) j["thickness"] = b.thickness;
    if (b.type == spec::BodyType::Rigid) j["shape"] = shapeJson(b.shape);
    if (const FormulationDescriptor* f = formulationOf(b)) drawingJson(f->draw(b, *body), j);
    bodies.push_back(std::move(j));
  }

  json joints = jointsJson(sys, model, specs);
  json forces = forcesJson(sys, model, specs);

  const spec::Solver& so = model.solver;
  json scene{{"type", "scene"},
             {"run", run_id},
             {"model", model_name},
             {"t_end", so.t_end},
             {"output_step", so.output_step.value_or(so.step)},
             {"gravity", arr(model.gravity)},
             {"frame",
              {{"encoding", "u32 kind=1, u32 index, f64 t, f32 q[coordinates]; little-endian"},
               {"coordinates", n},
               {"bytes", frameBytes(n)}}},
             {"bodies", std::move(bodies)},
             {"joints", std::move(joints)},
             {"forces", std::move(forces)},
             {"columns", sim.columns()}};
  return scene.dump();
}

void encodeFrame(std::uint32_t index, double t, const Eigen::VectorXd& q, std::string& out) {
  out.resize(frameBytes(q.size()));
  char* p = out.data();
  const std::uint32_t kind = kFrameKind;
  std::memcpy(p, &kind, 4);
  std::memcpy(p + 4, &index, 4);
  std::memcpy(p + 8, &t, 8);
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    const float x = static_cast<float>(q[i]);
    std::memcpy(p + kFrameHeaderBytes + 4 * i, &x, 4);
  }
}

}  // namespace flexmbd::server
