// Static equilibrium under the loads at t0 (interfaces.md 1.6, "analysis": "static"):
// Newton on  Phi_q^T lambda - Q(q) = 0,  Phi(q) = 0  with the load factor raised in equal
// steps to 1 (gravity and applied loads scaled; springs and elastic forces are not loads).
// The Newton matrix is the Dae's KKT matrix with cK = 1 (tangent stiffness, including the
// constraint forces' geometric stiffness). Where it is singular (a pendulum released
// horizontal has no tension yet) or the residual grows, a multiple of M is added and the step
// is bounded, which turns those iterations into a damped descent towards equilibrium; plain
// Newton resumes as the residual falls.
#pragma once

#include <functional>
#include <string>

#include "assembly/system.h"
#include "state/state.h"

namespace flexmbd {

struct StaticOptions {
  int load_steps = 10;
  int max_iterations = 12;  // per load step; the damped phase may use 10x as many
  double tolerance = 1e-8;  // |dq_i| <= tolerance (scale_i + |q_i|)
  std::string linear_solver = "auto";
};

struct StaticReport {
  long iterations = 0;
  long factorizations = 0;
};

// From the model's configuration in s (assembled, at t = s.t), finds the equilibrium of each
// load step and calls onStep(load_factor) with s holding it (v = a = 0, lambda = reactions).
// Throws std::runtime_error saying at which load step and why when it cannot.
StaticReport solveStatic(SystemDae& sys, State& s, const StaticOptions& o,
                         const std::function<void(double)>& onStep);

}  // namespace flexmbd
