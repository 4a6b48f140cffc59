// Internal to core/io: the definitions of the model format, one per object type
// (interfaces.md section 1; docs/model-format.md), and the steps of parseModel around them.
#pragma once

#include <string>
#include <variant>
#include <vector>

#include "io/model_io_reader.h"
#include "model/spec.h"

namespace flexmbd::io::detail {

// The whole file and its solver settings (model_io.cpp).
const Table<spec::Model>& modelTable();
const Table<spec::Solver>& solverTable();

// Bodies and what they are made of (model_io_bodies.cpp).
const Kinds<spec::Body>& bodyKinds();
const Kinds<spec::Shape>& shapeKinds();
const Kinds<spec::Section>& sectionKinds();
const Table<spec::Material>& materialTable();
const Table<spec::Damping>& dampingTable();
const Table<spec::Formulation>& beamFormulationTable();
const Table<spec::Formulation>& plateFormulationTable();

// Points, joints, forces, sensors (model_io_links.cpp).
const Table<spec::PointRef>& pointTable();
const Kinds<spec::Joint>& jointKinds();
const Kinds<spec::Force>& forceKinds();
const Kinds<spec::Sensor>& sensorKinds();

// Checks across items, after every list was read: each point lies on a declared body, sensors
// name declared bodies and joints.
void checkReferences(const Json& doc, const spec::Model& model, Issues& issues);

// Parsing the text (model_io_document.cpp).
// One step of a path: an object key or an array index.
using PathStep = std::variant<std::string, std::size_t>;
// Parses model text into `doc`, recording "empty model file", syntax errors (with line and
// column), duplicate keys, and marking number literals too large for a double (kOverflowMark).
bool parseDocument(const std::string& text, Json& doc, Issues& issues);
// The path of `steps` in `doc` as problems name it: items of the top-level lists by name.
std::string renderPath(const Json& doc, const std::vector<PathStep>& steps);

}  // namespace flexmbd::io::detail
