// The frozen compiled model (MuJoCo's mjModel, Pinocchio's Model): the bodies, joints and
// force elements of a spec::Model (model/spec.h, the editable description) with their
// coordinate offsets, constraint rows and the KKT sparse pattern with each element's blocks.
// Built once by compileSystem (model/compile.h), then const: everything reached through a
// `const Model&` is safe to use from several threads at once. What an evaluation writes
// lives in a Data (model/data.h), one per run.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "bodies/formulation.h"
#include "constraints/constraint.h"
#include "forces/force.h"
#include "linalg/sparse_pattern.h"

namespace flexmbd {

struct Model {
  // Elements (nbody, njoint, nforce).
  std::vector<std::unique_ptr<const Body>> bodies;              // body 0 is the ground (nbody)
  std::vector<std::unique_ptr<const Constraint>> constraints;  // joints, model order (njoint)
  std::vector<std::unique_ptr<const ForceElement>> forces;     // force elements (nforce)
  Vec3 gravity = Vec3(0, 0, -9.81);                             // m/s^2, world axes

  // Sizes and layout: q = bodies' coordinates in order; Phi = joints' rows, then intrinsic rows.
  int n = 0;                     // generalized coordinates (size of q, v, a)
  int m = 0;                     // constraint rows (size of Phi, lambda)
  std::vector<int> body_offset;  // first coordinate in q of each body (nbody)
  std::vector<int> joint_row;    // first row in Phi of each joint (njoint)
  std::vector<int> body_row;     // first row in Phi of each body's intrinsic rows (nbody)
  int joint_rows = 0;            // rows of all joints (the intrinsic rows follow)
  VecX scale;                    // per-coordinate scale for error norms, m or 1 (n)

  // The KKT matrix's structure ((n + m) square) and each element's blocks in it.
  SparsePattern pattern;
  std::vector<std::vector<int>> body_blocks;  // ids of each body's matrixBlocks() (nbody x nblk)
  std::vector<int> intr_J, intr_JT;           // intrinsic Phi_q and its transpose (nbody)
  std::vector<int> joint_J, joint_JT;         // joint Phi_q (rows x n_ab), transpose (njoint)
  std::vector<int> joint_H;                   // joint Hessian d(Phi_q^T lambda)/dq (njoint)
  std::vector<int> joint_diag;                // KKT diagonal of each joint row (joint_rows)
  std::vector<int> force_block;               // force Jacobian (n_ab x n_ab) (nforce)

  // Sensors of the spec: marker on its body of each sensor's point, -1 if none (nsensor).
  std::vector<int> sensor_marker;

  int bodyIndex(const std::string& name) const;  // -1 if unknown
  const Body& ground() const { return *bodies[0]; }
};

// Which joint (or body normalization) owns constraint row r, for messages.
std::string rowOwner(const Model& model, int r);
// Initial coordinates and velocities of all bodies (resized to n).
void initialState(const Model& model, VecX& q, VecX& v);

}  // namespace flexmbd
