// Everything that changes during a simulation: time, coordinates, velocities, accelerations
// and Lagrange multipliers (n = coordinates, m = constraint rows).
#pragma once

#include <Eigen/Dense>

namespace flexmbd {

struct State {
  double t = 0.0;          // s
  Eigen::VectorXd q;       // n
  Eigen::VectorXd v;       // n, q_dot
  Eigen::VectorXd a;       // n, q_ddot
  Eigen::VectorXd lambda;  // m
};

}  // namespace flexmbd
