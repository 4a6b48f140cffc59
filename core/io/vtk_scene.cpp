#include "io/vtk_scene.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "bodies/registry.h"
#include "bodies/spec_geometry.h"
#include "model/compile.h"

namespace flexmbd::io {

namespace {

// A joint's point on one side: the body it names and the marker the compile gives it (world
// position at t = 0; b without a location is the point coinciding with a's).
struct JointSide {
  int joint = 0;
  std::string body;
  MarkerSpec at;
};

std::vector<JointSide> jointSides(const spec::Model& model) {
  std::vector<JointSide> out;
  for (size_t j = 0; j < model.joints.size(); ++j) {
    const spec::Joint& jt = model.joints[j];
    if (jt.type == spec::JointType::Gear || jt.type == spec::JointType::Coupler) continue;
    const MarkerSpec a = resolvePoint(model, jt.a, Mat3::Identity(), nullptr);
    const MarkerSpec b = resolvePoint(model, jt.b, Mat3::Identity(), &a.p_W);
    out.push_back({static_cast<int>(j), jt.a.body, a});
    out.push_back({static_cast<int>(j), jt.b.body, b});
  }
  return out;
}

// World points at t = 0 where joints and forces attach to body `name` (a stick figure's ends).
std::vector<MarkerSpec> attachments(const spec::Model& model, const std::vector<JointSide>& sides,
                                    const std::string& name) {
  std::vector<MarkerSpec> out;
  for (const JointSide& s : sides)
    if (s.body == name) out.push_back(s.at);
  for (const spec::Force& f : model.forces)
    for (const spec::PointRef* p : {&f.at, &f.a, &f.b})
      if (p->body == name) out.push_back(resolvePoint(model, *p, Mat3::Identity(), nullptr));
  return out;
}

// A point of a rigid shape (body axes) as a marker: its world position at t = 0.
MarkerSpec framePoint(const Vec3& r0, const Mat3& A0, const Vec3& p_B) {
  MarkerSpec m;
  m.p_W = r0 + A0 * p_B;
  return m;
}

}  // namespace

// Adds the display points of each body as the compile builds it (model/compile.h, MarkerHook).
struct VtkScene::Builder {
  VtkScene& scene;
  const spec::Model& model;
  VtkSceneOptions options;
  std::vector<JointSide> sides;

