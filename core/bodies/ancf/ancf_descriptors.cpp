#include "bodies/ancf/ancf_descriptors.h"

#include <cmath>
#include <sstream>

#include "bodies/ancf/ancf_beam.h"
#include "bodies/ancf/ancf_cable.h"
#include "bodies/ancf/ancf_plate.h"
#include "bodies/spec_geometry.h"

namespace flexmbd {

namespace {

// A beam as a gradient-deficient ANCF cable (bending stiffness E Iy: about the width axis).
std::unique_ptr<Body> makeCable(const spec::Body& b, const BodyContext&,
                                std::vector<spec::Issue>&) {
  double A, Iy, Iz;
  sectionProperties(b.section, A, Iy, Iz);
  CableData d;
  d.from = specVec(b.from);
  d.to = specVec(b.to);
  d.elements = b.formulation.elements;
  d.rhoA = b.material.density * A;
  d.EA = b.material.youngs_modulus * A;
  d.EI = b.material.youngs_modulus * Iy;
  d.alpha = b.material.damping.mass_proportional;
  d.beta = b.material.damping.stiffness_proportional;
  d.v0 = specVec(b.velocity);
  d.omega0 = specVec(b.angular_velocity);
  return std::make_unique<AncfCable>(b.name, d);
}

// A beam as a fully parameterized ANCF beam (elastic line approach, beam_element.h).
std::unique_ptr<Body> makeBeam(const spec::Body& b, const BodyContext&,
                               std::vector<spec::Issue>&) {
  double A, Iy, Iz;
  sectionProperties(b.section, A, Iy, Iz);
  const spec::Material& m = b.material;
  const double E = m.youngs_modulus, G = E / (2 * (1 + m.poisson_ratio));
  BeamData d;
  d.from = specVec(b.from);
  d.to = specVec(b.to);
  d.frame = referenceFrame(b);
  d.elements = b.formulation.elements;
  d.rhoA = m.density * A;
  d.rhoIy = m.density * Iy;
  d.rhoIz = m.density * Iz;
  const double shear_factor = b.section.shape == "circle" ? 0.9 : 5.0 / 6.0;
  d.section = {E * A, E * Iy, E * Iz, G * torsionConstant(b.section), shear_factor * G * A, G * A};
  d.alpha = m.damping.mass_proportional;
  d.beta = m.damping.stiffness_proportional;
  d.v0 = specVec(b.velocity);
  d.omega0 = specVec(b.angular_velocity);
  return std::make_unique<AncfBeam>(b.name, d);
}

// A plate as 4-node ANCF plate elements (elements_uv along u and v).
std::unique_ptr<Body> makePlate(const spec::Body& b, const BodyContext&,
                                std::vector<spec::Issue>& errors) {
  const Vec3 u = specVec(b.u), v = specVec(b.v);
  if (std::abs(u.normalized().dot(v.normalized())) > 1e-9) {
    errors.push_back({b.path + ".v", "an ancf-plate needs u and v perpendicular"});
    return nullptr;
  }
  PlateData d;
  d.origin = specVec(b.origin);
  d.u = u;
  d.v = v;
  d.nu = b.formulation.elements_uv[0];
  d.nv = b.formulation.elements_uv[1];
  d.thickness = b.thickness;
  d.density = b.material.density;
  d.E = b.material.youngs_modulus;
  d.nu_poisson = b.material.poisson_ratio;
  d.alpha = b.material.damping.mass_proportional;
  d.beta = b.material.damping.stiffness_proportional;
  d.v0 = specVec(b.velocity);
  d.omega0 = specVec(b.angular_velocity);
  return std::make_unique<AncfPlate>(b.name, d);
}

// Nodes 0..elements along the beam, each with body.size() / nodes coordinates from the
// body's offset: [r, r_x] (cable) or [r, r_x, r_y, r_z] (beam).
Drawing drawCurve(const spec::Body& b, const Body& body, const std::string& layout) {
  Drawing d;
  d.kind = "hermite-curve";
  const int nodes = b.formulation.elements + 1;
  d.nodes = nodes;
  d.coordinates_per_node = body.size() / nodes;
  d.node_layout = layout;
  d.element_length = (specVec(b.to) - specVec(b.from)).norm() / (nodes - 1);
  d.interpolation = "cubic Hermite in r, r_x; linear in r_y, r_z";
  d.up = specVec(b.up);
  return d;
}

Drawing drawCable(const spec::Body& b, const Body& body) { return drawCurve(b, body, "r,r_x"); }
Drawing drawBeam(const spec::Body& b, const Body& body) {
  return drawCurve(b, body, "r,r_x,r_y,r_z");
}

// A grid of (nu + 1) x (nv + 1) nodes, u running fastest, each [r, r_x, r_y, r_z].
Drawing drawPlate(const spec::Body& b, const Body& body) {
  Drawing d;
  d.kind = "adini-surface";
  const int nu = b.formulation.elements_uv[0], nv = b.formulation.elements_uv[1];
  d.grid = std::array<int, 2>{nu + 1, nv + 1};
  d.coordinates_per_node = body.size() / ((nu + 1) * (nv + 1));
  d.node_layout = "r,r_x,r_y,r_z";
  d.element_size = std::array<double, 2>{specVec(b.u).norm() / nu, specVec(b.v).norm() / nv};
  d.interpolation = "Adini in r, r_x, r_y; bilinear in r_z";
  return d;
}

// Bytes per element of element size k (coordinates): its dense block in the Data, the
// pattern's map of it, the KKT values and indices in the model and the data, and the
// factorization's fill (about three times the matrix).
double elementBytes(double k) { return k * k * (8 + 4 + 2 * 12 + 3 * 12) + 64 * k; }

template <int PerNode, int PerElement>
SizeEstimate ancfSize(const spec::Body& b) {
  SizeEstimate s;
  const bool plate = b.type == spec::BodyType::Plate;
  const double nu = plate ? b.formulation.elements_uv[0] : b.formulation.elements;
  const double nv = plate ? b.formulation.elements_uv[1] : 0;
  const double elements = plate ? nu * nv : nu, nodes = plate ? (nu + 1) * (nv + 1) : nu + 1;
  s.coordinates = PerNode * nodes;
  s.nonzeros = PerElement * PerElement * elements;
  s.marker_coordinates = PerElement;
  s.bytes = elementBytes(PerElement) * elements + 8.0 * 100 * s.coordinates;
  s.key = "elements";
  std::ostringstream w;
  w.precision(12);
  if (plate) w << nu << " x " << nv << " elements";
  else w << nu << " elements";
  s.what = w.str();
  return s;
}

FormulationDescriptor ancf(const std::string& name, spec::BodyType type,
                           decltype(FormulationDescriptor::make) make,
                           decltype(FormulationDescriptor::draw) draw,
                           decltype(FormulationDescriptor::size) size) {
  FormulationDescriptor f;
  f.name = name;
  f.uses = {{type, {"elements"}}};
  if (type == spec::BodyType::Plate)
    f.count = {"elements", 2, nullptr, &spec::Formulation::elements_uv};
  else
    f.count = {"elements", 1, &spec::Formulation::elements, nullptr};
  f.make = make;
  f.draw = draw;
  f.size = size;
  f.drawing = type == spec::BodyType::Plate ? "adini-surface" : "hermite-curve";
  return f;
}

}  // namespace

const FormulationDescriptor& ancfCableFormulation() {
  static const FormulationDescriptor d =
      ancf("ancf-cable", spec::BodyType::Beam, makeCable, drawCable, ancfSize<6, 12>);
  return d;
}

const FormulationDescriptor& ancfBeamFormulation() {
  static const FormulationDescriptor d =
      ancf("ancf-beam", spec::BodyType::Beam, makeBeam, drawBeam, ancfSize<12, 24>);
  return d;
}

const FormulationDescriptor& ancfPlateFormulation() {
  static const FormulationDescriptor d =
      ancf("ancf-plate", spec::BodyType::Plate, makePlate, drawPlate, ancfSize<12, 48>);
  return d;
}

}  // namespace flexmbd
