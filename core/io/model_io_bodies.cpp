// The body definitions of the model format (interfaces.md 1.1): rigid, beam, plate, and the
// shapes, sections, materials and formulations they are made of.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "bodies/registry.h"
#include "io/model_io_tables.h"

namespace flexmbd::io::detail {

using spec::Body;

namespace {

// Relative slack of the symmetry and triangle-inequality checks of inertia.
constexpr double kInertiaSlack = 1e-9;
// Allowed distance of a quaternion's norm from 1.
constexpr double kUnitSlack = 1e-6;

double norm(const spec::Vec3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }
spec::Vec3 minus(const spec::Vec3& a, const spec::Vec3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
spec::Vec3 cross(const spec::Vec3& a, const spec::Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
// True when a and b (both nonzero) point along the same line.
bool parallel(const spec::Vec3& a, const spec::Vec3& b) {
  return norm(cross(a, b)) <= 1e-9 * norm(a) * norm(b);
}

// Inertia: 3 principal moments or a 9-number row-major tensor, returned as the tensor.
std::optional<std::array<double, 9>> readInertia(const Json& v, const std::string& path,
                                                 Issues& issues) {
  const auto values = readNumbers(v, path, {3, 9}, anyNumber(), issues);
  if (!values) return std::nullopt;
  std::array<double, 9> I{};
  if (values->size() == 3) {
    for (int i = 0; i < 3; ++i) I[4 * i] = (*values)[i];
  } else {
    std::copy(values->begin(), values->end(), I.begin());
  }
  // Symmetry, within a relative slack (the stored tensor is symmetrized).
  Eigen::Matrix3d J = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(I.data());
  const double scale = J.cwiseAbs().maxCoeff();
  if ((J - J.transpose()).cwiseAbs().maxCoeff() > kInertiaSlack * scale) {
    issues.push_back({path, "must be symmetric"});
    return std::nullopt;
  }
  J = 0.5 * (J + J.transpose());
  // Principal moments: positive, and each at most the sum of the other two.
  const Eigen::Vector3d m =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(J, Eigen::EigenvaluesOnly).eigenvalues();
  if (m.minCoeff() <= 0.0) {
    issues.push_back({path, values->size() == 3 ? "principal moments must be > 0"
                                                : "must be positive definite"});
    return std::nullopt;
  }
  if (m.maxCoeff() > m.sum() - m.maxCoeff() + kInertiaSlack * m.sum()) {
    issues.push_back({path, "principal moments violate the triangle inequality"});
    return std::nullopt;
  }
  Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(I.data()) = J;
  return I;
}

// Orientation: a unit quaternion [w, x, y, z], normalized when within kUnitSlack of unit.
std::optional<spec::Quat> readQuaternion(const Json& v, const std::string& path, Issues& issues) {
  const auto values = readNumbers(v, path, {4}, anyNumber(), issues);
  if (!values) return std::nullopt;
  double n = 0.0;
  for (double c : *values) n += c * c;
  n = std::sqrt(n);
  if (n == 0.0) {
    issues.push_back({path, "must be nonzero"});
    return std::nullopt;
  }
  if (std::abs(n - 1.0) > kUnitSlack) {
    issues.push_back({path, "must be a unit quaternion (norm " + formatNumber(n) + ")"});
    return std::nullopt;
  }
  return spec::Quat{(*values)[0] / n, (*values)[1] / n, (*values)[2] / n, (*values)[3] / n};
}

Field<Body> inertiaField() {
  FieldInfo fi{"inertia", "array of 3 or 9 numbers", false, "", "", ""};
  fi.constraint =
      "about the CM in body axes: principal moments, or a row-major symmetric positive definite "
      "tensor; moments satisfy the triangle inequality";
  return {fi, [](ObjectReader& r, Body& b) {
            if (const Json* v = r.take("inertia", kOptional)) {
              if (auto I = readInertia(*v, r.pathOf("inertia"), r.issues())) b.inertia = *I;
            }
          }};
}

Field<Body> orientationField() {
  FieldInfo fi{"orientation", "array of 4 numbers", false, "", "[1, 0, 0, 0]", ""};
  fi.constraint = "unit quaternion [w, x, y, z]";
  return {fi, [](ObjectReader& r, Body& b) {
            if (const Json* v = r.take("orientation", kOptional)) {
              if (auto q = readQuaternion(*v, r.pathOf("orientation"), r.issues()))
                b.orientation = *q;
            }
          }};
}

// A body's name: also reserved against "ground", which always exists.
Field<Body> bodyName() {
  Field<Body> field = name<Body>();
  const auto read = field.read;
  field.info.constraint += "; not 'ground'";
  field.read = [read](ObjectReader& r, Body& b) {
    read(r, b);
    if (b.name == "ground") r.error("", "the name 'ground' is reserved");
  };
  return field;
}

// A nested object of several kinds (a shape, a section).
template <class M>
Field<Body> kindObject(const std::string& key, M Body::*member, const Kinds<M>& (*kinds)(),
                       const std::string& definition, Need need) {
  FieldInfo fi{key, "object", need == kRequired, "", "", definition};
  return {fi, [=](ObjectReader& r, Body& b) {
            if (const Json* v = r.take(key, need))
              readKind(*v, r.pathOf(key), kinds(), b.*member, r.issues());
          }};
}

// Rigid: mass and inertia given (a density is then unused), or computed from the shape and
// a density.
void checkRigid(ObjectReader& r, Body&) {
  const bool mass = r.has("mass"), inertia = r.has("inertia");
  const bool shape = r.has("shape"), density = r.has("density");
  if (mass && inertia) return;
  if (!mass && !inertia && shape && density) return;
  std::string detail;
  if (mass != inertia) {
    detail = std::string(": give both mass and inertia (") + (mass ? "inertia" : "mass") +
             " is missing), or neither";
  } else if (shape != density) {
    detail = shape ? " (density is missing)" : " (shape is missing)";
  }
  r.error("", "needs mass and inertia, or shape and density" + detail);
}

// Beam: a nonzero length, and `up` not along it.
void checkBeam(ObjectReader& r, Body& b) {
  if (r.failed("from") || r.failed("to") || r.failed("up")) return;
  const spec::Vec3 axis = minus(b.to, b.from);
  if (norm(axis) == 0.0) {
    r.error("to", "must differ from 'from'");
  } else if (parallel(b.up, axis)) {
    r.error("up", std::string("must not be parallel to to - from") +
                      (r.has("up") ? "" : " (the default up is [0, 0, 1]; give another)"));
  }
}

// Plate: u and v span a plane.
void checkPlate(ObjectReader& r, Body& b) {
  if (r.failed("u") || r.failed("v")) return;
  if (parallel(b.u, b.v)) r.error("v", "must not be parallel to u");
}

// Box edges: three lengths > 0.
Field<spec::Shape> boxSize() {
  FieldInfo fi{"size", "array of 3 numbers", true, "", "", ""};
  fi.constraint = "each > 0; full edge lengths along body x, y, z";
  return {fi, [](ObjectReader& r, spec::Shape& s) {
            if (auto v = r.numbers("size", {3}, positive(), kRequired))
              s.size = {(*v)[0], (*v)[1], (*v)[2]};
          }};
}

Kind<Body> bodyKind(const std::string& name, spec::BodyType type, Table<Body> fields,
                    std::function<void(ObjectReader&, Body&)> check) {
  return {name, [type](Body& b) { b.type = type; }, std::move(fields), std::move(check)};
}

// A kind stored as its name in a string member (shape types, section shapes).
template <class T>
Kind<T> named(const std::string& name, std::string T::*member, Table<T> fields) {
  return {name, [name, member](T& out) { out.*member = name; }, std::move(fields), nullptr};
}

Table<Body> rigidFields() {
  return {
      number("mass", &Body::mass, positive()),
      inertiaField(),
      vec3("position", &Body::position),
      orientationField(),
      vec3("velocity", &Body::velocity),
      vec3("angular_velocity", &Body::angular_velocity),
      kindObject("shape", &Body::shape, shapeKinds, "shape", kOptional),
      number("density", &Body::density, positive()),
  };
}

Table<Body> beamFields() {
  return {
      vec3("from", &Body::from, kRequired),
      vec3("to", &Body::to, kRequired),
      vec3("up", &Body::up, kOptional, true),
      kindObject("section", &Body::section, sectionKinds, "section", kRequired),
      object("material", &Body::material, materialTable, "material", kRequired),
      object("formulation", &Body::formulation, beamFormulationTable, "beam formulation"),
      vec3("velocity", &Body::velocity),
      vec3("angular_velocity", &Body::angular_velocity),
  };
}

Table<Body> plateFields() {
  return {
      vec3("origin", &Body::origin, kRequired),
      vec3("u", &Body::u, kRequired, true),
      vec3("v", &Body::v, kRequired, true),
      number("thickness", &Body::thickness, positive(), kRequired),
      object("material", &Body::material, materialTable, "material", kRequired),
      object("formulation", &Body::formulation, plateFormulationTable, "plate formulation"),
      vec3("velocity", &Body::velocity),
      vec3("angular_velocity", &Body::angular_velocity),
  };
}

}  // namespace

const Kinds<Body>& bodyKinds() {
  using spec::BodyType;
  static const Kinds<Body> kinds{"body",
                                 {bodyName()},
                                 {
                                     bodyKind("rigid", BodyType::Rigid, rigidFields(), checkRigid),
                                     bodyKind("beam", BodyType::Beam, beamFields(), checkBeam),
                                     bodyKind("plate", BodyType::Plate, plateFields(), checkPlate),
                                 }};
  return kinds;
}

const Kinds<spec::Shape>& shapeKinds() {
  using spec::Shape;
  static const Kinds<Shape> kinds = [] {
    const auto radius = number("radius", &Shape::radius, positive(), kRequired);
    return Kinds<Shape>{
        "shape",
        {},
        {
            named("sphere", &Shape::type, {radius}),
            named("box", &Shape::type, {boxSize()}),
            named("cylinder", &Shape::type,
                  {radius, number("length", &Shape::length, positive(), kRequired)}),
        }};
  }();
  return kinds;
}

// Chosen by "shape"; a section with "area" and no "shape" is explicit.
const Kinds<spec::Section>& sectionKinds() {
  using spec::Section;
  static const Kinds<Section> kinds{
      "section",
      {},
      {
          named("rectangle", &Section::shape,
                {number("width", &Section::width, positive(), kRequired),
                 number("height", &Section::height, positive(), kRequired)}),
          named("circle", &Section::shape,
                {number("diameter", &Section::diameter, positive(), kRequired)}),
          named("explicit", &Section::shape,
                {number("area", &Section::area, positive(), kRequired),
                 number("Iy", &Section::Iy, positive(), kRequired),
                 number("Iz", &Section::Iz, positive(), kRequired),
                 number("J", &Section::J, positive(), kRequired)}),
      },
      "shape",
      "explicit",
      "area"};
  return kinds;
}

const Table<spec::Material>& materialTable() {
  using spec::Material;
  static const Table<Material> table{
      number("density", &Material::density, positive(), kRequired),
      number("youngs_modulus", &Material::youngs_modulus, positive(), kRequired),
      number("poisson_ratio", &Material::poisson_ratio, Limits{0.0, 0.5, false, true, ""}),
      object("damping", &Material::damping, dampingTable, "damping"),
  };
  return table;
}

const Table<spec::Damping>& dampingTable() {
  using spec::Damping;
  static const Table<Damping> table{
      number("stiffness_proportional", &Damping::stiffness_proportional, nonNegative()),
      number("mass_proportional", &Damping::mass_proportional, nonNegative()),
  };
  return table;
}

namespace {

// The type (a formulation that applies to bodies of type `t`) and, of `keys`, those that some
// of these formulations read (bodies/registry.h), in the order of `keys`.
Table<spec::Formulation> formulationTable(spec::BodyType t, Table<spec::Formulation> keys) {
  Table<spec::Formulation> table{
      choice("type", &spec::Formulation::type, formulationNames(t), kRequired)};
  for (auto& field : keys) {
    for (const FormulationDescriptor* f : formulations())
      if (f->reads(t, field.info.key)) {
        table.push_back(std::move(field));
        break;
      }
  }
  return table;
}

}  // namespace

const Table<spec::Formulation>& beamFormulationTable() {
  using spec::Formulation;
  static const Table<Formulation> table = formulationTable(
      spec::BodyType::Beam,
      {
          integer("elements", &Formulation::elements, atLeast(1)),
          integer("modes", &Formulation::modes, nonNegative()),
          integer("fe_elements", &Formulation::fe_elements, atLeast(1)),
          choice("mode_set", &Formulation::mode_set, {"free", "craig-bampton"}),
          boolean("geometric_stiffening", &Formulation::geometric_stiffening),
          text("modes_file", &Formulation::modes_file, kOptional, false),
      });
  return table;
}

const Table<spec::Formulation>& plateFormulationTable() {
  using spec::Formulation;
  static const Table<Formulation> table = formulationTable(
      spec::BodyType::Plate,
      {
          intPair("elements", &Formulation::elements_uv, atLeast(1)),
          intPair("fe_elements", &Formulation::fe_elements_uv, atLeast(1)),
          integer("modes", &Formulation::modes, nonNegative()),
          choice("mode_set", &Formulation::mode_set, {"free", "craig-bampton"}),
      });
  return table;
}

}  // namespace flexmbd::io::detail