  int index(const spec::Body* b) const {
    return b ? static_cast<int>(b - model.bodies.data()) + 1 : 0;
  }
  // A marker on the body; returns its point's index.
  int point(Body& body, int b, const MarkerSpec& m) {
    scene.points_.push_back({b, body.addMarker(m)});
    scene.point_body_.push_back(b);
    return static_cast<int>(scene.points_.size()) - 1;
  }
  // Points at s = j / count along a beam, j = 0 .. count, joined by segments.
  void beamLine(Body& body, int b, const spec::Body& sb, int count) {
    std::vector<int> line;
    for (int j = 0; j <= count; ++j) {
      MarkerSpec m;
      m.s = static_cast<double>(j) / count;
      m.p_W = specVec(sb.from) + m.s * (specVec(sb.to) - specVec(sb.from));
      line.push_back(point(body, b, m));
    }
    lines(b, line);
  }
  // A grid of (nu + 1) x (nv + 1) points over a plate (u fastest), as nu x nv quads.
  void plateGrid(Body& body, int b, const spec::Body& sb, int nu, int nv) {
    std::vector<int> grid;
    for (int j = 0; j <= nv; ++j)
      for (int i = 0; i <= nu; ++i) {
        MarkerSpec m;
        m.u = static_cast<double>(i) / nu;
        m.v = static_cast<double>(j) / nv;
        m.p_W = specVec(sb.origin) + m.u * specVec(sb.u) + m.v * specVec(sb.v);
        grid.push_back(point(body, b, m));
      }
    quads(b, grid, nu + 1, nv + 1);
  }
  // Quads over a grid of points (nu x nv, u fastest).
  void quads(int b, const std::vector<int>& grid, int nu, int nv) {
    for (int j = 0; j + 1 < nv; ++j)
      for (int i = 0; i + 1 < nu; ++i) {
        const int k = j * nu + i;
        scene.addCell(VtkCell::Quad, b, -1, {grid[k], grid[k + 1], grid[k + 1 + nu], grid[k + nu]});
      }
  }
  // Segments between consecutive points.
  void lines(int b, const std::vector<int>& points) {
    for (size_t k = 0; k + 1 < points.size(); ++k)
      scene.addCell(VtkCell::Line, b, -1, {points[k], points[k + 1]});
  }
  void modalMesh(Body& body, int b, const Drawing& d, const Vec3& r0, const Mat3& A0);
  void rigid(Body& body, int b, const spec::Body& sb, const Vec3& r0, const Mat3& A0);
  void box(Body& body, int b, const Vec3& size, const Vec3& r0, const Mat3& A0);
  void cylinder(Body& body, int b, double radius, double length, const Vec3& r0, const Mat3& A0);
  void sphere(Body& body, int b, double radius, const Vec3& r0, const Mat3& A0);
  void operator()(const spec::Body* sb, Body& body);
};

// The FE nodes with their modes: segments in the drawing's order along a beam, quads on a
// plate's grid, vertices for any other mesh.
void VtkScene::Builder::modalMesh(Body& body, int b, const Drawing& d, const Vec3& r0,
                                  const Mat3& A0) {
  std::vector<int> nodes;
  for (size_t i = 0; i < d.node_points.size(); ++i) {
    MarkerSpec m = framePoint(r0, A0, d.node_points[i]);
    m.node = static_cast<int>(i);
    nodes.push_back(point(body, b, m));
  }
  if (d.line) {
    std::vector<int> line;
    for (int i : *d.line) line.push_back(nodes[i]);
    lines(b, line);
  } else if (d.grid) {
    quads(b, nodes, (*d.grid)[0], (*d.grid)[1]);
  } else {
    for (int p : nodes) scene.addCell(VtkCell::Vertex, b, -1, {p});
  }
}

void VtkScene::Builder::box(Body& body, int b, const Vec3& size, const Vec3& r0, const Mat3& A0) {
  std::vector<int> c;  // corner k: x, y, z signs from its bits 0, 1, 2
  for (int k = 0; k < 8; ++k) {
    const Vec3 sign((k & 1) ? 0.5 : -0.5, (k & 2) ? 0.5 : -0.5, (k & 4) ? 0.5 : -0.5);
    c.push_back(point(body, b, framePoint(r0, A0, sign.cwiseProduct(size))));
  }
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces)
    scene.addCell(VtkCell::Quad, b, -1, {c[f[0]], c[f[1]], c[f[2]], c[f[3]]});
}

// Along body z: two rings of n points, n quads around, a polygon at each end.
void VtkScene::Builder::cylinder(Body& body, int b, double radius, double length, const Vec3& r0,
                                 const Mat3& A0) {
  const int n = options.shape_segments;
  std::vector<int> lo, hi;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * M_PI * k / n;
    const Vec3 p(radius * std::cos(a), radius * std::sin(a), 0.0);
    lo.push_back(point(body, b, framePoint(r0, A0, p - Vec3(0, 0, length / 2))));
    hi.push_back(point(body, b, framePoint(r0, A0, p + Vec3(0, 0, length / 2))));
  }
  for (int k = 0; k < n; ++k)
    scene.addCell(VtkCell::Quad, b, -1, {lo[k], lo[(k + 1) % n], hi[(k + 1) % n], hi[k]});
  scene.addCell(VtkCell::Polygon, b, -1, std::vector<int>(lo.rbegin(), lo.rend()));
  scene.addCell(VtkCell::Polygon, b, -1, hi);
}

