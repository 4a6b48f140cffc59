// Modes of a flat rectangular thin plate for a floating-frame-of-reference body, from a linear
// finite-element model on a uniform fe_nu x fe_nv grid of 4-node rectangles, 6 dofs per node
// (ux, uy, uz, theta_x, theta_y, theta_z), node n = i + (fe_nu + 1) j at
// x = -a/2 + i a/fe_nu, y = -b/2 + j b/fe_nv, z = 0 (body origin at the plate centre, z normal).
//
// Element (plate_modes.cpp):
//  - membrane: bilinear plane stress (ux, uy), E h / (1 - nu^2);
//  - bending: the 12-dof nonconforming ACM (Adini-Clough-Melosh) Kirchhoff rectangle in
//    (w, w_x, w_y) = (uz, -theta_y, theta_x), D = E h^3 / (12 (1 - nu^2)), no shear;
//  - drilling: a penalty kappa (theta_z - omega_z)^2 tying theta_z (bilinear) to the in-plane
//    rotation omega_z = (uy_x - ux_y) / 2, kappa set so that the theta_z diagonal is 1e-6 of
//    the element's smallest bending-rotation diagonal, and a tiny rotary inertia J_zz per area
//    j_z = kappa / (10^2 max_r K_rr / M_rr) (r over the element's other dofs): theta_z is never
//    singular, the rigid rotation about z (theta_z = omega_z) costs nothing, and the theta_z
//    modes (omega^2 ~ kappa / j_z) sit a decade above the element's highest membrane or
//    bending frequency scale, out of any kept modes.
// Small rotations: a point at height z on a normal fibre moves by theta x (0, 0, z), so
// theta_x = dw/dy and theta_y = -dw/dx.
//
// Mass: consistent, from 4 x 4 Gauss points per element (exact for every product of the shape
// functions), the same points as ModalBasis::mass_points: m = rho h w A_g,
// J = w A_g diag(rho h^3 / 12, rho h^3 / 12, j_z) (A_g = the Gauss weight's share of the
// element area), so sum(m Phi^T Phi + Psi^T J Psi) is the modal mass (I).
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Sparse>

#include "bodies/modal/modal_basis.h"

namespace flexmbd {

struct PlateModalInput {
  double a = 1.0, b = 1.0;        // m: side lengths along body x and y
  double thickness = 0.01;        // m
  double density = 7800;          // kg/m^3
  double E = 2e11, nu = 0.3;      // Pa, -
  int fe_nu = 8, fe_nv = 8;       // elements along x and y
  int modes = 4;                  // kept elastic modes
  std::string mode_set = "free";  // "free" or "craig-bampton"
  // Craig-Bampton: points (u, v) in [0, 1]^2 (u along x from -a/2, v along y from -b/2) where
  // joints and forces attach; each is represented by the FE node nearest to it (within half an
  // element in u and in v; exact at corners, edges' ends and any (i/fe_nu, j/fe_nv)).
  std::vector<std::array<double, 2>> interface_uv;
  // Per point: whether what attaches there uses the marker's orientation (the node's 3
  // rotations are interface dofs too) or only its position (3 translations). Empty: all.
  std::vector<bool> interface_rotations;
};

// Modes of the plate, mass-normalized (Kaa = diag(omega^2), frequencies_hz = omega / 2 pi),
// signs and degenerate pairs fixed deterministically.
//  "free": the `modes` lowest free-free elastic modes; the 6 rigid-body modes are dropped
//    (throws std::runtime_error if the FE model does not have exactly 6 near-zero ones). The
//    modes satisfy the mean-axis conditions sum m Phi = 0, sum (m u0 x Phi + J Psi) = 0.
//  "craig-bampton": `modes` fixed-interface normal modes + static constraint modes of the
//    interface dofs of each interface node (translations, and rotations where
//    interface_rotations says so or the rigid motions need them: craig_bampton.h), K and M
//    projected on them and the reduced eigenproblem
//    solved (orthonormalized, as ADAMS does); the 6 rigid modes dropped, the `modes` lowest
//    kept. Without interface points: the free set (said in `description`).
// ModalBasis::nodes: one per FE node; at(u, v): the element's own shape functions, throws
// std::invalid_argument outside [0, 1]^2 (1e-12 slack).
// Throws std::invalid_argument on bad input (non-positive sizes or material, nu outside
// (-1, 0.5), fewer than 1 element or mode, too many modes, unknown mode_set, interface points
// outside [0, 1]^2, a rotation flag count that is neither 0 nor that of interface_uv).
ModalBasis plateModes(const PlateModalInput& in);

// The FE stiffness (N/m, N, N m per dof) and mass (kg, kg m, kg m^2) matrices over the 6 dofs
// of every node, dof 6 n + k, free-free. Uses only the geometry, material and mesh of `in`;
// throws std::invalid_argument on bad ones.
void plateFeMatrices(const PlateModalInput& in, Eigen::SparseMatrix<double>& K,
                     Eigen::SparseMatrix<double>& M);

}  // namespace flexmbd
