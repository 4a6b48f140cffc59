// The content of a modes file (docs/modes-file.md): the nodes of a finite-element model made
// by another program, with lumped masses, and either its mode shapes and frequencies or its
// stiffness (and mass) matrix. Plain structs filled by core/io (io/modes_file_io.h) and turned
// into a ModalBasis by bodies/modal/modes_file.h. Nothing here knows JSON. Every item keeps
// `path`, the JSON path it was read from inside the modes file ("nodes[3]", "modes[1]"), so
// that later errors can name where the problem is.
//
// Frame: everything is in the body frame of the beam or plate the file is used by. Its origin
// is the beam's midpoint (the plate's centre); x is along the beam (along the plate's u), z is
// the beam's "up" (the plate's normal, u x v), y = z x x. Units are SI: m, kg, kg m^2, Hz.
//
// Node dofs, for the matrices: 3 per node (ux, uy, uz) or 6 per node (ux, uy, uz, rx, ry, rz:
// small displacement in m, then small rotation vector in rad), node-major: dof k of node i is
// row d * i + k, with d = 3 or 6.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "model/spec.h"

namespace flexmbd::spec {

// One node of the file's FE model: a lump of the body's mass.
struct ModesNode {
  std::string path;              // "nodes[3]"
  Vec3 position{0.0, 0.0, 0.0};  // m, undeformed, body frame
  double mass = 0.0;             // kg, lumped, >= 0
  // kg m^2, lumped rotary inertia about the node, body axes, row-major, symmetric positive
  // semidefinite (stored symmetrized); absent = a point mass.
  std::optional<std::array<double, 9>> inertia;
};

// One mode given by the file: its frequency and its shape at every node.
struct ModeShapeData {
  std::string path;           // "modes[1]"
  double frequency_hz = 0.0;  // Hz, >= 0
  // One entry per node, in the order of `nodes`: [dx, dy, dz] (any length unit, the shape is
  // re-normalized) then [rx, ry, rz] (rad per the same unit); rotations not given are 0.
  std::vector<std::array<double, 6>> shape;
  std::vector<bool> has_rotations;  // per node: the file gave 6 components
};

// A symmetric matrix over the node dofs (see the dof order above), stored dense.
struct DofMatrix {
  std::string path;            // "stiffness", "mass_matrix"
  int size = 0;                // rows = columns = 3 or 6 times the number of nodes
  std::vector<double> values;  // size * size, row-major, symmetric (stored symmetrized)
  bool triplets = false;       // the file gave it as triplets (else dense rows)

  int dofsPerNode(std::size_t nodes) const {
    return nodes == 0 ? 0 : size / static_cast<int>(nodes);
  }
  double operator()(int i, int j) const {
    return values[static_cast<std::size_t>(i) * static_cast<std::size_t>(size) +
                  static_cast<std::size_t>(j)];
  }
};

// A large sparse symmetric matrix over the node dofs of a solid mesh (3 per node, node-major:
// dof k of node i is 3 i + k), one triangle stored (row <= column), for Craig-Bampton modes
// computed from another program's matrices (CalculiX's .sti and .mas).
struct SparseDofMatrix {
  std::string path;  // "beam.sti"
  int size = 0;      // 3 times the number of nodes
  std::vector<int> rows, columns;  // from 0, row <= column
  std::vector<double> values;
};

// The whole file: `nodes`, and either `modes` or `stiffness` (with an optional `mass_matrix`;
// without it the lumped node masses and inertias are the mass matrix).
struct ModesData {
  std::string description;
  // The nodes have no rotational dofs (a solid mesh, e.g. CalculiX's .frd): the rotation at a
  // point of a beam is the least-squares rigid rotation of the nodes of its cross-section.
  bool solid = false;
  // The shapes of `modes` have unit modal mass with respect to the other program's own
  // (consistent) mass matrix, so that Phi^T K Phi = diag(omega^2) (CalculiX's eigenmodes): the
  // body's modal stiffness is then that of the shapes after they are orthonormalized with
  // respect to the node masses.
  bool mass_normalized = false;
  // A solid mesh's stiffness (N/m) and consistent mass (kg) matrices over the node
  // translations, when the other program wrote them: Craig-Bampton modes are computed from
  // them (`modes` still holds the other program's free modes).
  std::optional<SparseDofMatrix> solid_stiffness, solid_mass;
  std::vector<ModesNode> nodes;
  std::vector<ModeShapeData> modes;      // empty when the file gives matrices
  std::optional<DofMatrix> stiffness;    // N/m, N/rad, N m/rad over the node dofs
  std::optional<DofMatrix> mass_matrix;  // kg, kg m, kg m^2 over the node dofs

  bool hasMatrices() const { return stiffness.has_value(); }
};

}  // namespace flexmbd::spec
