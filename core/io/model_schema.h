// A description of the model file format (interfaces.md section 1) as JSON, for what edits or
// checks model files without parsing them: the server answers GET /api/schema with it, and the
// web page's editor uses it for completion and hints. It is generated from the definition
// tables the parser applies (core/io/model_io_tables.h), so it lists exactly the keys
// io::parseModel accepts. This header does not expose the JSON library.
//
// Layout:
//   { "format": "flexmbd model", "version": 1, "root": "model",
//     "definitions": { NAME: DEFINITION, ... }, "formulations": [FORMULATION, ...] }
// A DEFINITION is an object with a fixed set of keys:
//   { "fields": [FIELD, ...] }
// or one whose keys depend on a discriminating key (a body's "type"):
//   { "discriminator": "type", "common": [FIELD, ...],
//     "kinds": { "rigid": { "fields": [FIELD, ...] }, ... },
//     "implicit_kind": "explicit", "implicit_when": "area" }
// where "common" lists the keys of every kind (possibly none), and "kinds" the keys each kind
// accepts besides them, in the order the parser reads them. The discriminator is required, and
// must name one of "kinds"; when "implicit_kind" is given (sections) and the discriminator is
// absent, an object holding the key "implicit_when" is of kind "implicit_kind".
// A FIELD:
//   { "key": "t_end", "type": "number", "required": false,
//     "constraint": "> 0", "default": 1, "object": "solver" }
// "type" is as the docs say it ("number", "integer", "boolean", "string", "array of 3 numbers",
// "number or expression of t", "object", "array"); "constraint" is a human-readable rule
// ("> 0", "one of a, b"); "default" is the value an absent optional key takes, as a JSON value
// ([0, 0, -9.81], "generalized-alpha", 1e-08); "object" names the definition of a nested
// object ("type": "object") or of the items of a list ("type": "array"). "constraint", "default" and
// "object" are left out when there is none; an optional key without "default" is left unset
// (or its default depends on other keys, see docs/model-format.md). Rules across keys (a rigid
// body's mass and inertia, or shape and density; points needing s or uv by the body they name)
// are in docs/model-format.md, not here.
// A FORMULATION (one per line of core/bodies/registry.cpp, in its order), what a beam's or
// plate's "formulation": {"type": NAME} may be:
//   { "name": "modal", "body_types": ["beam", "plate"], "count_key": "modes", "count_size": 1,
//     "keys": { "beam": ["modes", ...], "plate": [...] }, "drawing": "modal-mesh" }
// "count_key" is the key a shorthand's count sets ("modal:4", "ancf-plate:2x2": "count_size"
// integers), null when it takes none (rigid); "keys" are the formulation keys it reads per
// body type; "drawing" is the `drawing` kind of its bodies in the scene message.
#pragma once

#include <string>

namespace flexmbd::io {

// The schema described above, as JSON text (indented). The same text on every call.
std::string modelSchema();

}  // namespace flexmbd::io
