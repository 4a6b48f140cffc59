// Cheap checks, while a run goes, that each beam's and plate's formulation suits the motion
// ("model only what a scene requires", docs/tradeoff.md):
//   - modal: the largest elastic displacement of the body's FE nodes, |Phi a|, against its
//     length. Linear modes hold for small deflections; beyond about 5 % of the length the
//     geometric nonlinearity they leave out matters (use ancf-beam / ancf-plate). A modal beam
//     held at two or more points stretches as it bends: beyond half its section depth the
//     axial (membrane) stiffening linear modes leave out changes the response (the seed's
//     pinned-pinned beam at 2 cm: half the amplitude with ANCF), and is warned too.
//   - rigid beam: the elastic deflection it would have under the largest transverse load per
//     length it carries, w = rho A |(a_P - g) across the axis| at its ends and middle
//     (gravity and inertia, rotation included), as a clamped-free beam under a uniform load,
//     w L^4 / (8 E I), in each bending plane. A bound for other supports (a pinned-pinned beam
//     deflects 5/48 of it); point loads are not counted.
#pragma once

#include <string>
#include <vector>

#include "model/model.h"
#include "model/spec.h"
#include "state/state.h"

namespace flexmbd {

struct BodyDeflection {
  std::string body, formulation;  // "modal" or "rigid"
  double deflection = 0.0;        // m: the largest (modal) or estimated (rigid) elastic deflection
  double length = 0.0;            // m: the body's length (beam) or longest side (plate)
  double time = 0.0;              // s: when it was largest
};

class FormulationCheck {
 public:
  FormulationCheck(const spec::Model& model, const Model& system);
  // Takes the state of one sample (q, v, a at t).
  void sample(const State& s);
  const std::vector<BodyDeflection>& results() const { return results_; }
  // Warnings for modal bodies beyond `modal_limit` of their length and rigid beams beyond
  // `rigid_limit` of theirs.
  std::vector<std::string> warnings(double modal_limit = 0.05, double rigid_limit = 0.01) const;

 private:
  struct Watched {
    int body = -1;        // index into the system's bodies
    std::string path;     // "bodies.beam"
    bool modal = false;
    bool held_apart = false;  // modal beams: joints at two or more distinct points
    double height = 0.0;      // modal beams: the section's depth in its weaker bending (m)
    double rhoA = 0.0, EIy = 0.0, EIz = 0.0;  // rigid beams: per length, bending stiffnesses
  };
  const Model& system_;
  Eigen::Vector3d g_;
  std::vector<Watched> watched_;
  std::vector<BodyDeflection> results_;
};

}  // namespace flexmbd
