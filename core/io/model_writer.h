// Spec structs to model files (interfaces.md section 1; docs/model-format.md): the inverse of
// io::parseModel. Every key the reader accepts is written when its value is set, in the order
// of the reader's tables; parseModel(writeModel(m)) gives `m` back (paths included). Numbers
// are written in their shortest exact form and expressions keep their text. A modal body with
// a `modes_file` writes that key, not the data read from it (loadReferencedFiles reads it
// again). This header does not expose the JSON library.
#pragma once

#include <string>

#include "model/spec.h"

namespace flexmbd::io {

// The model as JSON text, indented by 2. Does not throw for a spec the reader produced.
std::string writeModel(const spec::Model& model);

}  // namespace flexmbd::io
