// A ModalBasis from the content of a modes file (model/modes_data.h, docs/modes-file.md): the
// finite-element model of another program, given by its nodes with lumped masses and either
// its mode shapes and frequencies or its stiffness (and mass) matrix. No JSON here: core/io
// reads the file (io/modes_file_io.h).
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <string>
#include <vector>

#include "bodies/modal/modal_basis.h"
#include "model/modes_data.h"

namespace flexmbd {

// A mode is a rigid-body mode when its frequency is at most this fraction of the highest
// frequency found (the file's modes, or every eigenvalue of the matrices: an eigenvalue at
// most 1e-10 of the largest). Rigid-body modes are dropped, the body frame carries the rigid
// motion; more than 6 of them is an error (a mechanism, or nodes not connected).
inline constexpr double kRigidModeFrequencyRatio = 1e-5;

// Largest mass coupling |Phi_i^T M Phi_j| / sqrt(M_ii M_jj) (i != j, M the lumped node
// masses) of the shapes before orthonormalization that `description` does not mention.
inline constexpr double kModeCouplingTolerance = 1e-6;

// A node stands for a material point within this fraction of the size of the body (the
// diagonal of the nodes' bounding box): a file written with 6 significant digits matches.
inline constexpr double kNodeMatchTolerance = 1e-5;

// The `modes` lowest elastic modes of `d` as a ModalBasis, all in the body frame:
// - mass_points: one per node of the file, m and J its lumped mass (kg) and inertia (kg m^2,
//   zero when absent), u0 its position (m), Phi and Psi its mode shapes; nodes: the same
//   points without mass.
// - modes: the file's `modes`, or the generalized eigenproblem K x = w^2 M x of `stiffness`
//   with M the `mass_matrix`, else the lumped node masses (dofs whose row of M is zero are
//   condensed statically, which is exact for massless dofs); sorted by frequency, rigid-body
//   modes dropped (kRigidModeFrequencyRatio), the lowest `modes` kept.
// - normalization: orthonormalized with respect to the lumped node masses, so that
//   sum m Phi^T Phi + Psi^T J Psi = I, by mass-weighted Gram-Schmidt in order of frequency
//   (a mode changes only by the parts of the lower ones it contains; shapes that are already
//   mass-orthogonal are only scaled). `description` says so when the coupling before exceeded
//   kModeCouplingTolerance. File shapes keep their sign; computed ones have their largest
//   component positive.
// - frequencies_hz and Kaa (1/s^2, unit modal mass): the file's frequencies and
//   diag((2 pi f)^2) (modes); the eigenproblem's frequencies and Phi^T K Phi, diagonal up to
//   round-off (matrices, no mass_matrix). With a mass_matrix (a consistent one differs
//   from the node masses), the kept shapes are rotated within their span so that Phi^T K Phi is
//   diagonal (Rayleigh-Ritz with the node masses, which are the body's inertia): Kaa = diag(w^2)
//   and frequencies_hz are those of the body, and `description` gives both lowest frequencies.
// - at(s, v): throws std::logic_error, the file knows no material coordinates; use the
//   overload with a materialPoint.
// Throws std::invalid_argument, the message naming the file's path ("modes[2]", "stiffness"),
// when `modes` < 0, when the file has fewer elastic modes than `modes`, when a mode has no
// mass at the nodes or is a combination of lower ones, when the mass matrix is not positive
// definite on the dofs with mass, when the massless dofs cannot be condensed, when the
// stiffness has a negative eigenvalue, when there are more than 6 rigid-body modes, or when
// `d` is inconsistent (sizes that io::parseModesFile would have reported).
ModalBasis basisFromModesData(const spec::ModesData& d, int modes);

// As above, with at(s, v) = the node nearest to materialPoint(s, v), the body-frame point (m)
// of the beam at s in [0, 1] (v unused: the modal body passes v = -1 for beams) or of the
// plate at (u, v) = (s, v) in [0, 1]^2. `at` throws std::invalid_argument when the nearest node
// is farther than kNodeMatchTolerance times the size of the body, which is also the case for
// (s, v) outside the body (the message says which node is nearest and how far it is). Of
// nodes at the same place, the first is taken.
ModalBasis basisFromModesData(const spec::ModesData& d, int modes,
                              std::function<Eigen::Vector3d(double s, double v)> materialPoint);

// Which modes a beam takes from its modes file: its formulation's mode_set and the stations of
// its attachments.
struct ModesFileOptions {
  std::string mode_set = "free";  // "free" or "craig-bampton"
  std::vector<double> interface_s;        // s in [0, 1] of each attachment
  std::vector<bool> interface_rotations;  // per station: the attachment uses its orientation
};

// As above. With mode_set "craig-bampton" and a solid mesh that has its matrices
// (d.solid_stiffness, d.solid_mass): the Craig-Bampton modes of solid_craig_bampton.h with
// `modes` fixed-interface modes and each station's section rotation as an interface dof (all
// its elastic modes kept), then orthonormalized with respect to the node masses and rotated within their span
// to make Phi^T K Phi diagonal (Rayleigh-Ritz with the node masses). "craig-bampton" on a
// solid mesh without matrices throws std::invalid_argument; on any other file (which gives
// the modes or small matrices) the file's free modes are used and `description` says so.
// A solid mesh's kept shapes (free or Craig-Bampton) are always rotated within their span so
// that Phi^T K Phi is diagonal with the node masses (the body's inertia), K being
// d.solid_stiffness when given, else known from the file's frequencies when d.mass_normalized
// (Phi^T K Phi = diag(omega^2) for the file's own shapes); the frequencies are then those.
// On a solid mesh at(s, v) gives the node's translation and its section's least-squares
// rotation (d.solid).
ModalBasis basisFromModesData(const spec::ModesData& d, int modes,
                              std::function<Eigen::Vector3d(double s, double v)> materialPoint,
                              const ModesFileOptions& options);

}  // namespace flexmbd
