#include "scene.h"

#include <cmath>
#include <cstring>
#include <map>

#include <nlohmann/json.hpp>

#include "bodies/registry.h"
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

  json joints = json::array();
  for (const auto& jt : model.joints)
    joints.push_back({{"name", jt.name}, {"a", jt.a.body}, {"b", jt.b.body}});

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
