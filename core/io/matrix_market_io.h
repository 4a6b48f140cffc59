// Sparse matrices written by other finite-element programs, as text: Matrix Market coordinate
// files (.mtx, https://math.nist.gov/MatrixMarket/formats.html) and CalculiX's .sti / .mas
// (`*FREQUENCY, SOLVER=MATRIXSTORAGE`: one "row column value" per line, from 1, the upper
// triangle, no header). For modes files (docs/modes-file.md). No JSON here.
#pragma once

#include <string>
#include <vector>

#include "model/spec.h"

namespace flexmbd::io {

// Entries of a sparse matrix, indices from 0, in the order read (repeated places are kept:
// an assembly adds them up).
struct CoordinateMatrix {
  int rows = 0, columns = 0;
  std::vector<int> row, column;
  std::vector<double> value;
  bool symmetric = false;  // only one triangle is given (Matrix Market "symmetric", CalculiX)
};

// Parses a Matrix Market file: the banner "%%MatrixMarket matrix coordinate real|integer
// general|symmetric", comment lines (%), the size line "rows columns entries", then that many
// "row column value" lines (indices from 1). Returns every problem (at most 20), each with path
// "line N" (from 1), or "" for the file as a whole: a missing or unsupported banner (array,
// complex, pattern, skew-symmetric, hermitian are refused), a bad size line, indices out of
// range or not integers, values that are not finite numbers, a symmetric file's entry above
// the diagonal, too few or too many entries. Does not throw.
std::vector<spec::Issue> parseMatrixMarket(const std::string& text, CoordinateMatrix& out);

// Parses a CalculiX .sti or .mas file: "row column value" lines, indices from 1, row <=
// column. `size` is the number of equations (the lines of the .dof file). Problems as above.
std::vector<spec::Issue> parseCalculixMatrix(const std::string& text, int size,
                                             CoordinateMatrix& out);

}  // namespace flexmbd::io
