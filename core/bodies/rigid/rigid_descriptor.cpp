#include "bodies/rigid/rigid_descriptor.h"

#include <cmath>

#include "bodies/rigid/rigid_body.h"
#include "bodies/spec_geometry.h"
#include "math/euler.h"

namespace flexmbd {

namespace {

// Inertia about the CM from the second-moment tensor S = int rho d d^T dV: I = tr(S) 1 - S.
Mat3 inertiaFromSecondMoment(const Mat3& S) { return S.trace() * Mat3::Identity() - S; }

// Mass properties of a rigid body given by its shape and density (body axes).
bool shapeMassProperties(const spec::Body& b, double& m, Mat3& J) {
  const double rho = *b.density;
  const spec::Shape& s = b.shape;
  if (s.type == "sphere") {
    m = rho * 4.0 / 3.0 * M_PI * std::pow(s.radius, 3);
    J = Mat3::Identity() * 0.4 * m * s.radius * s.radius;
  } else if (s.type == "box") {
    m = rho * s.size[0] * s.size[1] * s.size[2];
    const Vec3 d2 = specVec(s.size).cwiseAbs2();
    J = (Vec3(d2[1] + d2[2], d2[0] + d2[2], d2[0] + d2[1]) * (m / 12)).asDiagonal();
  } else if (s.type == "cylinder") {
    m = rho * M_PI * s.radius * s.radius * s.length;
    const double t = m * (3 * s.radius * s.radius + s.length * s.length) / 12;
    J = Vec3(t, t, 0.5 * m * s.radius * s.radius).asDiagonal();
  } else {
    return false;
  }
  return true;
}

std::unique_ptr<Body> makeRigid(const spec::Body& b, std::vector<spec::Issue>& errors) {
  RigidBodyData d;
  if (b.mass && b.inertia) {
    d.mass = *b.mass;
    d.inertia = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(b.inertia->data());
  } else if (b.density && !shapeMassProperties(b, d.mass, d.inertia)) {
    errors.push_back({b.path, "needs mass and inertia, or shape and density"});
    return nullptr;
  }
  d.r0 = specVec(b.position);
  d.p0 = Eigen::Vector4d(b.orientation[0], b.orientation[1], b.orientation[2], b.orientation[3]);
  d.v0 = specVec(b.velocity);
  d.omega0 = specVec(b.angular_velocity);
  return std::make_unique<RigidBody>(b.name, d);
}

// A beam or plate as one rigid body: CM at the centroid, axes = referenceFrame().
std::unique_ptr<Body> makeRigidContinuum(const spec::Body& b) {
  const Mat3 R = referenceFrame(b);
  const double rho = b.material.density;
  RigidBodyData d;
  Mat3 S;  // second-moment tensor about the CM, world axes
  if (b.type == spec::BodyType::Beam) {
    const Vec3 axis = specVec(b.to) - specVec(b.from);
    const double L = axis.norm();
    double A, Iy, Iz;
    sectionProperties(b.section, A, Iy, Iz);
    d.mass = rho * A * L;
    S = d.mass * L * L / 12 * R.col(0) * R.col(0).transpose() +
        rho * L * (Iy * R.col(2) * R.col(2).transpose() + Iz * R.col(1) * R.col(1).transpose());
    d.r0 = 0.5 * (specVec(b.from) + specVec(b.to));
  } else {
    const Vec3 u = specVec(b.u), v = specVec(b.v);
    const double area = u.cross(v).norm();
    d.mass = rho * area * b.thickness;
    S = d.mass / 12 *
        (u * u.transpose() + v * v.transpose() + b.thickness * b.thickness * R.col(2) *
                                                     R.col(2).transpose());
    d.r0 = specVec(b.origin) + 0.5 * (u + v);
  }
  d.inertia = R.transpose() * inertiaFromSecondMoment(S) * R;
  d.p0 = euler::fromMatrix(R);
  d.v0 = specVec(b.velocity);
  d.omega0 = specVec(b.angular_velocity);
  return std::make_unique<RigidBody>(b.name, d, "rigid");
}

std::unique_ptr<Body> make(const spec::Body& b, const BodyContext&,
                           std::vector<spec::Issue>& errors) {
  if (b.type == spec::BodyType::Rigid) return makeRigid(b, errors);
  return makeRigidContinuum(b);
}

// A rigid body by its shape (sent by the caller from the spec); a rigid beam by its end
// points on a line, a rigid plate by its corners on a 2 x 2 grid (body axes).
Drawing draw(const spec::Body& b, const Body& body) {
  Vec3 r;
  Eigen::Vector4d p;
  Drawing d = frameDrawing("pose", b, body, r, p);
  if (b.type == spec::BodyType::Beam) {
    d.node_points = {toBodyAxes(specVec(b.from), r, p), toBodyAxes(specVec(b.to), r, p)};
    d.line = std::vector<int>{0, 1};
  } else if (b.type == spec::BodyType::Plate) {
    const Vec3 o = specVec(b.origin), u = specVec(b.u), v = specVec(b.v);
    d.node_points = {toBodyAxes(o, r, p), toBodyAxes(o + u, r, p), toBodyAxes(o + v, r, p),
                     toBodyAxes(o + u + v, r, p)};
    d.grid = std::array<int, 2>{2, 2};
  }
  return d;
}

}  // namespace

Drawing frameDrawing(const std::string& kind, const spec::Body& b, const Body& body, Vec3& r,
                     Eigen::Vector4d& p) {
  VecX q(body.size()), v(body.size());
  body.initialState(q, v);
  body.framePose(q, r, p);
  Drawing d;
  d.kind = kind;
  d.pose_position = body.offset();
  d.pose_quaternion = body.offset() + 3;
  if (b.type == spec::BodyType::Beam)
    d.up = toBodyAxes(specVec(b.from) + specVec(b.up), r, p) - toBodyAxes(specVec(b.from), r, p);
  return d;
}

const FormulationDescriptor& rigidFormulation() {
  static const FormulationDescriptor d = [] {
    FormulationDescriptor f;
    f.name = "rigid";
    f.uses = {{spec::BodyType::Beam, {}}, {spec::BodyType::Plate, {}}};
    f.drawing = "pose";
    f.has_frame = true;
    f.make = make;
    f.draw = draw;
    f.deflection_check = DeflectionCheck::RigidBending;
    return f;
  }();
  return d;
}

}  // namespace flexmbd
