#include "model/compile.h"

#include <stdexcept>

#include "bodies/ground.h"
#include "bodies/registry.h"
#include "constraints/joints.h"
#include "forces/pair_kinematics.h"
#include "math/euler.h"
#include "util/stop.h"

namespace flexmbd {

namespace {

Vec3 vec(const spec::Vec3& a) { return Vec3(a[0], a[1], a[2]); }

const spec::Body* findBody(const spec::Model& model, const std::string& name) {
  for (const auto& b : model.bodies)
    if (b.name == name) return &b;
  return nullptr;
}

// The elements while they are built (markers are added to the bodies); then frozen.
struct Builder {
  std::vector<std::unique_ptr<Body>> bodies;
  std::vector<std::unique_ptr<Constraint>> constraints;
  std::vector<std::unique_ptr<ForceElement>> forces;

  Body* body(const std::string& name) {
    for (auto& b : bodies)
      if (b->name() == name) return b.get();
    throw std::invalid_argument("unknown body '" + name + "'");
  }
};

// Adds a marker for `p` on its body (frame: world axes at t = 0); returns its id, sets `body`.
int addPointMarker(Builder& s, const spec::Model& model, const spec::PointRef& p, Body*& body) {
  body = s.body(p.body);
  return body->addMarker(resolvePoint(model, p, Mat3::Identity(), nullptr));
}

// Unit tangent at t = 0 when `p` is on a beam whose markers carry only that axis (a cable:
// frameAxes() == 1), else nullptr.
const Vec3* tangentOnlyFrame(Builder& s, const spec::Model& model, const spec::PointRef& p,
                             Vec3& out) {
  const spec::Body* b = findBody(model, p.body);
  if (!b || b->type != spec::BodyType::Beam || s.body(p.body)->frameAxes() != 1) return nullptr;
  out = (vec(b->to) - vec(b->from)).normalized();
  return &out;
}

// A gear or coupler: markers at each related joint's points, in that joint's frame.
void addCoupling(Builder& s, const spec::Model& model, const spec::Joint& j) {
  std::vector<CoupledJoint> related;
  for (const std::string& name : j.joints) {
    const spec::Joint* other = nullptr;
    for (const auto& o : model.joints)
      if (o.name == name) other = &o;
    if (!other) throw std::invalid_argument("names no joint: '" + name + "'");
    const Mat3 R = jointFrame(*other);
    const MarkerSpec ma = resolvePoint(model, other->a, R, nullptr);
    const MarkerSpec mb = resolvePoint(model, other->b, R, &ma.p_W);
    Body* a = s.body(other->a.body);
    Body* b = s.body(other->b.body);
    related.push_back({name, other->type, a, a->addMarker(ma), b, b->addMarker(mb),
                       R.col(2).dot(ma.p_W - mb.p_W)});
  }
  s.constraints.push_back(makeCoupling(j, related));
}

void addJoint(Builder& s, const spec::Model& model, const spec::Joint& j) {
  if (j.type == spec::JointType::Gear || j.type == spec::JointType::Coupler)
    return addCoupling(s, model, j);
  Vec3 tangent;
  const Vec3* t = tangentOnlyFrame(s, model, j.a, tangent);
  if (!t) t = tangentOnlyFrame(s, model, j.b, tangent);
  const Mat3 R = jointFrame(j, t);
  const MarkerSpec ma = resolvePoint(model, j.a, R, nullptr);
  const MarkerSpec mb = resolvePoint(model, j.b, R, &ma.p_W);
  Body* a = s.body(j.a.body);
  Body* b = s.body(j.b.body);
  const int ia = a->addMarker(ma);
  const int ib = b->addMarker(mb);
  const double c0 = R.col(2).dot(ma.p_W - mb.p_W);
  const double length = j.length ? *j.length : (ma.p_W - mb.p_W).norm();
  if (j.type == spec::JointType::Distance && (ma.p_W - mb.p_W).norm() < 1e-9)
    throw std::invalid_argument(
        "a and b coincide at t = 0: give b the point at the rod's other end (or use a "
        "spherical joint)");
  s.constraints.push_back(makeJoint(j, a, ia, b, ib, c0, length));
}

// A point force's or torque's value with the sensors it reads: a marker at each sensor's
// point (one per sensor, however many of its components the value uses).
SensedValue sensedValue(Builder& s, const spec::Model& model, const spec::Expr& value) {
  SensedValue out{value.text, {}, {}};
  std::vector<const spec::Sensor*> read;  // the sensor of each point
  for (const std::string& name : Expression::names(value.text)) {
    const spec::Sensor* sensor = nullptr;
    int component = 0;
    const std::string problem = sensorVariable(model, name, &sensor, &component);
    if (!problem.empty()) throw std::invalid_argument("value: " + problem);
    int point = 0;
    while (point < static_cast<int>(read.size()) && read[point] != sensor) ++point;
    if (point == static_cast<int>(read.size())) {
      Body* body = nullptr;
      const int marker = addPointMarker(s, model, sensor->at, body);
      read.push_back(sensor);
      out.points.push_back({{body, marker}, sensor->type == spec::SensorType::Velocity});
    }
    out.variables.push_back({name, point, component});
  }
  return out;
}

void addForce(Builder& s, const spec::Model& model, const spec::Force& f) {
  Body* ground = s.bodies[0].get();
  switch (f.type) {
    case spec::ForceType::PointForce: {
      Body* a = nullptr;
      const int m = addPointMarker(s, model, f.at, a);
      s.forces.push_back(makePointForce(f.name, a, m, vec(f.direction),
                                        sensedValue(s, model, f.value), ground));
      break;
    }
    case spec::ForceType::Torque: {
      Body* a = nullptr;
      const int m = addPointMarker(s, model, f.at, a);
      s.forces.push_back(
          makeTorque(f.name, a, m, vec(f.axis), sensedValue(s, model, f.value), ground));
      break;
    }
    case spec::ForceType::SpringDamper: {
      const MarkerSpec ma = resolvePoint(model, f.a, Mat3::Identity(), nullptr);
      const MarkerSpec mb = resolvePoint(model, f.b, Mat3::Identity(), nullptr);
      Body* a = s.body(f.a.body);
      Body* b = s.body(f.b.body);
      const double l0 = f.free_length ? *f.free_length : (ma.p_W - mb.p_W).norm();
      s.forces.push_back(makeSpringDamper(f.name, a, a->addMarker(ma), b, b->addMarker(mb), f.stiffness,
                                  f.damping, l0));
      break;
    }
    case spec::ForceType::RotationalSpringDamper: {
      // Both markers: z = the axis at t = 0; a ground point left out is a's point.
      const Mat3 R = frameFromAxis(vec(f.axis));
      const MarkerSpec ma = resolvePoint(model, f.a, R, nullptr);
      const MarkerSpec mb = resolvePoint(model, f.b, R, &ma.p_W);
      Body* a = s.body(f.a.body);
      Body* b = s.body(f.b.body);
      s.forces.push_back(makeRotationalSpringDamper(f.name, a, a->addMarker(ma), b,
                                                    b->addMarker(mb), f.stiffness, f.damping,
                                                    f.free_angle));
      break;
    }
    case spec::ForceType::Bushing: {
      // Both markers: the bushing frame at t = 0; the translations' offsets in that frame.
      const Eigen::Vector4d q(f.orientation[0], f.orientation[1], f.orientation[2],
                              f.orientation[3]);
      const Mat3 R = euler::A(q.normalized());
      const MarkerSpec ma = resolvePoint(model, f.a, R, nullptr);
      const MarkerSpec mb = resolvePoint(model, f.b, R, &ma.p_W);
      Body* a = s.body(f.a.body);
      Body* b = s.body(f.b.body);
      const Vec3 offset = R.transpose() * (mb.p_W - ma.p_W);
      s.forces.push_back(makeBushing(f.name, a, a->addMarker(ma), b, b->addMarker(mb),
                                     f.stiffness6, f.damping6, f.preload, offset));
      break;
    }
    case spec::ForceType::Contact: {
      // The plane's marker: z = the normal at t = 0 (a ground point left out: the origin).
      const MarkerSpec ma = resolvePoint(model, f.a, Mat3::Identity(), nullptr);
      const MarkerSpec mb = resolvePoint(model, f.b, frameFromAxis(vec(f.normal)), nullptr);
      Body* a = s.body(f.a.body);
      Body* b = s.body(f.b.body);
      s.forces.push_back(makeContact(f.name, a, a->addMarker(ma), b, b->addMarker(mb), f.radius,
                                     f.stiffness, f.exponent, f.damping, f.friction,
                                     f.friction_velocity));
      break;
    }
  }
}

// Whether a joint uses the orientation of its marker on side a (`side_a`) or b: not a
// spherical or distance joint (positions only), nor side a of an inline, an inplane or a
// translational motion (a's point against b's axes).
bool jointUsesOrientation(const spec::Joint& j, bool side_a) {
  using spec::JointType;
  switch (j.type) {
    case JointType::Spherical:
    case JointType::Distance:
    case JointType::Gear:     // relates other joints' points, none of its own
    case JointType::Coupler:
      return false;
    case JointType::Inline:
    case JointType::Inplane:
      return !side_a;
    case JointType::Motion:
      return !side_a || j.dof.size() == 2;  // "rx": a's axes too
    default:
      return true;
  }
}

// Whether a force uses the orientation of its marker at `p` (one of its points): torques,
// rotational springs and bushings do; a contact on the plane's side (its normal), and on the
// sphere's side under friction (the sphere's spin); point forces and springs do not.
bool forceUsesOrientation(const spec::Force& f, const spec::PointRef& p) {
  using spec::ForceType;
  switch (f.type) {
    case ForceType::PointForce:
    case ForceType::SpringDamper:
      return false;
    case ForceType::Contact:
      return &p == &f.b || f.friction > 0;
    default:
      return true;
  }
}

// Where joints and forces attach to body `name`: (s, 0) on beams, (u, v) on plates, and
// whether the element there uses the marker's orientation.
BodyContext contextOf(const spec::Model& model, const spec::Body& body) {
  BodyContext c;
  const auto add = [&](const spec::PointRef& p, bool rotations) {
    if (p.body != body.name) return;
    if (p.s) c.attachments.push_back({{*p.s, 0.0}, rotations});
    if (p.uv) c.attachments.push_back({*p.uv, rotations});
  };
  for (const auto& j : model.joints)
    add(j.a, jointUsesOrientation(j, true)), add(j.b, jointUsesOrientation(j, false));
  for (const auto& f : model.forces)
    for (const spec::PointRef* p : {&f.at, &f.a, &f.b}) add(*p, forceUsesOrientation(f, *p));
  return c;
}

std::vector<int> range(int start, int count) {
  std::vector<int> r(count);
  for (int i = 0; i < count; ++i) r[i] = start + i;
  return r;
}
// Global indices of a body's local coordinates.
std::vector<int> global(const Body& b, const std::vector<int>& local) {
  std::vector<int> r(local.size());
  for (size_t i = 0; i < local.size(); ++i) r[i] = b.offset() + local[i];
  return r;
}
// Global indices of an element's columns: its sides' marker coordinates in order.
template <class E>
std::vector<int> columns(const E& e) {
  std::vector<int> r;
  for (int s = 0; s < e.sideCount(); ++s) {
    const auto g = global(e.sideBody(s), e.sideDeps(s));
    r.insert(r.end(), g.begin(), g.end());
  }
  return r;
}

// Pattern blocks: body (n_b x n_b), joint Phi_q (rows x n_ab) and transpose, joint Hessian
// (n_ab x n_ab), intrinsic Phi_q and transpose, force Jacobian (n_ab x n_ab).
void declarePattern(Model& m) {
  m.pattern = SparsePattern(m.n + m.m);
  SparsePattern& P = m.pattern;
  for (size_t i = 0; i < m.bodies.size(); ++i) {
    const Body& b = *m.bodies[i];
    std::vector<int> ids;
    for (const auto& idx : b.matrixBlocks())
      ids.push_back(P.addBlock(global(b, idx), global(b, idx)));
    m.body_blocks.push_back(std::move(ids));
    const auto rows = range(m.n + m.body_row[i], b.intrinsicRows());
    m.intr_J.push_back(P.addBlock(rows, range(b.offset(), b.size())));
    m.intr_JT.push_back(P.addBlock(range(b.offset(), b.size()), rows));
  }
  for (size_t j = 0; j < m.constraints.size(); ++j) {
    const Constraint& c = *m.constraints[j];
    const auto cols = columns(c);
    const auto rows = range(m.n + m.joint_row[j], c.rows());
    m.joint_J.push_back(P.addBlock(rows, cols));
    m.joint_JT.push_back(P.addBlock(cols, rows));
    m.joint_H.push_back(P.addBlock(cols, cols));
    for (int r : rows) m.joint_diag.push_back(P.addBlock({r}, {r}));
  }
  for (const auto& f : m.forces) {
    const auto cols = columns(*f);
    m.force_block.push_back(P.addBlock(cols, cols));
  }
  P.finalize();
}

// Coordinates: bodies in order. Constraint rows: joints, then intrinsic rows. Moves the
// elements into the model (from here on const) and declares the pattern.
void freeze(Builder& s, Model& m) {
  for (auto& b : s.bodies) {
    b->setOffset(m.n);
    m.body_offset.push_back(m.n);
    m.n += b->size();
  }
  for (auto& c : s.constraints) {
    m.joint_row.push_back(m.m);
    m.m += c->rows();
  }
  m.joint_rows = m.m;
  for (auto& b : s.bodies) {
    m.body_row.push_back(m.m);
    m.m += b->intrinsicRows();
  }
  for (auto& b : s.bodies) m.bodies.push_back(std::move(b));
  for (auto& c : s.constraints) m.constraints.push_back(std::move(c));
  for (auto& f : s.forces) m.forces.push_back(std::move(f));
  declarePattern(m);
  m.scale = VecX::Zero(m.n);
  for (const auto& b : m.bodies) b->coordinateScale(m.scale.segment(b->offset(), b->size()));
}

}  // namespace

MarkerSpec resolvePoint(const spec::Model& model, const spec::PointRef& p, const Mat3& frame,
                        const Vec3* coincident) {
  MarkerSpec m;
  m.R_W = frame;
  m.p_W = coincident ? *coincident : Vec3::Zero();
  const spec::Body* b = findBody(model, p.body);
  if (!b) {  // ground: world point, else the origin or the coincident point
    if (p.point) m.p_W = vec(*p.point);
    return m;
  }
  switch (b->type) {
    case spec::BodyType::Rigid: {
      const Eigen::Vector4d q(b->orientation[0], b->orientation[1], b->orientation[2],
                              b->orientation[3]);
      if (p.point) m.p_W = vec(b->position) + euler::A(q.normalized()) * vec(*p.point);
      else if (!coincident) m.p_W = vec(b->position);
      break;
    }
    case spec::BodyType::Beam:
      if (p.s) {
        m.s = *p.s;
        m.p_W = vec(b->from) + *p.s * (vec(b->to) - vec(b->from));
      }
      break;
    case spec::BodyType::Plate:
      if (p.uv) {
        m.u = (*p.uv)[0];
        m.v = (*p.uv)[1];
        m.p_W = vec(b->origin) + m.u * vec(b->u) + m.v * vec(b->v);
      }
      break;
  }
  return m;
}

std::shared_ptr<const Model> compileSystem(const spec::Model& model,
                                           std::vector<spec::Issue>& errors) {
  return compileSystem(model, errors, MarkerHook());
}

std::shared_ptr<const Model> compileSystem(const spec::Model& model,
                                           std::vector<spec::Issue>& errors,
                                           const MarkerHook& hook) {
  Builder s;
  s.bodies.push_back(std::make_unique<Ground>());
  const size_t before = errors.size();
  for (const auto& b : model.bodies) {
    checkStop();
    if (auto body = makeBody(b, contextOf(model, b), errors)) s.bodies.push_back(std::move(body));
  }
  if (errors.size() > before) return nullptr;
  // Joints and forces: bad expressions and points are reported, all of them.
  for (const auto& j : model.joints) {
    try {
      addJoint(s, model, j);
    } catch (const Stopped&) {
      throw;
    } catch (const std::exception& e) {
      errors.push_back({j.path, e.what()});
    }
  }
  for (const auto& f : model.forces) {
    try {
      addForce(s, model, f);
    } catch (const Stopped&) {
      throw;
    } catch (const std::exception& e) {
      errors.push_back({f.path, e.what()});
    }
  }
  if (errors.size() > before) return nullptr;
  auto out = std::make_shared<Model>();
  out->gravity = vec(model.gravity);
  // The sensors' points (position, velocity) are markers too.
  for (const auto& sp : model.sensors) {
    Body* body = nullptr;
    using T = spec::SensorType;
    const bool point = sp.type == T::Position || sp.type == T::Velocity;
    out->sensor_marker.push_back(point ? addPointMarker(s, model, sp.at, body) : -1);
  }
  // The caller's markers: body 0 is the ground, the others follow the spec's order.
  if (hook)
    for (size_t i = 0; i < s.bodies.size(); ++i)
      hook(i == 0 ? nullptr : &model.bodies[i - 1], *s.bodies[i]);
  freeze(s, *out);
  return out;
}

}  // namespace flexmbd
