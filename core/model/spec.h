// The editable description of a scene: plain structs filled by core/io from a model file
// (interfaces.md section 1) and compiled once into a frozen Model (model/model.h).
// Nothing here knows JSON. Every item keeps `path`, the JSON path it was read from
// ("bodies.ball"), so that compile-time errors can name where the problem is.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace flexmbd::spec {

using Vec3 = std::array<double, 3>;
using Quat = std::array<double, 4>;  // [w, x, y, z]

// One problem found in a model, with its JSON path ("bodies.ball.mass").
struct Issue {
  std::string path;
  std::string message;
};

// An expression of t as written in the model ("100*sin(20*t)"); a number is kept as its
// exact decimal text.
struct Expr {
  std::string text = "0";
};

// Display shape of a rigid body (also the source of mass/inertia when `density` is given).
struct Shape {
  std::string type;          // "" (none), "sphere", "box", "cylinder"
  double radius = 0.0;       // sphere, cylinder
  double length = 0.0;       // cylinder, along body z
  Vec3 size{0.0, 0.0, 0.0};  // box, full edge lengths along body x, y, z
};

// Cross-section of a beam.
struct Section {
  std::string shape = "rectangle";  // "rectangle", "circle", "explicit"
  double width = 0.0, height = 0.0;  // rectangle (m)
  double diameter = 0.0;             // circle (m)
  double area = 0.0, Iy = 0.0, Iz = 0.0, J = 0.0;  // explicit (m^2, m^4)
};

struct Damping {
  double stiffness_proportional = 0.0;  // Rayleigh beta (s)
  double mass_proportional = 0.0;       // Rayleigh alpha (1/s)
};

struct Material {
  double density = 0.0;         // kg/m^3
  double youngs_modulus = 0.0;  // Pa
  double poisson_ratio = 0.3;
  Damping damping;
};

struct ModesData;  // model/modes_data.h

// How a beam or plate is simulated. Keys not used by `type` keep their defaults.
struct Formulation {
  std::string type = "rigid";  // "rigid", "modal", "ancf-beam", "ancf-cable", "ancf-plate"
  int elements = 4;                          // beams: ANCF elements
  std::array<int, 2> elements_uv{2, 2};      // plates: ANCF elements along u, v
  int modes = 4;                             // modal: modes kept
  int fe_elements = 20;                      // modal beams: FE elements for the modes
  std::array<int, 2> fe_elements_uv{8, 8};   // modal plates
  std::string mode_set = "free";             // "free", "craig-bampton"
  bool geometric_stiffening = false;
  std::string modes_file;                    // modal: modes read from a file instead
  // The modes file's content, read by io::loadReferencedFiles (model/modes_data.h).
  std::shared_ptr<const ModesData> modes_data;
};

enum class BodyType { Rigid, Beam, Plate };

struct Body {
  std::string path;  // "bodies.ball"
  std::string name;
  BodyType type = BodyType::Rigid;

  // Common initial motion.
  Vec3 velocity{0.0, 0.0, 0.0};          // m/s, of every material point
  Vec3 angular_velocity{0.0, 0.0, 0.0};  // rad/s, world axes (rigid and modal)

  // rigid
  std::optional<double> mass;                    // kg
  std::optional<std::array<double, 9>> inertia;  // kg m^2, about the CM, body axes, row-major
  Vec3 position{0.0, 0.0, 0.0};                  // m, CM in world
  Quat orientation{1.0, 0.0, 0.0, 0.0};
  Shape shape;
  std::optional<double> density;  // kg/m^3, with `shape` when mass/inertia are absent

  // beam
  Vec3 from{0.0, 0.0, 0.0}, to{1.0, 0.0, 0.0}, up{0.0, 0.0, 1.0};
  Section section;

  // plate
  Vec3 origin{0.0, 0.0, 0.0}, u{1.0, 0.0, 0.0}, v{0.0, 1.0, 0.0};
  double thickness = 0.0;

  // beam and plate
  Material material;
  Formulation formulation;
};

// A point named by a joint, force or sensor (interfaces.md 1.2).
struct PointRef {
  std::string path;  // "joints.left.a"
  std::string body;  // "ground" allowed
  std::optional<double> s;                     // beams: fraction of length
  std::optional<std::array<double, 2>> uv;     // plates: fractions along u, v
  std::optional<Vec3> point;                   // rigid: body axes from CM; ground: world
};

enum class JointType { Spherical, Revolute, Prismatic, Cylindrical, Fixed, Motion, Universal,
                       Planar, Distance, Screw, Inline, Inplane, Orientation, ParallelAxes,
                       Perpendicular, Gear, Coupler };

// The model format's name of a joint type ("parallel_axes").
inline const char* jointTypeName(JointType t) {
  static const char* const names[] = {"spherical", "revolute", "prismatic", "cylindrical",
                                      "fixed", "motion", "universal", "planar", "distance",
                                      "screw", "inline", "inplane", "orientation",
                                      "parallel_axes", "perpendicular", "gear", "coupler"};
  return names[static_cast<int>(t)];
}

