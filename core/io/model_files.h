// Files a model refers to, read after parsing: the modes files of modal bodies
// (`formulation.modes_file`, docs/modes-file.md).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "model/spec.h"

namespace flexmbd::io {

// Reads and parses every body's modes_file, relative to base_dir unless absolute, into its
// formulation's modes_data (bodies that hold their data already are skipped). Returns every problem, each with the body's path and the file's
// own path inside it ("bodies.rod.formulation.modes_file: rod.json: nodes[3].mass: ...").
// Does not throw.
// Largest modes file read (bytes): larger ones are refused before they are read.
constexpr std::uintmax_t kMaxModesFileBytes = 256ull << 20;

std::vector<spec::Issue> loadReferencedFiles(spec::Model& model, const std::string& base_dir);

// The directory part of a file path ("." when it has none).
std::string directoryOf(const std::string& path);

}  // namespace flexmbd::io
