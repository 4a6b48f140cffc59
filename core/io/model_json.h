// Internal to core/io: the model as a JSON value, both ways, and --set overrides applied to
// such a value. model_writer.cpp writes, model_io.cpp reads and overrides.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "io/model_io_reader.h"

namespace flexmbd::io::detail {

// The spec as the JSON value a model file holds (model_writer.h says which keys).
Json modelJson(const spec::Model& model);

// Reads a parsed model document into `out` (reset first): the tables, then the references
// across items. Returns every problem; does not throw.
Issues readModel(const Json& doc, spec::Model& out);

// Applies (PATH, VALUE) overrides to a model document (model_io.h says how); problems of
// paths that name nothing go to `issues`, the others are applied.
void applyOverrides(Json& doc, const std::vector<std::pair<std::string, std::string>>& sets,
                    Issues& issues);

}  // namespace flexmbd::io::detail