// Latitude rings (n / 2 - 1 of n points) between the poles: quads, triangles at the poles.
void VtkScene::Builder::sphere(Body& body, int b, double radius, const Vec3& r0, const Mat3& A0) {
  const int n = options.shape_segments, rings = n / 2 - 1;
  const int south = point(body, b, framePoint(r0, A0, Vec3(0, 0, -radius)));
  std::vector<std::vector<int>> ring(rings);
  for (int j = 0; j < rings; ++j) {
    const double polar = M_PI * (j + 1) / (rings + 1);
    for (int k = 0; k < n; ++k) {
      const double a = 2 * M_PI * k / n;
      const Vec3 p = radius * Vec3(std::sin(polar) * std::cos(a), std::sin(polar) * std::sin(a),
                                   -std::cos(polar));
      ring[j].push_back(point(body, b, framePoint(r0, A0, p)));
    }
  }
  const int north = point(body, b, framePoint(r0, A0, Vec3(0, 0, radius)));
  // By type, so that a reader grouping cells by type (meshio) gets three blocks.
  for (int k = 0; k < n; ++k)
    scene.addCell(VtkCell::Triangle, b, -1, {south, ring[0][(k + 1) % n], ring[0][k]});
  for (int j = 0; j + 1 < rings; ++j)
    for (int k = 0; k < n; ++k) {
      const int k1 = (k + 1) % n;
      scene.addCell(VtkCell::Quad, b, -1,
                    {ring[j][k], ring[j][k1], ring[j + 1][k1], ring[j + 1][k]});
    }
  for (int k = 0; k < n; ++k)
    scene.addCell(VtkCell::Triangle, b, -1,
                  {ring[rings - 1][k], ring[rings - 1][(k + 1) % n], north});
}

// A rigid body: its centre of mass (a vertex), and a beam's axis, a plate's rectangle, the
// shape's surface, or a stick figure from the centre of mass to every joint and force point.
void VtkScene::Builder::rigid(Body& body, int b, const spec::Body& sb, const Vec3& r0,
                              const Mat3& A0) {
  const int cm = point(body, b, framePoint(r0, A0, Vec3::Zero()));
  scene.addCell(VtkCell::Vertex, b, -1, {cm});
  if (sb.type == spec::BodyType::Beam) {
    MarkerSpec from, to;
    from.p_W = specVec(sb.from);
    to.p_W = specVec(sb.to);
    scene.addCell(VtkCell::Line, b, -1, {point(body, b, from), point(body, b, to)});
  } else if (sb.type == spec::BodyType::Plate) {
    std::vector<int> c;
    for (int k = 0; k < 4; ++k) {
      MarkerSpec m;
      m.p_W = specVec(sb.origin) + (k & 1 ? specVec(sb.u) : Vec3::Zero()) +
              (k & 2 ? specVec(sb.v) : Vec3::Zero());
      c.push_back(point(body, b, m));
    }
    quads(b, c, 2, 2);
  } else if (sb.shape.type == "box") {
    box(body, b, specVec(sb.shape.size), r0, A0);
  } else if (sb.shape.type == "cylinder") {
    cylinder(body, b, sb.shape.radius, sb.shape.length, r0, A0);
  } else if (sb.shape.type == "sphere") {
    sphere(body, b, sb.shape.radius, r0, A0);
  } else {
    for (const MarkerSpec& m : attachments(model, sides, sb.name))
      if ((m.p_W - r0).norm() > 0) scene.addCell(VtkCell::Line, b, -1, {cm, point(body, b, m)});
  }
}

void VtkScene::Builder::operator()(const spec::Body* sb, Body& body) {
  const int b = index(sb);
  const FormulationDescriptor* f = sb ? formulationOf(*sb) : nullptr;
  if (f) {
    const Drawing d = f->draw(*sb, body);
    const int k = options.segments_per_element;
    VecX q0(body.size()), v0(body.size());
    body.initialState(q0, v0);
    Vec3 r0 = Vec3::Zero();
    Eigen::Vector4d p0(1, 0, 0, 0);
    body.framePose(q0, r0, p0);
    const Mat3 A0 = Eigen::Quaterniond(p0[0], p0[1], p0[2], p0[3]).normalized().toRotationMatrix();
    if (d.kind == "hermite-curve")
      beamLine(body, b, *sb, k * (*d.nodes - 1));
    else if (d.kind == "adini-surface")
      plateGrid(body, b, *sb, k * ((*d.grid)[0] - 1), k * ((*d.grid)[1] - 1));
    else if (d.kind == "modal-mesh")
      modalMesh(body, b, d, r0, A0);
    else if (d.kind == "pose")
      rigid(body, b, *sb, r0, A0);
  }
  // The joints' points on this body (the ground's too).
  for (const JointSide& s : sides)
    if (s.body == body.name()) scene.addCell(VtkCell::Vertex, b, s.joint, {point(body, b, s.at)});
}

