// Compiles a spec (model/spec.h) once into the frozen Model (model/model.h): bodies with
// their coordinate offsets and markers (for joints, forces and sensors), joints, force
// elements, constraint rows, the sparse pattern and its block ids.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "model/model.h"
#include "model/spec.h"

namespace flexmbd {

// Returns the model, or nullptr with every problem (and its path) added to `errors`.
std::shared_ptr<const Model> compileSystem(const spec::Model& model,
                                           std::vector<spec::Issue>& errors);

// Called once per body after the model's own markers were added and before the model is
// frozen (spec: nullptr for the ground), to add markers a caller needs besides the model's:
// the display points of io/vtk_writer.h. Markers change nothing in a run.
using MarkerHook = std::function<void(const spec::Body* spec, Body& body)>;
// compileSystem with the hook; what the hook throws goes through.
std::shared_ptr<const Model> compileSystem(const spec::Model& model,
                                           std::vector<spec::Issue>& errors,
                                           const MarkerHook& hook);

// World position at t = 0 of a point named in the model. When the point gives no location it
// is `coincident` if given (a joint's b: the point coinciding with a), else the body's
// reference point (rigid: CM; ground: origin). Frame R_W = `frame`.
MarkerSpec resolvePoint(const spec::Model& model, const spec::PointRef& p, const Mat3& frame,
                        const Vec3* coincident);

}  // namespace flexmbd
