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

// --set overrides, each (PATH, VALUE) as written on the command line.
using Overrides = std::vector<std::pair<std::string, std::string>>;

// Applies overrides to a spec: PATH is dotted; inside bodies, joints, forces and sensors a
// segment selects an item by `name` (or by index "0", "1", ...). The path must name a key of
// the model as io::writeModel writes it, or a new key of an object there. VALUE is read as
// JSON when it parses, else as a string. Returns every problem (a path that names nothing,
// then what the changed model breaks, with paths); on success `model` is replaced by the
// changed one (modes read from files kept for bodies whose modes_file is unchanged),
// otherwise it is left untouched.
std::vector<spec::Issue> applyOverrides(spec::Model& model, const Overrides& sets);

// The same on model text, before it is parsed (the text need not be a valid model, only
// JSON): for tests that derive inline models. On success `text` is replaced by the new JSON
// text; a path that names nothing or text that is not JSON leaves it untouched.
std::vector<spec::Issue> applyOverrides(std::string& text, const Overrides& sets);

// Reads a whole file. Throws std::runtime_error naming the file and the reason when it cannot
// be read.
std::string readFile(const std::string& path);

}  // namespace flexmbd::io
