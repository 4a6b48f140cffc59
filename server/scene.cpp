#include "scene.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>

#include <nlohmann/json.hpp>

#include "bodies/modal/modal_body.h"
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

// World point x at t = 0 in the axes of a frame at (r, p).
Eigen::Vector3d toBody(const Eigen::Vector3d& x, const Eigen::Vector3d& r,
                       const Eigen::Vector4d& p) {
  const Eigen::Quaterniond q(p[0], p[1], p[2], p[3]);
  return q.normalized().conjugate() * (x - r);
}

// Reference geometry of a beam or plate drawn from a frame (rigid formulation): the end
// points or corners in body axes, with the topology.
void continuumGeometry(const spec::Body& b, const Eigen::Vector3d& r, const Eigen::Vector4d& p,
                       json& out) {
  if (b.type == spec::BodyType::Beam) {
    out["nodes"] = json::array({arr(toBody(vec(b.from), r, p)), arr(toBody(vec(b.to), r, p))});
    out["line"] = json::array({0, 1});
  } else {
    const Eigen::Vector3d o = vec(b.origin), u = vec(b.u), v = vec(b.v);
    out["nodes"] = json::array({arr(toBody(o, r, p)), arr(toBody(o + u, r, p)),
                                arr(toBody(o + v, r, p)), arr(toBody(o + u + v, r, p))});
    out["grid"] = json::array({2, 2});
  }
}

// A modal body's display nodes, their topology and the mode shapes there (sent once).
void modalGeometry(const spec::Body& b, const ModalBody& m, const Eigen::Vector3d& r,
                   const Eigen::Vector4d& p, json& out) {
  const auto& nodes = m.basis().nodes;
  const int nm = m.modes();
  json pos = json::array(), phi = json::array(), psi = json::array();
  for (const auto& n : nodes) pos.push_back(arr(n.u0));
  for (int k = 0; k < nm; ++k) {
    json a = json::array(), c = json::array();
    for (const auto& n : nodes)
      for (int i = 0; i < 3; ++i) {
        a.push_back(n.Phi.cols() > k ? n.Phi(i, k) : 0.0);
        c.push_back(n.Psi.cols() > k ? n.Psi(i, k) : 0.0);
      }
    phi.push_back(std::move(a));
    psi.push_back(std::move(c));
  }
  out["nodes"] = std::move(pos);
  out["modes"] = nm;
  out["phi"] = std::move(phi);
  out["psi"] = std::move(psi);
  json f = json::array();
  for (int k = 0; k < nm; ++k) f.push_back(m.basis().frequencies_hz[k]);
  out["frequencies_hz"] = f;
  const int count = static_cast<int>(nodes.size());
  if (b.type == spec::BodyType::Beam) {
    // Nodes along the axis, in order.
    const Eigen::Vector3d a = toBody(vec(b.to), r, p) - toBody(vec(b.from), r, p);
    std::vector<int> order(count);
    for (int i = 0; i < count; ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](int i, int j) { return nodes[i].u0.dot(a) < nodes[j].u0.dot(a); });
    out["line"] = order;
  } else {
    // A grid with u running fastest, when the nodes form one (FE plate modes do).
    const Eigen::Vector3d o = toBody(vec(b.origin), r, p);
    const Eigen::Vector3d u = toBody(vec(b.origin) + vec(b.u), r, p) - o;
    int nu = 0;
    while (nu < count && (nu == 0 || nodes[nu].u0.dot(u) > nodes[nu - 1].u0.dot(u))) ++nu;
    if (nu > 1 && count % nu == 0) out["grid"] = json::array({nu, count / nu});
  }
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
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(n), v0 = Eigen::VectorXd::Zero(n);
  std::map<std::string, const spec::Body*> specs;
  for (const auto& b : model.bodies) specs[b.name] = &b;

  json bodies = json::array();
  for (const auto& body : sys.bodies) {
    if (body->size() == 0) continue;  // ground
    auto q = q0.segment(body->offset(), body->size());
    auto v = v0.segment(body->offset(), body->size());
    body->initialState(q, v);
    const auto it = specs.find(body->name());
    if (it == specs.end()) continue;
    const spec::Body& b = *it->second;
    json j{{"name", body->name()},
           {"formulation", body->formulation()},
           {"offset", body->offset()},
           {"size", body->size()}};
    j["kind"] = b.type == spec::BodyType::Rigid  ? "rigid"
                : b.type == spec::BodyType::Beam ? "beam"
                                                 : "plate";
    if (b.type == spec::BodyType::Beam) {
      j["section"] = sectionJson(b.section);
      j["length"] = (vec(b.to) - vec(b.from)).norm();
    }
    if (b.type == spec::BodyType::Plate) j["thickness"] = b.thickness;

    Eigen::Vector3d r;
    Eigen::Vector4d p;
    const std::string& f = body->formulation();
    if (body->framePose(q, r, p)) {
      // q[offset .. +3] = frame origin (world), q[offset+3 .. +7] = Euler parameters w,x,y,z.
      j["pose"] = {{"position", body->offset()}, {"quaternion", body->offset() + 3}};
      if (b.type == spec::BodyType::Rigid) {
        j["shape"] = shapeJson(b.shape);
      } else if (const auto* modal = dynamic_cast<const ModalBody*>(body.get())) {
        j["modal_coordinates"] = body->offset() + 7;
        modalGeometry(b, *modal, r, p, j);
      } else {
        continuumGeometry(b, r, p, j);
      }
      if (b.type == spec::BodyType::Beam)
        j["up"] = arr(toBody(vec(b.from) + vec(b.up), r, p) - toBody(vec(b.from), r, p));
    } else if (f == "ancf-cable" || f == "ancf-beam") {
      const int per = f == "ancf-cable" ? 6 : 12;
      const int nodes = body->size() / per;
      j["nodes"] = nodes;
      j["coordinates_per_node"] = per;
      j["node_layout"] = per == 6 ? "r,r_x" : "r,r_x,r_y,r_z";
      j["element_length"] = (vec(b.to) - vec(b.from)).norm() / (nodes - 1);
      j["interpolation"] = "cubic Hermite in r, r_x; linear in r_y, r_z";
      j["up"] = arr(b.up);
    } else if (f == "ancf-plate") {
      const int nu = b.formulation.elements_uv[0], nv = b.formulation.elements_uv[1];
      j["grid"] = json::array({nu + 1, nv + 1});
      j["coordinates_per_node"] = 12;
      j["node_layout"] = "r,r_x,r_y,r_z";
      j["element_size"] = json::array({vec(b.u).norm() / nu, vec(b.v).norm() / nv});
      j["interpolation"] = "Adini in r, r_x, r_y; bilinear in r_z";
    }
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