VtkScene::VtkScene(const spec::Model& model, const VtkSceneOptions& options) {
  if (options.segments_per_element < 1 || options.shape_segments < 4)
    throw std::invalid_argument("VtkScene: segments_per_element >= 1, shape_segments >= 4");
  Builder builder{*this, model, options, jointSides(model)};
  std::vector<spec::Issue> errors;
  model_ =
      compileSystem(model, errors, [&](const spec::Body* sb, Body& body) { builder(sb, body); });
  if (!model_) {
    std::string text = "the model does not compile:";
    for (const auto& e : errors)
      text += " " + (e.path.empty() ? "" : e.path + ": ") + e.message + ";";
    throw std::invalid_argument(text);
  }
  for (const auto& b : model_->bodies) body_names_.push_back(b->name());
  for (const auto& j : model.joints) joint_names_.push_back(j.name);
  // The reference: every point in the bodies' initial configuration.
  VecX q0, v0;
  initialState(*model_, q0, v0);
  reference_.resize(points_.size());
  Scratch s = scratch();
  for (size_t i = 0; i < points_.size(); ++i)
    position(points_[i], q0, v0, s, reference_[i], nullptr);
}

void VtkScene::addCell(VtkCell type, int body, int joint, const std::vector<int>& points) {
  cell_types_.push_back(type);
  cell_body_.push_back(body);
  cell_joint_.push_back(joint);
  connectivity_.insert(connectivity_.end(), points.begin(), points.end());
  offsets_.push_back(static_cast<long>(connectivity_.size()));
}

VtkScene::Scratch VtkScene::scratch() const {
  int n = 0;
  for (const Point& p : points_)
    n = std::max(n, static_cast<int>(model_->bodies[p.body]->markerCoordinates(p.marker).size()));
  return {MatX::Zero(3, n), MatX::Zero(3, n), VecX::Zero(n)};
}

void VtkScene::position(const Point& p, const VecX& q, const VecX& v, Scratch& s, Vec3& x,
                        Vec3* xdot) const {
  const Body& b = *model_->bodies[p.body];
  const auto qb = q.segment(b.offset(), b.size());
  const auto vb = v.segment(b.offset(), b.size());
  const std::vector<int>& deps = b.markerCoordinates(p.marker);
  const int n = static_cast<int>(deps.size());
  auto J = s.J.leftCols(n);
  b.kinematics(Quantity::Position, p.marker, qb, vb, x, J, s.Jv.leftCols(n));
  if (!xdot) return;
  auto vm = s.vm.head(n);
  gather(vb, deps, vm);
  *xdot = J * vm;
}

void VtkScene::evaluate(const VecX& q, const VecX& v, VtkPointValues& out) const {
  if (q.size() != model_->n || v.size() != model_->n)
    throw std::invalid_argument("VtkScene: a state of " + std::to_string(q.size()) + " and " +
                                std::to_string(v.size()) + " values, the model has " +
                                std::to_string(model_->n) + " coordinates");
  const size_t n = points_.size();
  out.position.resize(n);
  out.displacement.resize(n);
  out.velocity.resize(n);
  Scratch s = scratch();
  for (size_t i = 0; i < n; ++i) {
    position(points_[i], q, v, s, out.position[i], &out.velocity[i]);
    out.displacement[i] = out.position[i] - reference_[i];
  }
}

}  // namespace flexmbd::io
