// The interface of a Craig-Bampton basis (beam_modes.cpp, plate_modes.cpp): which FE dofs of
// the attachment nodes get a static constraint mode. Compile-time work only.
#pragma once

#include <vector>

#include <Eigen/Dense>

namespace flexmbd {

// The interface dofs, ascending: the translations of every node in `nodes`, the rotations of
// those with `rotations[i]` set (their attachments use the marker's orientation), and then as
// few rotations of the other nodes (in the order given, x, y, z) as make the interface hold
// every rigid-body motion: R (FE dofs x 6, the rigid-body modes) restricted to the interface
// of rank 6. Without them K_ii would be singular (points on a line leave the spin about it
// free) and the basis would not span the rigid motions that the reduced eigenproblem drops.
// Node k's dofs are 6 k + (ux, uy, uz, theta_x, theta_y, theta_z). `rotations` empty: every
// node's rotations. Throws std::invalid_argument if the sizes disagree.
std::vector<int> interfaceDofs(const std::vector<int>& nodes, const std::vector<char>& rotations,
                               const Eigen::MatrixXd& R);

}  // namespace flexmbd
