// The assembled equations of a compiled model as integrators see them (assembly/dae.h), with
// its initial state: the one place tests reach them through, so that a change in how the
// model and its data are held is adapted here. (The finite-difference check of the Dae's
// Jacobians at any state, checkDaeJacobians, is in support/fixture.h.)
#pragma once

#include <gtest/gtest.h>

#include "assembly/dae.h"
#include "support/fixture.h"

namespace flexmbd::test {

struct DaeAtStart {
  Dae& dae;
  Eigen::VectorXd q0, v0;  // the model's initial coordinates and velocities
};

inline DaeAtStart daeOf(Simulation& sim) {
  Eigen::VectorXd q, v;
  initialState(sim.compiledModel(), q, v);
  return {sim.system(), q, v};
}

}  // namespace flexmbd::test
