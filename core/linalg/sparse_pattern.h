// The structure of a sparse matrix fixed at compile time, filled block by block.
// Elements declare dense blocks (lists of global rows and columns) once; the pattern is the
// union of all blocks, in compressed-column form. The pattern holds the structure only (it is
// part of the frozen model); the values live in a matrix made from structure() for each Data.
// At assembly each element adds its dense block through the slots it was given: no search, no
// allocation.
#pragma once

#include <vector>

#include <Eigen/Dense>
#include <Eigen/SparseCore>

namespace flexmbd {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

class SparsePattern {
 public:
  using BlockId = int;

  explicit SparsePattern(int size = 0) : size_(size) {}

  // Declares a dense block; returns its id (valid after finalize()).
  BlockId addBlock(std::vector<int> rows, std::vector<int> cols);
  // Builds the compressed pattern (all values zero) and every block's slots.
  void finalize();

  // The compressed pattern, all values zero: copy it to get a values matrix.
  const SparseMatrix& structure() const { return structure_; }
  static void setZero(SparseMatrix& A) {
    std::fill(A.valuePtr(), A.valuePtr() + A.nonZeros(), 0.0);
  }

  // Adds c * B to a block of A (a copy of structure(); B is rows x cols of the declaration).
  template <class Derived>
  void add(SparseMatrix& A, BlockId id, const Eigen::MatrixBase<Derived>& B,
           double c = 1.0) const {
    const Block& b = blocks_[id];
    double* values = A.valuePtr();
    const int nr = static_cast<int>(b.rows.size());
    for (int j = 0; j < static_cast<int>(b.cols.size()); ++j)
      for (int i = 0; i < nr; ++i) values[b.slots[j * nr + i]] += c * B(i, j);
  }
  // Adds c * B^T to a block declared with (cols, rows) of B.
  template <class Derived>
  void addTransposed(SparseMatrix& A, BlockId id, const Eigen::MatrixBase<Derived>& B,
                     double c = 1.0) const {
    add(A, id, B.transpose(), c);
  }

  int size() const { return size_; }

 private:
  struct Block {
    std::vector<int> rows, cols, slots;
  };
  int size_;
  std::vector<Block> blocks_;
  SparseMatrix structure_;
};

}  // namespace flexmbd
