// Consistent initial conditions at t0: positions assembled onto Phi = 0 (minimum-norm Newton
// corrections), velocities projected onto Phi_q v + Phi_t = 0, then accelerations and
// multipliers from Eq. (9). The symmetric positive definite matrix Phi_q Phi_q^T of the
// projections is factored with CHOLMOD; when it is singular the constraints are redundant,
// and the redundant rows are named.
#pragma once

#include <stdexcept>
#include <string>

#include "assembly/system.h"
#include "state/state.h"

namespace flexmbd {

struct InitialConditionsReport {
  double position_correction = 0.0;  // max |dq| applied to the given positions
  double velocity_correction = 0.0;  // max |dv| applied to the given velocities
  int iterations = 0;
};

// Fills s (q, v from the model, corrected; a, lambda) at s.t. Throws std::runtime_error with
// the reason when the model cannot be assembled.
InitialConditionsReport consistentInitialConditions(MultibodySystem& system, State& s,
                                                    const std::string& linear_solver,
                                                    double tolerance = 1e-10);

}  // namespace flexmbd
