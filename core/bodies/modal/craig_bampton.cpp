#include "bodies/modal/craig_bampton.h"

#include <algorithm>
#include <stdexcept>

namespace flexmbd {

namespace {

// Rank of the rows `dofs` of R, relative to its largest singular value.
int rankOn(const Eigen::MatrixXd& R, const std::vector<int>& dofs) {
  if (dofs.empty()) return 0;
  Eigen::MatrixXd Rb(dofs.size(), R.cols());
  for (size_t i = 0; i < dofs.size(); ++i) Rb.row(i) = R.row(dofs[i]);
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Rb);
  qr.setThreshold(1e-9);
  return static_cast<int>(qr.rank());
}

}  // namespace

std::vector<int> interfaceDofs(const std::vector<int>& nodes, const std::vector<char>& rotations,
                               const Eigen::MatrixXd& R) {
  if (!rotations.empty() && rotations.size() != nodes.size())
    throw std::invalid_argument("interfaceDofs: one rotation flag per interface node");
  const auto rotates = [&](size_t i) { return rotations.empty() || rotations[i]; };
  // What the attachments need.
  std::vector<int> dofs;
  for (size_t i = 0; i < nodes.size(); ++i)
    for (int k = 0; k < (rotates(i) ? 6 : 3); ++k) dofs.push_back(6 * nodes[i] + k);
  // The rotations that hold the rigid motions the translations leave free.
  const int full = static_cast<int>(R.cols());
  int rank = rankOn(R, dofs);
  for (size_t i = 0; i < nodes.size() && rank < full; ++i) {
    if (rotates(i)) continue;
    for (int k = 3; k < 6 && rank < full; ++k) {
      dofs.push_back(6 * nodes[i] + k);
      const int r = rankOn(R, dofs);
      if (r > rank)
        rank = r;
      else
        dofs.pop_back();
    }
  }
  std::sort(dofs.begin(), dofs.end());
  return dofs;
}

}  // namespace flexmbd
