// Consistent initial conditions at t0. Redundant constraints are detected first (an ordered
// Gram-Schmidt over the rows of Phi_q: redundant joint equations, the later joints' first, are
// turned off and reported, a degenerate body is an error naming the rows; for more than 3000
// rows, CHOLMOD's Cholesky of the symmetric positive semi-definite Phi_q Phi_q^T). Then positions are assembled onto Phi = 0 and
// velocities projected onto Phi_q v + Phi_t = 0, each the closest to the model's values in
// the kinetic-energy metric (Newton on the KKT matrix [M Phi_q^T; Phi_q 0]), and the
// accelerations and multipliers follow from Eq. (9).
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
  std::string removed_rows;          // redundant joint equations turned off ("" if none)
};

// Fills s (q, v from the model, corrected; a, lambda) at s.t. Throws std::runtime_error with
// the reason when the model cannot be assembled.
InitialConditionsReport consistentInitialConditions(SystemDae& system, State& s,
                                                    const std::string& linear_solver,
                                                    double tolerance = 1e-10);

}  // namespace flexmbd
