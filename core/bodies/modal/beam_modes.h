// Modes of a straight beam for a modal (floating frame of reference) body, from a linear 3D
// Euler-Bernoulli finite-element model: 2-node frame elements, 6 dofs per node
// (ux, uy, uz, theta_x, theta_y, theta_z), cubic Hermite bending in both planes, linear axial
// and torsion. Small rotation vector theta: section points move by theta x (0, y, z), so
// theta_y = -dw/dx and theta_z = dv/dx. Compile-time work only.
#pragma once

#include <string>
#include <vector>

#include <Eigen/SparseCore>

#include "bodies/modal/modal_basis.h"

namespace flexmbd {

struct BeamModalInput {
  // m; body frame: x along the beam, origin at the midpoint, x in [-L/2, L/2].
  double length = 1.0;
  double rhoA = 0.0;  // kg/m
  // kg m (density times second moments): rotary inertia per length.
  double rhoIy = 0.0, rhoIz = 0.0;
  // N, N m^2: EIy bending in the x-z plane (deflection along z), EIz in the x-y plane.
  double EA = 0.0, EIy = 0.0, EIz = 0.0, GJ = 0.0;
  int fe_elements = 20;
  int modes = 4;                  // modes kept
  std::string mode_set = "free";  // "free" or "craig-bampton"
  // craig-bampton: stations s in [0, 1] (s = 0 at x = -L/2) where joints and forces attach.
  // They become FE nodes in either mode set.
  std::vector<double> interface_s;
  // Per station: whether what attaches there uses the marker's orientation (its 3 rotations
  // are interface dofs too) or only its position (3 translations). Empty: all rotations.
  std::vector<bool> interface_rotations;
};

// Mass-normalized modes (Phi^T M Phi = I, Kaa = diag(omega^2), omega in rad/s), signs
// deterministic:
// "free": the `modes` lowest free-free elastic modes (the 6 rigid-body modes dropped);
// "craig-bampton": `modes` fixed-interface modes (fewer if the interior has fewer dofs) plus
// one static constraint mode per interface dof of the nodes at interface_s (translations, and
// rotations where interface_rotations says so or the rigid motions need them:
// craig_bampton.h), orthonormalized by the
// reduced eigenproblem, rigid-body modes dropped, the `modes` lowest kept (the free set when
// interface_s is empty, said in the description).
// Elastic modes satisfy the mean-axis conditions (M-orthogonal to rigid motion). Mass points:
// the 4 Gauss points of every element, the same quadrature as the FE mass matrix; nodes: one
// per FE node; at(s, v): the element shape functions at s in [0, 1] (throws
// std::invalid_argument outside, 1e-12 slack). Dense eigensolver up to 600 dofs, sparse
// shift-invert Lanczos above.
// Throws std::invalid_argument on bad input (non-positive length, stiffness or mass, no
// elements, modes outside [1, dofs - 6], unknown mode_set, s outside [0, 1], a rotation flag
// count that is neither 0 nor that of interface_s), and
// std::runtime_error if the model turns out not to be free (rigid-body modes not found).
ModalBasis beamModes(const BeamModalInput& in);

// The assembled FE model behind beamModes.
struct BeamFeModel {
  std::vector<double> s;             // node stations in [0, 1], ascending (s = 0 at x = -L/2)
  std::vector<double> x;             // node positions along the axis (m): x = (s - 1/2) L
  std::vector<int> interface_nodes;  // nodes at interface_s (sorted, unique)
  std::vector<char> interface_rotations;  // per interface node: a station there needs rotations
  // 6 nodes x 6 nodes, dof 6 k + (ux, uy, uz, theta_x, theta_y, theta_z) of node k:
  // stiffness (N/m, N, N m) and consistent mass (kg, kg m, kg m^2).
  Eigen::SparseMatrix<double> K, M;
};

// Validates the input (as beamModes) and assembles K and M.
BeamFeModel beamFeModel(const BeamModalInput& in);

}  // namespace flexmbd
