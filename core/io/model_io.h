// Model files (interfaces.md section 1) to spec structs, and --set overrides (section 2).
// This header does not expose the JSON library: engine code may include it.
// The accepted keys, their types and constraints are listed in docs/model-format.md.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "model/spec.h"

namespace flexmbd::io {

// Parses a model file's text into `out` (reset first). Returns every problem found, each
// with its JSON path ("bodies.ball.mass", "bodies[2]" for an item without a usable name,
// "" for the file as a whole); an empty vector means the model is valid. Does not throw on
// bad input.
std::vector<spec::Issue> parseModel(const std::string& text, spec::Model& out);

// Applies --set overrides, each (PATH, VALUE) as written on the command line, to model text.
// PATH is dotted; inside bodies, joints, forces and sensors a segment selects an item by
// `name` (or by index "0", "1", ...). VALUE is read as JSON when it parses, else as a string.
// Returns every problem (a path that names nothing, a model that is not valid JSON); on
// success `text` is replaced by the new JSON text, otherwise it is left untouched.
std::vector<spec::Issue> applyOverrides(
    std::string& text, const std::vector<std::pair<std::string, std::string>>& sets);

// Reads a whole file. Throws std::runtime_error naming the file and the reason when it cannot
// be read.
std::string readFile(const std::string& path);

}  // namespace flexmbd::io
