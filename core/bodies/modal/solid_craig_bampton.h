// Craig-Bampton modes of a solid mesh from another program's stiffness and mass matrices
// (model/modes_data.h: solid_stiffness, solid_mass; CalculiX's .sti and .mas), for a modal
// beam whose modes file is such a mesh (modes_file.h). Compile-time work only.
//
// A solid mesh has no rotational dofs, and a joint holds a point of the beam's axis with the
// orientation of its cross-section. So each interface station gets 6 dofs (t, theta): t the
// translation of its node on the axis, theta the least-squares rigid rotation of the nodes of
// the cross-section through it (as CalculiX's *DISTRIBUTING COUPLING defines a section's
// rotation). They enter by a change of coordinates, not a constraint: theta replaces 3 of the
// section's node translations, the section still deforms (a rigid section, as *RIGID BODY or
// Nastran's RBE2, stiffened the seed's beam by 0.6 %). Its interface dofs are t, and theta
// where the attachment uses its orientation (or the rigid motions need it: craig_bampton.h);
// the other dofs are interior. The basis: fixed-interface normal modes plus one static
// constraint mode per interface dof, orthonormalized by the reduced eigenproblem, rigid-body
// modes dropped, all the others kept (as the built-in beam's craig-bampton set).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "model/modes_data.h"

namespace flexmbd {

struct SolidInterface {
  Eigen::Vector3d point;  // m, body frame: the station on the axis (a node of the mesh)
  bool rotations = true;  // the attachment uses the section's orientation
};

struct SolidModes {
  Eigen::MatrixXd shapes;          // 3 N x k, node translations (node-major), M-orthonormal
  Eigen::VectorXd frequencies_hz;  // k, ascending, of the reduced problem with d's matrices
  std::string how;                 // for the body's description
};

// The Craig-Bampton modes of d.solid_stiffness and d.solid_mass with `fixed_interface` normal
// modes (fewer if the interior has fewer dofs) and the interface sections of `interfaces`:
// the nodes whose x is the point's within `tolerance` (m). Throws std::invalid_argument when d
// has no matrices, a section has fewer than 3 nodes not on a line, sections share nodes, the
// interior is not held by the interface (K_ii singular), or the 6 lowest eigenvalues of the
// reduced problem are not rigid-body modes.
SolidModes solidCraigBampton(const spec::ModesData& d, const std::vector<SolidInterface>& interfaces,
                             int fixed_interface, double tolerance);

}  // namespace flexmbd