struct Joint {
  std::string path;
  std::string name;
  JointType type = JointType::Spherical;
  PointRef a, b;             // not used by gear and coupler (they relate other joints)
  // World axis at t = 0: revolute, prismatic, cylindrical, screw (the joint axis), planar and
  // inplane (the plane's normal), inline (the line), parallel_axes (the common axis).
  Vec3 axis{0.0, 0.0, 1.0};
  // universal, perpendicular: the axis carried by a and the one carried by b (world at t = 0,
  // perpendicular to each other).
  Vec3 axis_a{1.0, 0.0, 0.0}, axis_b{0.0, 1.0, 0.0};
  std::string dof = "z";     // motion: "x", "y", "z", "rx", "ry", "rz"
  Expr value;                // motion: displacement (m) or angle (rad) as a function of t
  std::optional<double> length;  // distance: m; default: the distance at t = 0
  double pitch = 0.0;            // screw: advance of a along the axis per turn (m), nonzero
  // gear, coupler: the related revolute or prismatic joints (2, or 3 for a coupler) and
  // the relation: gear x2 = ratio x1; coupler sum_i coefficients[i] x_i = 0, where x_i is
  // joint i's rotation (rad, accumulated over turns) or translation (m) since t = 0.
  std::vector<std::string> joints;
  double ratio = 1.0;
  std::vector<double> coefficients;
};

enum class ForceType { PointForce, Torque, SpringDamper, RotationalSpringDamper, Bushing, Contact };

// The model format's name of a force type ("spring_damper").
inline const char* forceTypeName(ForceType t) {
  static const char* const names[] = {"point_force", "torque", "spring_damper",
                                      "rotational_spring_damper", "bushing", "contact"};
  return names[static_cast<int>(t)];
}

struct Force {
  std::string path;
  std::string name;
  ForceType type = ForceType::PointForce;
  PointRef at;                       // point_force, torque
  Vec3 direction{0.0, 0.0, 1.0};     // point_force, world
  Vec3 axis{0.0, 0.0, 1.0};          // torque, world
  Expr value;                        // N or N m
  PointRef a, b;                     // spring_damper, rotational_spring_damper, bushing, contact
  double stiffness = 0.0;            // N/m; rotational: N m/rad; contact: N/m^exponent
  double damping = 0.0;              // N s/m; rotational: N m s/rad; contact: s/m
  std::optional<double> free_length; // m; default: the distance at t = 0
  double free_angle = 0.0;           // rotational_spring_damper: rad (axis: `axis`)
  // bushing: per component, translations (a's frame) then rotations
  std::array<double, 6> stiffness6{};  // N/m x3, N m/rad x3 (key `stiffness`)
  std::array<double, 6> damping6{};    // N s/m x3, N m s/rad x3 (key `damping`)
  std::array<double, 6> preload{};     // N x3, N m x3
  Quat orientation{1.0, 0.0, 0.0, 0.0};  // bushing frame in world at t = 0
  // contact: sphere at a, plane at b
  double radius = 0.0;                   // m
  Vec3 normal{0.0, 0.0, 1.0};            // world at t = 0, out of b's solid side
  double exponent = 1.5;                 // Hertz
  double friction = 0.0;                 // Coulomb coefficient
  double friction_velocity = 1e-3;       // m/s, regularisation
};

enum class SensorType { Position, Velocity, Orientation, ModalCoordinates, Reaction, Energy,
                        ConstraintViolation };

struct Sensor {
  std::string path;
  std::string name;
  SensorType type = SensorType::Position;
  PointRef at;            // position, velocity
  std::string body;       // orientation, modal_coordinates
  std::string joint;      // reaction
  std::string component;  // "" = all columns; else one column ("x", "w", "kinetic", "fx", ...)
};

struct Solver {
  std::string analysis = "dynamic";  // "dynamic", "static"
  double t_end = 1.0;                // s
  std::string integrator = "generalized-alpha";  // the most accurate per CPU second (docs/tradeoff.md)
  double step = 1e-3;                // s
  std::optional<double> rtol, atol;
  std::optional<double> output_step;  // s; default: step
  int load_steps = 10;                // static analysis
  // Extensions (documented in docs/model-format.md).
  double alpha = -0.1;           // HHT alpha in [-1/3, 0]
  std::optional<double> rho_infinity;  // generalized-alpha: spectral radius at infinity, [0, 1]
  int max_iterations = 12;       // Newton iterations per step (hht) / per load step (static)
  double tolerance = 1e-8;       // Newton: scaled correction norm
  std::string linear_solver = "auto";  // "auto", "klu", "umfpack"
  double max_constraint_violation = 1e-2;  // divergence bound on |Phi| (m or rad)
  int threads = 0;  // threads of a run's element loops (0: the machine's hardware threads)
};

struct Model {
  std::string name;
  std::string description;
  Vec3 gravity{0.0, 0.0, -9.81};
  std::vector<Body> bodies;
  std::vector<Joint> joints;
  std::vector<Force> forces;
  std::vector<Sensor> sensors;
  Solver solver;
};

}  // namespace flexmbd::spec
