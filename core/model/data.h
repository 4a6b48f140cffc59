// Everything an evaluation of a Model writes (MuJoCo's mjData, Pinocchio's Data): the
// evaluation point, forces and constraint terms, every element's workspace, the KKT values,
// and the state of this run (load factor, rows turned off). Allocated once when made from the
// model; nothing allocates in a step. One Data per run: two runs of one Model on two threads
// each have their own.
#pragma once

#include <memory>
#include <vector>

#include "model/model.h"
#include "util/thread_pool.h"

namespace flexmbd {

struct Data {
  // threads: for the element loops of large bodies (0: the machine's hardware threads); the
  // pool is started only when a body has at least kParallelBlocks element blocks.
  explicit Data(const Model& model, int threads = 1);
  static constexpr size_t kParallelBlocks = 64;

  // Evaluation point of the last evaluate().
  double t = 0.0;  // s
  VecX q, v;       // coordinates and velocities (n)

  // Results of the last evaluate().
  VecX Q;                             // generalized forces (n)
  VecX phi, phi_t, gamma;             // Phi, Phi_t and gamma of Eq. (9) (m)
  std::vector<ConstraintTerms> terms;  // per joint: phi, phi_t, gamma (rows), J (rows x n_ab)
  std::vector<MatX> intr_J;           // per body: intrinsic Phi_q (intrinsicRows x size)

  // Scratch of the assembly.
  std::vector<std::vector<MatX>> body_blocks;  // per body: one matrix per matrixBlocks() entry
  std::vector<MatX> pair_H;    // per joint, then per force: Hessian / Jacobian (n_ab x n_ab)
  std::vector<VecX> pair_vec;  // per joint: a pair-local vector (n_ab)
  std::vector<VecX> force_Q;   // per force: its generalized force (n_ab)

  // Elements' workspaces (with their own expression evaluators).
  std::vector<std::unique_ptr<Workspace>> body_ws;   // per body (nbody)
  std::vector<ConstraintWorkspace> joint_ws;         // per joint (njoint)
  std::vector<std::unique_ptr<Workspace>> force_ws;  // per force (nforce)

  // KKT values in model.pattern's structure ((n + m) square).
  SparseMatrix kkt;

  // The run's threads (null: this thread only); every body workspace points to it.
  std::unique_ptr<ThreadPool> pool;

  // State of this run.
  double load_factor = 1.0;        // scales gravity and applied loads (static load stepping)
  std::vector<int> inactive_rows;  // joint rows turned off (found redundant at t = 0)
  std::vector<std::vector<int>> inactive_local;  // per joint: its inactive local rows
  std::vector<int> held_kkt;  // their KKT rows (n + row), ascending
};

}  // namespace flexmbd
