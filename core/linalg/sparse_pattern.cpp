#include "linalg/sparse_pattern.h"

#include <algorithm>
#include <stdexcept>

namespace flexmbd {

SparsePattern::BlockId SparsePattern::addBlock(std::vector<int> rows, std::vector<int> cols) {
  blocks_.push_back({std::move(rows), std::move(cols), {}});
  return static_cast<BlockId>(blocks_.size()) - 1;
}

void SparsePattern::finalize() {
  // Union of all block entries, then the slot of every block entry in the value array.
  std::vector<Eigen::Triplet<double, int>> entries;
  for (const Block& b : blocks_)
    for (int c : b.cols)
      for (int r : b.rows) entries.emplace_back(r, c, 0.0);
  structure_.resize(size_, size_);
  structure_.setFromTriplets(entries.begin(), entries.end());
  structure_.makeCompressed();
  const int* outer = structure_.outerIndexPtr();
  const int* inner = structure_.innerIndexPtr();
  for (Block& b : blocks_) {
    b.slots.resize(b.rows.size() * b.cols.size());
    for (size_t j = 0; j < b.cols.size(); ++j) {
      const int c = b.cols[j];
      for (size_t i = 0; i < b.rows.size(); ++i) {
        const int* pos = std::lower_bound(inner + outer[c], inner + outer[c + 1], b.rows[i]);
        b.slots[j * b.rows.size() + i] = static_cast<int>(pos - inner);
      }
    }
  }
}

}  // namespace flexmbd
