#include "constraints/joints.h"

namespace flexmbd {

namespace {

Vec3 worldAxisOfDof(const std::string& dof) {
  const char c = dof.back();
  return c == 'x' ? Vec3::UnitX() : c == 'y' ? Vec3::UnitY() : Vec3::UnitZ();
}

// Completes z to a right-handed orthonormal frame [x y z].
Mat3 frameFromAxis(Vec3 z) {
  z.normalize();
  const Vec3 helper = std::abs(z.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 x = (helper - helper.dot(z) * z).normalized();
  Mat3 R;
  R << x, z.cross(x), z;
  return R;
}

ConstraintRow dot1(Quantity on_a, Quantity on_b) {
  ConstraintRow r;
  r.kind = RowKind::Dot1;
  r.axis_a = on_a;
  r.axis_b = on_b;
  return r;
}

ConstraintRow dot2(Quantity on_b, double c0 = 0.0) {
  ConstraintRow r;
  r.kind = RowKind::Dot2;
  r.axis_b = on_b;
  r.offset = c0;
  return r;
}

// Throws when a row needs a frame axis that its body does not define.
void checkAxes(const std::string& type, const std::vector<ConstraintRow>& rows, const Body& a,
               const Body& b) {
  auto has = [](const Body& body, Quantity q) {
    return q == Quantity::Position || q == Quantity::AxisX || body.frameAxes() == 3;
  };
  for (const auto& r : rows) {
    bool ok = true;
    if (r.kind == RowKind::Dot1) ok = has(a, r.axis_a) && has(b, r.axis_b);
    if (r.kind == RowKind::Dot2) ok = has(b, r.axis_b);
    if (r.kind == RowKind::Angle) ok = has(b, Quantity::AxisY);
    if (r.kind == RowKind::Dot1 && a.frameAxes() == 1 && b.frameAxes() == 1) ok = false;
    if (!ok)
      throw std::invalid_argument(
          "a " + type + " joint needs a body frame on '" +
          (a.frameAxes() == 1 ? a.name() : b.name()) + "', and an " +
          (a.frameAxes() == 1 ? a.formulation() : b.formulation()) +
          " point has only its tangent (use spherical, or fixed to a body with a frame)");
  }
}

}  // namespace

Mat3 jointFrame(const spec::Joint& joint, const Vec3* tangent) {
  using spec::JointType;
  if (joint.type == JointType::Fixed && tangent) {
    const Mat3 R = frameFromAxis(*tangent);  // z = tangent
    Mat3 F;
    F << R.col(2), R.col(0), R.col(1);
    return F;
  }
  switch (joint.type) {
    case JointType::Revolute:
    case JointType::Prismatic:
    case JointType::Cylindrical:
      return frameFromAxis(Vec3(joint.axis[0], joint.axis[1], joint.axis[2]));
    case JointType::Motion:
      return frameFromAxis(worldAxisOfDof(joint.dof));
    default:
      return Mat3::Identity();
  }
}

std::unique_ptr<Constraint> makeJoint(const spec::Joint& joint, Body* a, int marker_a, Body* b,
                                      int marker_b, double c0) {
  using Q = Quantity;
  using spec::JointType;
  std::vector<ConstraintRow> rows;
  const ConstraintRow point;  // RowKind::Point
  std::string type;
  switch (joint.type) {
    case JointType::Spherical:
      type = "spherical";
      rows = {point};
      break;
    case JointType::Revolute:
      type = "revolute";
      rows = {point, dot1(Q::AxisX, Q::AxisZ), dot1(Q::AxisY, Q::AxisZ)};
      break;
    case JointType::Cylindrical:
      type = "cylindrical";
      rows = {dot1(Q::AxisX, Q::AxisZ), dot1(Q::AxisY, Q::AxisZ), dot2(Q::AxisX), dot2(Q::AxisY)};
      break;
    case JointType::Prismatic:
      type = "prismatic";
      rows = {dot1(Q::AxisX, Q::AxisZ), dot1(Q::AxisY, Q::AxisZ), dot2(Q::AxisX), dot2(Q::AxisY),
              dot1(Q::AxisX, Q::AxisY)};
      break;
    case JointType::Fixed:
      type = "fixed";
      // A cable has only its tangent: clamp its direction against the other frame's y, z.
      if (a->frameAxes() == 1 && b->frameAxes() == 3)
        rows = {point, dot1(Q::AxisX, Q::AxisY), dot1(Q::AxisX, Q::AxisZ)};
      else if (a->frameAxes() == 3 && b->frameAxes() == 1)
        rows = {point, dot1(Q::AxisY, Q::AxisX), dot1(Q::AxisZ, Q::AxisX)};
      // A director frame (ANCF beam) can shear against its tangent: clamp the tangent's
      // direction and the twist, and leave the shear to the element.
      else if (a->shearableFrame())
        rows = {point, dot1(Q::AxisX, Q::AxisY), dot1(Q::AxisX, Q::AxisZ), dot1(Q::AxisY, Q::AxisZ)};
      else if (b->shearableFrame())
        rows = {point, dot1(Q::AxisY, Q::AxisX), dot1(Q::AxisZ, Q::AxisX), dot1(Q::AxisY, Q::AxisZ)};
      else
        rows = {point, dot1(Q::AxisX, Q::AxisY), dot1(Q::AxisY, Q::AxisZ),
                dot1(Q::AxisZ, Q::AxisX)};
      break;
    case JointType::Motion: {
      type = "motion";
      ConstraintRow r;
      if (joint.dof.size() == 2) {
        r.kind = RowKind::Angle;
      } else {
        r = dot2(Q::AxisZ, c0);
      }
      r.drive.emplace(joint.value.text);
      rows = {r};
      break;
    }
  }
  checkAxes(type, rows, *a, *b);
  return std::make_unique<Constraint>(joint.name, type, a, marker_a, b, marker_b, std::move(rows));
}

}  // namespace flexmbd
