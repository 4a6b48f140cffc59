#include "bodies/modal/modal_descriptor.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "bodies/modal/beam_modes.h"
#include "bodies/modal/geometric_stiffening.h"
#include "bodies/modal/modal_body.h"
#include "bodies/modal/modes_file.h"
#include "bodies/modal/plate_modes.h"
#include "bodies/rigid/rigid_descriptor.h"
#include "bodies/spec_geometry.h"
#include "math/euler.h"
#include "model/modes_data.h"
#include "util/stop.h"

namespace flexmbd {

namespace {

// The body `make` built (a ModalBody); throws std::logic_error for any other.
const ModalBody& modal(const Body& body) {
  const auto* m = dynamic_cast<const ModalBody*>(&body);
  if (!m) throw std::logic_error("body '" + body.name() + "' is not a modal body");
  return *m;
}

// The basis without its modes (a modal body with `modes: 0`: the rigid body of the same mass
// distribution).
void dropModes(ModalBasis& basis) {
  basis.frequencies_hz.resize(0);
  basis.Kaa.resize(0, 0);
  for (MassPoint& k : basis.mass_points) k.Phi.resize(3, 0), k.Psi.resize(3, 0);
  for (ModalPoint& k : basis.nodes) k.Phi.resize(3, 0), k.Psi.resize(3, 0);
  const auto at = basis.at;
  basis.at = [at](double s, double v) {
    ModalPoint p = at(s, v);
    p.Phi.resize(3, 0);
    p.Psi.resize(3, 0);
    return p;
  };
  basis.description += ", no modes kept";
}

// The FE beam behind a modal beam (at least one mode: `modes: 0` drops them afterwards).
BeamModalInput beamModalInput(const spec::Body& b, const BodyContext& context) {
  const spec::Material& mat = b.material;
  double A, Iy, Iz;
  sectionProperties(b.section, A, Iy, Iz);
  BeamModalInput in;
  in.length = (specVec(b.to) - specVec(b.from)).norm();
  in.rhoA = mat.density * A;
  in.rhoIy = mat.density * Iy;
  in.rhoIz = mat.density * Iz;
  in.EA = mat.youngs_modulus * A;
  in.EIy = mat.youngs_modulus * Iy;
  in.EIz = mat.youngs_modulus * Iz;
  in.GJ = mat.youngs_modulus / (2 * (1 + mat.poisson_ratio)) * torsionConstant(b.section);
  in.fe_elements = b.formulation.fe_elements;
  in.modes = std::max(1, b.formulation.modes);
  in.mode_set = b.formulation.mode_set;
  for (const Attachment& at : context.attachments) {
    in.interface_s.push_back(at.at[0]);
    in.interface_rotations.push_back(at.rotations);
  }
  return in;
}

// The FE plate behind a modal plate.
PlateModalInput plateModalInput(const spec::Body& b, const BodyContext& context) {
  PlateModalInput in;
  in.a = specVec(b.u).norm();
  in.b = specVec(b.v).norm();
  in.thickness = b.thickness;
  in.density = b.material.density;
  in.E = b.material.youngs_modulus;
  in.nu = b.material.poisson_ratio;
  in.fe_nu = b.formulation.fe_elements_uv[0];
  in.fe_nv = b.formulation.fe_elements_uv[1];
  in.modes = std::max(1, b.formulation.modes);
  in.mode_set = b.formulation.mode_set;
  for (const Attachment& at : context.attachments) {
    in.interface_uv.push_back(at.at);
    in.interface_rotations.push_back(at.rotations);
  }
  return in;
}

// The modes of a beam or plate (its own FE model, or a file) and the frame origin at the
// centroid; false after adding an issue.
bool modalBasis(const spec::Body& b, const BodyContext& context, ModalBodyData& d,
                std::vector<spec::Issue>& errors) {
  const spec::Formulation& f = b.formulation;
  const bool beam = b.type == spec::BodyType::Beam;
  d.r0 = beam ? Vec3(0.5 * (specVec(b.from) + specVec(b.to)))
              : Vec3(specVec(b.origin) + 0.5 * (specVec(b.u) + specVec(b.v)));
  try {
    if (f.modes_data) {
      // Modes from a file: the frame as for the built-in FE models.
      const double L = (specVec(b.to) - specVec(b.from)).norm();
      const double a = specVec(b.u).norm(), c = specVec(b.v).norm();
      ModesFileOptions options;
      options.mode_set = f.mode_set;
      for (const Attachment& at : context.attachments) {
        options.interface_s.push_back(at.at[0]);
        options.interface_rotations.push_back(at.rotations);
      }
      d.basis = basisFromModesData(
          *f.modes_data, f.modes,
          [=](double s, double v) {
            return beam ? Vec3((s - 0.5) * L, 0, 0) : Vec3((s - 0.5) * a, (v - 0.5) * c, 0);
          },
          options);
    } else if (beam) {
      d.basis = beamModes(beamModalInput(b, context));
    } else {
      if (std::abs(specVec(b.u).normalized().dot(specVec(b.v).normalized())) > 1e-9) {
        errors.push_back({b.path + ".v", "a modal plate needs u and v perpendicular"});
        return false;
      }
      d.basis = plateModes(plateModalInput(b, context));
    }
  } catch (const Stopped&) {
    throw;
  } catch (const std::exception& e) {
    errors.push_back({b.path + ".formulation", e.what()});
    return false;
  }
  return true;
}

// A beam or plate as a modal body: modes from its own FE model, the frame at the centroid
// with the axes of referenceFrame().
std::unique_ptr<Body> make(const spec::Body& b, const BodyContext& context,
                           std::vector<spec::Issue>& errors) {
  const spec::Formulation& f = b.formulation;
  const spec::Material& mat = b.material;
  ModalBodyData d;
  if (!modalBasis(b, context, d, errors)) return nullptr;
  if (f.modes == 0 && !f.modes_data) dropModes(d.basis);
  if (f.geometric_stiffening && b.type == spec::BodyType::Beam) {
    // Support station: the attachment point, the middle of the extreme ones, or the centroid.
    const double L = (specVec(b.to) - specVec(b.from)).norm();
    double lo = 1, hi = 0;
    for (const Attachment& at : context.attachments)
      lo = std::min(lo, at.at[0]), hi = std::max(hi, at.at[0]);
    const double x_s = lo <= hi ? (0.5 * (lo + hi) - 0.5) * L : 0.0;
    double A, Iy, Iz;
    sectionProperties(b.section, A, Iy, Iz);
    const GeometricStiffness g = beamGeometricStiffness(d.basis, L, mat.density * A, x_s);
    d.KG1 = g.KG1;
    d.KG2 = g.KG2;
  }
  d.p0 = euler::fromMatrix(referenceFrame(b));
  d.v0 = specVec(b.velocity);
  d.omega0 = specVec(b.angular_velocity);
  d.alpha = mat.damping.mass_proportional;
  d.beta = mat.damping.stiffness_proportional;
  return std::make_unique<ModalBody>(b.name, std::move(d));
}

// The FE nodes (body axes) with the mode shapes there: along the axis on a beam, on a grid
// with u running fastest on a plate when the nodes form one (FE plate modes do).
Drawing draw(const spec::Body& b, const Body& body) {
  const ModalBody& m = modal(body);
  Vec3 r;
  Eigen::Vector4d p;
  Drawing d = frameDrawing("modal-mesh", b, body, r, p);
  const auto& nodes = m.basis().nodes;
  const int nm = m.modes(), count = static_cast<int>(nodes.size());
  d.modal_coordinates = body.offset() + 7;
  d.modes = nm;
  for (const auto& n : nodes) d.node_points.push_back(n.u0);
  for (int k = 0; k < nm; ++k) {
    std::vector<double> a, c;
    for (const auto& n : nodes)
      for (int i = 0; i < 3; ++i) {
        a.push_back(n.Phi.cols() > k ? n.Phi(i, k) : 0.0);
        c.push_back(n.Psi.cols() > k ? n.Psi(i, k) : 0.0);
      }
    d.phi.push_back(std::move(a));
    d.psi.push_back(std::move(c));
    d.frequencies_hz.push_back(m.basis().frequencies_hz[k]);
  }
  if (b.type == spec::BodyType::Beam) {
    const Vec3 axis = toBodyAxes(specVec(b.to), r, p) - toBodyAxes(specVec(b.from), r, p);
    // A solid mesh (a CalculiX .frd) is drawn along the nodes on its axis.
    const bool solid = b.formulation.modes_data && b.formulation.modes_data->solid;
    const double off_axis = 1e-6 * axis.norm();
    std::vector<int> order;
    for (int i = 0; i < count; ++i)
      if (!solid || (nodes[i].u0 - nodes[i].u0.dot(axis) / axis.squaredNorm() * axis).norm() <= off_axis)
        order.push_back(i);
    if (order.size() < 2) {
      order.resize(count);
      for (int i = 0; i < count; ++i) order[i] = i;
    }
    std::sort(order.begin(), order.end(),
              [&](int i, int j) { return nodes[i].u0.dot(axis) < nodes[j].u0.dot(axis); });
    d.line = std::move(order);
  } else {
    const Vec3 o = toBodyAxes(specVec(b.origin), r, p);
    const Vec3 u = toBodyAxes(specVec(b.origin) + specVec(b.u), r, p) - o;
    int nu = 0;
    while (nu < count && (nu == 0 || nodes[nu].u0.dot(u) > nodes[nu - 1].u0.dot(u))) ++nu;
    if (nu > 1 && count % nu == 0) d.grid = std::array<int, 2>{nu, count / nu};
  }
  return d;
}

// The FE nodes' largest elastic displacement |Phi a| (body axes), a = q[7 ..].
double elasticDeflection(const Body& body, const CRefVec& q) {
  const ModalBody& m = modal(body);
  const auto a = q.segment(7, m.modes());
  double d = 0.0;
  for (const ModalPoint& node : m.basis().nodes) {
    const Vec3 u(node.Phi.row(0).dot(a), node.Phi.row(1).dot(a), node.Phi.row(2).dot(a));
    d = std::max(d, u.norm());
  }
  return d;
}

// Coordinates 7 + modes (Craig-Bampton's constraint modes are not counted); the FE model
// the modes are computed on: its sparse K and M with a factorization (about 3x their fill),
// the Lanczos basis, the mode shapes, and the mass points (Gauss points) that keep Phi and Psi.
SizeEstimate modalSize(const spec::Body& b) {
  const spec::Formulation& f = b.formulation;
  const bool plate = b.type == spec::BodyType::Plate;
  const double elements = plate ? double(f.fe_elements_uv[0]) * f.fe_elements_uv[1] : f.fe_elements;
  const double nodes = plate ? (f.fe_elements_uv[0] + 1.0) * (f.fe_elements_uv[1] + 1.0) : f.fe_elements + 1.0;
  const double dofs = 6 * nodes, modes = f.modes;
  const double band = plate ? 54 : 12;  // nonzeros per FE row
  const double mass_points = (plate ? 16 : 4) * elements;
  SizeEstimate s;
  s.coordinates = 7 + modes;
  s.nonzeros = s.coordinates * s.coordinates;
  s.marker_coordinates = s.coordinates;
  const double fe = dofs * band * 12 * 2 * 3 + dofs * 8 * (2 * modes + 20) +
                    mass_points * (48 * modes + 100);
  const double own = s.nonzeros * 60 + 8 * 100 * s.coordinates;
  s.bytes = (f.modes_file.empty() ? fe : 0) + own;
  std::ostringstream w;
  w.precision(12);
  if (!f.modes_file.empty() || own > fe) {
    s.key = "modes";
    w << modes << " modes";
  } else {
    s.key = "fe_elements";
    if (plate) w << f.fe_elements_uv[0] << " x " << f.fe_elements_uv[1] << " FE elements";
    else w << elements << " FE elements";
  }
  s.what = w.str();
  return s;
}

// Geometric stiffening is built for beams only.
void warnings(const spec::Body& b, std::vector<std::string>& out) {
  if (b.formulation.geometric_stiffening && b.type == spec::BodyType::Plate)
    out.push_back(b.path + ".formulation.geometric_stiffening: beams only, the modal "
                           "plate stays linear");
}

}  // namespace

const FormulationDescriptor& modalFormulation() {
  static const FormulationDescriptor d = [] {
    FormulationDescriptor f;
    f.name = "modal";
    f.uses = {{spec::BodyType::Beam,
               {"modes", "fe_elements", "mode_set", "geometric_stiffening", "modes_file"}},
              {spec::BodyType::Plate, {"fe_elements", "modes", "mode_set"}}};
    f.count = {"modes", 1, &spec::Formulation::modes, nullptr};
    f.drawing = "modal-mesh";
    f.has_frame = true;
    f.make = make;
    f.draw = draw;
    f.deflection_check = DeflectionCheck::LinearModes;
    f.elastic_deflection = elasticDeflection;
    f.warnings = warnings;
    f.size = modalSize;
    return f;
  }();
  return d;
}

}  // namespace flexmbd
