#include "model/data.h"

namespace flexmbd {

Data::Data(const Model& model, int threads) {
  if (threads == 0) threads = ThreadPool::hardwareThreads();
  bool large = false;
  for (const auto& b : model.bodies) large = large || b->matrixBlocks().size() >= kParallelBlocks;
  if (threads > 1 && large) pool = std::make_unique<ThreadPool>(threads);
  const int n = model.n, m = model.m;
  q = v = Q = VecX::Zero(n);
  phi = phi_t = gamma = VecX::Zero(m);
  for (const auto& c : model.constraints) {
    ConstraintTerms tm;
    tm.phi = tm.phi_t = tm.gamma = VecX::Zero(c->rows());
    tm.J = MatX::Zero(c->rows(), c->pairSize());
    terms.push_back(std::move(tm));
    pair_H.push_back(MatX::Zero(c->pairSize(), c->pairSize()));
    pair_vec.push_back(VecX::Zero(c->pairSize()));
    joint_ws.push_back(c->makeWorkspace());
  }
  for (const auto& f : model.forces) {
    pair_H.push_back(MatX::Zero(f->pairSize(), f->pairSize()));
    force_Q.push_back(VecX::Zero(f->pairSize()));
    force_ws.push_back(f->makeWorkspace());
  }
  for (const auto& b : model.bodies) {
    intr_J.push_back(MatX::Zero(b->intrinsicRows(), b->size()));
    std::vector<MatX> blocks;
    for (const auto& idx : b->matrixBlocks()) blocks.push_back(MatX::Zero(idx.size(), idx.size()));
    body_blocks.push_back(std::move(blocks));
    body_ws.push_back(b->makeWorkspace());
    body_ws.back()->pool = pool.get();
  }
  kkt = model.pattern.structure();
  inactive_local.assign(model.constraints.size(), {});
}

}  // namespace flexmbd
