#include "analysis/formulation_check.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "bodies/registry.h"
#include "math/euler.h"

namespace flexmbd {

namespace {

double length(const spec::Body& b) {
  auto norm = [](const spec::Vec3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); };
  if (b.type == spec::BodyType::Beam)
    return norm({b.to[0] - b.from[0], b.to[1] - b.from[1], b.to[2] - b.from[2]});
  return std::max(norm(b.u), norm(b.v));
}

std::string percent(double x) {
  std::ostringstream s;
  s.precision(2);
  s << 100 * x << " %";
  return s.str();
}

std::string metres(double x) {
  std::ostringstream s;
  s.precision(3);
  s << x << " m";
  return s.str();
}

}  // namespace

FormulationCheck::FormulationCheck(const spec::Model& model, const Model& system)
    : system_(system), g_(model.gravity[0], model.gravity[1], model.gravity[2]) {
  for (const spec::Body& b : model.bodies) {
    if (b.type == spec::BodyType::Rigid) continue;
    const int index = system.bodyIndex(b.name);
    if (index < 0) continue;
    const FormulationDescriptor* f = formulationOf(b);
    if (!f) continue;
    Watched w;
    w.body = index;
    w.path = b.path;
    if (f->deflection_check == DeflectionCheck::LinearModes) {
      w.modal = true;
      if (b.type == spec::BodyType::Beam) {
        std::vector<double> at;  // fractions s of the joints on this beam
        for (const spec::Joint& j : model.joints)
          for (const spec::PointRef* p : {&j.a, &j.b})
            if (p->body == b.name && p->s &&
                std::none_of(at.begin(), at.end(), [&](double s) { return std::abs(s - *p->s) < 1e-9; }))
              at.push_back(*p->s);
        w.held_apart = at.size() >= 2;
        const spec::Section& sec = b.section;
        // The section's depth in its weaker bending direction (an explicit section: the
        // rectangle's with the same area and least second moment).
        w.height = sec.shape == "rectangle" ? std::min(sec.width, sec.height)
                   : sec.shape == "circle"  ? sec.diameter
                                            : std::sqrt(12 * std::min(sec.Iy, sec.Iz) / std::max(sec.area, 1e-300));
      }
    } else if (f->deflection_check == DeflectionCheck::RigidBending &&
               b.type == spec::BodyType::Beam) {
      double A, Iy, Iz;
      sectionProperties(b.section, A, Iy, Iz);
      w.rhoA = b.material.density * A;
      w.EIy = b.material.youngs_modulus * Iy;
      w.EIz = b.material.youngs_modulus * Iz;
    } else {
      continue;
    }
    watched_.push_back(w);
    results_.push_back({b.name, f->name, 0.0, length(b), 0.0});
  }
}

void FormulationCheck::sample(const State& s) {
  for (size_t i = 0; i < watched_.size(); ++i) {
    const Watched& w = watched_[i];
    const Body& body = *system_.bodies[w.body];
    const int o = body.offset();
    double d = 0.0;
    if (w.modal) {
      // The formulation's largest elastic displacement.
      const FormulationDescriptor* f = findFormulation(results_[i].formulation);
      d = f->elastic_deflection(body, s.q.segment(o, body.size()));
    } else {
      // Rigid: the frame's rotation, angular velocity and acceleration from the Euler
      // parameters (omega = 2 E p_dot, alpha = 2 E p_ddot), points at the ends and middle.
      const Eigen::Vector4d p = s.q.segment<4>(o + 3), pd = s.v.segment<4>(o + 3),
                            pdd = s.a.segment<4>(o + 3);
      const Mat3 A = euler::A(p);
      const Vec3 omega = 2 * euler::E(p) * pd, alpha = 2 * euler::E(p) * pdd;
      const Vec3 ac = s.a.segment<3>(o);
      const double L = results_[i].length;
      double wy = 0.0, wz = 0.0;
      for (double x : {-0.5 * L, 0.0, 0.5 * L}) {
        const Vec3 r = x * A.col(0);
        const Vec3 load = w.rhoA * (ac + alpha.cross(r) + omega.cross(omega.cross(r)) - g_);
        wy = std::max(wy, std::abs(load.dot(A.col(1))));
        wz = std::max(wz, std::abs(load.dot(A.col(2))));
      }
      const double L4 = std::pow(L, 4) / 8;
      d = std::max(w.EIy > 0 ? wz * L4 / w.EIy : 0.0, w.EIz > 0 ? wy * L4 / w.EIz : 0.0);
    }
    if (d > results_[i].deflection) {
      results_[i].deflection = d;
      results_[i].time = s.t;
    }
  }
}

std::vector<std::string> FormulationCheck::warnings(double modal_limit, double rigid_limit) const {
  std::vector<std::string> out;
  for (size_t i = 0; i < results_.size(); ++i) {
    const BodyDeflection& r = results_[i];
    const double ratio = r.length > 0 ? r.deflection / r.length : 0.0;
    std::ostringstream t;
    t << r.time;
    if (watched_[i].modal && ratio > modal_limit)
      out.push_back(watched_[i].path + ": the modal body deflects " + metres(r.deflection) + " (" +
                    percent(ratio) + " of its length, at t = " + t.str() +
                    " s): beyond the small-deflection range of linear modes; an ANCF "
                    "formulation models it");
    const Watched& w = watched_[i];
    if (w.modal && ratio <= modal_limit && w.held_apart && w.height > 0 && r.deflection > 0.5 * w.height)
      out.push_back(w.path + ": the modal beam deflects " + metres(r.deflection) + " (at t = " +
                    t.str() + " s), more than half its section height, between joints that hold "
                    "it at two points: it stretches as it bends, and the axial stiffening linear "
                    "modes leave out changes the response; an ANCF formulation models it");
    if (!watched_[i].modal && ratio > rigid_limit)
      out.push_back(watched_[i].path + ": the rigid beam would bend by about " +
                    metres(r.deflection) + " (" + percent(ratio) + " of its length, at t = " +
                    t.str() + " s) under the gravity and inertia it carries (clamped-free "
                    "estimate): a modal or ANCF formulation models it");
  }
  return out;
}

}  // namespace flexmbd
