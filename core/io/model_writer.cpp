// The model as JSON (model_writer.h): one writer per object type, keys in the order of the
// reader's tables (model_io.cpp, model_io_bodies.cpp, model_io_links.cpp).
#include "io/model_writer.h"

#include <charconv>

#include "io/model_io_tables.h"
#include "io/model_json.h"

namespace flexmbd::io {

namespace detail {

namespace {

// The name of the kind whose tag gives `item` its kind (`same` compares the tagged probe).
template <class T, class Same>
std::string kindName(const Kinds<T>& kinds, const T& item, Same same) {
  for (const auto& kind : kinds.kinds) {
    T probe;
    if (kind.tag) kind.tag(probe);
    if (same(probe, item)) return kind.name;
  }
  return "";
}

template <class T>
std::string typeName(const Kinds<T>& kinds, const T& item) {
  return kindName(kinds, item, [](const T& a, const T& b) { return a.type == b.type; });
}

template <std::size_t N>
Json array(const std::array<double, N>& v) {
  Json j = Json::array();
  for (double x : v) j.push_back(x);
  return j;
}

Json intPair(const std::array<int, 2>& v) { return Json::array({v[0], v[1]}); }

// A number as a number when the reader would store it with the same text, else the text.
Json expression(const spec::Expr& e) {
  double value = 0.0;
  const char* end = e.text.data() + e.text.size();
  const auto parsed = std::from_chars(e.text.data(), end, value);
  if (parsed.ec == std::errc() && parsed.ptr == end && formatNumber(value) == e.text) return value;
  return e.text;
}

template <class V>
void optional(Json& j, const char* key, const std::optional<V>& v) {
  if (v) j[key] = *v;
}

Json shapeJson(const spec::Shape& s) {
  Json j = Json::object();
  j["type"] = s.type;
  if (s.type == "sphere") j["radius"] = s.radius;
  if (s.type == "box") j["size"] = array(s.size);
  if (s.type == "cylinder") {
    j["radius"] = s.radius;
    j["length"] = s.length;
  }
  return j;
}

Json sectionJson(const spec::Section& s) {
  Json j = Json::object();
  j["shape"] = s.shape;
  if (s.shape == "rectangle") {
    j["width"] = s.width;
    j["height"] = s.height;
  } else if (s.shape == "circle") {
    j["diameter"] = s.diameter;
  } else {
    j["area"] = s.area;
    j["Iy"] = s.Iy;
    j["Iz"] = s.Iz;
    j["J"] = s.J;
  }
  return j;
}

Json materialJson(const spec::Material& m) {
  Json j = Json::object();
  j["density"] = m.density;
  j["youngs_modulus"] = m.youngs_modulus;
  j["poisson_ratio"] = m.poisson_ratio;
  j["damping"] = Json{{"stiffness_proportional", m.damping.stiffness_proportional},
                      {"mass_proportional", m.damping.mass_proportional}};
  return j;
}

Json beamFormulationJson(const spec::Formulation& f) {
  Json j = Json::object();
  j["type"] = f.type;
  j["elements"] = f.elements;
  j["modes"] = f.modes;
  j["fe_elements"] = f.fe_elements;
  j["mode_set"] = f.mode_set;
  j["geometric_stiffening"] = f.geometric_stiffening;
  if (!f.modes_file.empty()) j["modes_file"] = f.modes_file;
  return j;
}

Json plateFormulationJson(const spec::Formulation& f) {
  Json j = Json::object();
  j["type"] = f.type;
  j["elements"] = intPair(f.elements_uv);
  j["fe_elements"] = intPair(f.fe_elements_uv);
  j["modes"] = f.modes;
  j["mode_set"] = f.mode_set;
  return j;
}

void rigidKeys(const spec::Body& b, Json& j) {
  optional(j, "mass", b.mass);
  if (b.inertia) j["inertia"] = array(*b.inertia);
  j["position"] = array(b.position);
  j["orientation"] = array(b.orientation);
  j["velocity"] = array(b.velocity);
  j["angular_velocity"] = array(b.angular_velocity);
  if (!b.shape.type.empty()) j["shape"] = shapeJson(b.shape);
  optional(j, "density", b.density);
}

void beamKeys(const spec::Body& b, Json& j) {
  j["from"] = array(b.from);
  j["to"] = array(b.to);
  j["up"] = array(b.up);
  j["section"] = sectionJson(b.section);
  j["material"] = materialJson(b.material);
  j["formulation"] = beamFormulationJson(b.formulation);
  j["velocity"] = array(b.velocity);
  j["angular_velocity"] = array(b.angular_velocity);
}

void plateKeys(const spec::Body& b, Json& j) {
  j["origin"] = array(b.origin);
  j["u"] = array(b.u);
  j["v"] = array(b.v);
  j["thickness"] = b.thickness;
  j["material"] = materialJson(b.material);
  j["formulation"] = plateFormulationJson(b.formulation);
  j["velocity"] = array(b.velocity);
  j["angular_velocity"] = array(b.angular_velocity);
}

Json bodyJson(const spec::Body& b) {
  Json j = Json::object();
  j["name"] = b.name;
  j["type"] = typeName(bodyKinds(), b);
  switch (b.type) {
    case spec::BodyType::Rigid:
      rigidKeys(b, j);
      break;
    case spec::BodyType::Beam:
      beamKeys(b, j);
      break;
    case spec::BodyType::Plate:
      plateKeys(b, j);
      break;
  }
  return j;
}

Json pointJson(const spec::PointRef& p) {
  Json j = Json::object();
  j["body"] = p.body;
  optional(j, "s", p.s);
  if (p.uv) j["uv"] = array(*p.uv);
  if (p.point) j["point"] = array(*p.point);
  return j;
}

Json jointJson(const spec::Joint& joint) {
  using spec::JointType;
  Json j = Json::object();
  j["name"] = joint.name;
  j["type"] = typeName(jointKinds(), joint);
  const JointType t = joint.type;
  if (t == JointType::Gear || t == JointType::Coupler) {
    j["joints"] = joint.joints;
    if (t == JointType::Gear) j["ratio"] = joint.ratio;
    else j["coefficients"] = joint.coefficients;
    return j;
  }
  j["a"] = pointJson(joint.a);
  j["b"] = pointJson(joint.b);
  if (t == JointType::Revolute || t == JointType::Prismatic || t == JointType::Cylindrical ||
      t == JointType::Screw || t == JointType::Planar || t == JointType::Inline ||
      t == JointType::Inplane || t == JointType::ParallelAxes)
    j["axis"] = array(joint.axis);
  if (t == JointType::Universal || t == JointType::Perpendicular) {
    j["axis_a"] = array(joint.axis_a);
    j["axis_b"] = array(joint.axis_b);
  }
  if (t == JointType::Distance && joint.length) j["length"] = *joint.length;
  if (t == JointType::Screw) j["pitch"] = joint.pitch;
  if (t == JointType::Motion) {
    j["dof"] = joint.dof;
    j["value"] = expression(joint.value);
  }
  return j;
}

Json forceJson(const spec::Force& f) {
  using spec::ForceType;
  Json j = Json::object();
  j["name"] = f.name;
  j["type"] = typeName(forceKinds(), f);
  switch (f.type) {
    case ForceType::PointForce:
      j["at"] = pointJson(f.at);
      j["direction"] = array(f.direction);
      j["value"] = expression(f.value);
      break;
    case ForceType::Torque:
      j["at"] = pointJson(f.at);
      j["axis"] = array(f.axis);
      j["value"] = expression(f.value);
      break;
    case ForceType::SpringDamper:
      j["a"] = pointJson(f.a);
      j["b"] = pointJson(f.b);
      j["stiffness"] = f.stiffness;
      j["damping"] = f.damping;
      optional(j, "free_length", f.free_length);
      break;
    case ForceType::RotationalSpringDamper:
      j["a"] = pointJson(f.a);
      j["b"] = pointJson(f.b);
      j["axis"] = array(f.axis);
      j["stiffness"] = f.stiffness;
      j["damping"] = f.damping;
      j["free_angle"] = f.free_angle;
      break;
    case ForceType::Bushing:
      j["a"] = pointJson(f.a);
      j["b"] = pointJson(f.b);
      j["stiffness"] = array(f.stiffness6);
      j["damping"] = array(f.damping6);
      j["preload"] = array(f.preload);
      j["orientation"] = array(f.orientation);
      break;
    case ForceType::Contact:
      j["a"] = pointJson(f.a);
      j["radius"] = f.radius;
      j["b"] = pointJson(f.b);
      j["normal"] = array(f.normal);
      j["stiffness"] = f.stiffness;
      j["exponent"] = f.exponent;
      j["damping"] = f.damping;
      j["friction"] = f.friction;
      j["friction_velocity"] = f.friction_velocity;
      break;
  }
  return j;
}

Json sensorJson(const spec::Sensor& s) {
  using spec::SensorType;
  Json j = Json::object();
  j["name"] = s.name;
  j["type"] = typeName(sensorKinds(), s);
  switch (s.type) {
    case SensorType::Position:
    case SensorType::Velocity:
      j["at"] = pointJson(s.at);
      break;
    case SensorType::Orientation:
    case SensorType::ModalCoordinates:
      j["body"] = s.body;
      break;
    case SensorType::Reaction:
      j["joint"] = s.joint;
      break;
    case SensorType::Energy:
    case SensorType::ConstraintViolation:
      break;
  }
  if (!s.component.empty()) j["component"] = s.component;
  return j;
}

Json solverJson(const spec::Solver& s) {
  Json j = Json::object();
  j["analysis"] = s.analysis;
  j["t_end"] = s.t_end;
  j["integrator"] = s.integrator;
  j["step"] = s.step;
  optional(j, "rtol", s.rtol);
  optional(j, "atol", s.atol);
  optional(j, "output_step", s.output_step);
  j["load_steps"] = s.load_steps;
  j["alpha"] = s.alpha;
  optional(j, "rho_infinity", s.rho_infinity);
  j["max_iterations"] = s.max_iterations;
  j["tolerance"] = s.tolerance;
  j["linear_solver"] = s.linear_solver;
  j["max_constraint_violation"] = s.max_constraint_violation;
  j["threads"] = s.threads;
  return j;
}

template <class T, class Write>
Json list(const std::vector<T>& items, Write write) {
  Json j = Json::array();
  for (const T& item : items) j.push_back(write(item));
  return j;
}

}  // namespace

Json modelJson(const spec::Model& m) {
  Json j = Json::object();
  if (!m.name.empty()) j["name"] = m.name;
  if (!m.description.empty()) j["description"] = m.description;
  j["gravity"] = array(m.gravity);
  j["bodies"] = list(m.bodies, bodyJson);
  j["joints"] = list(m.joints, jointJson);
  j["forces"] = list(m.forces, forceJson);
  j["sensors"] = list(m.sensors, sensorJson);
  j["solver"] = solverJson(m.solver);
  return j;
}

}  // namespace detail

std::string writeModel(const spec::Model& model) { return detail::modelJson(model).dump(2); }

}  // namespace flexmbd::io
