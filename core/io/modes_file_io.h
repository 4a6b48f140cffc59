// Modes files (docs/modes-file.md) to ModesData: the nodes, lumped masses and modes (or
// matrices) of a finite-element model made by another program, for a modal body's
// `"formulation": {"type": "modal", "modes_file": ...}`.
// This header does not expose the JSON library: engine code may include it.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "model/modes_data.h"
#include "model/spec.h"

namespace flexmbd::io {

// Parses a modes file's text into `out` (reset first). Returns every problem found, each with
// its JSON path inside the modes file ("nodes[3].mass", "modes[1].shape[7]", "stiffness[2][5]",
// "" for the file as a whole); an empty vector means the file is valid, and `out` then holds
// it (matrices symmetrized, inertias as 3x3 tensors). Checks: JSON syntax, duplicate and
// unknown keys, types and array lengths, finite numbers, masses and frequencies >= 0, a total
// mass > 0, inertias symmetric positive semidefinite, one shape entry per node, no all-zero
// shape, matrices square with 3 or 6 rows per node and symmetric, exactly one of `modes` and
// `stiffness`. Numerical properties that need a solve (a positive definite mass matrix, a
// positive semidefinite stiffness) are checked by basisFromModesData. Does not throw on bad
// input.
std::vector<spec::Issue> parseModesFile(const std::string& text, spec::ModesData& out);

// As above, and `stiffness` or `mass_matrix` may also be a string: the name of a Matrix Market
// file (io/matrix_market_io.h), whose text `readReferenced(name)` returns (it throws
// std::exception when the file cannot be read; the message is reported at the key). Its
// problems are reported as "stiffness: K.mtx: line 7: ...". Without `readReferenced` (the
// overload above) a string is an error.
std::vector<spec::Issue> parseModesFile(
    const std::string& text, spec::ModesData& out,
    const std::function<std::string(const std::string&)>& readReferenced);

}  // namespace flexmbd::io
