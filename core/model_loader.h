// The one way from a model file to a simulation: text -> problems (with paths) -> spec ->
// compiled Simulation. The CLI, the server (validation, runs, batches, trade-offs), the
// benchmarks and the tests load models through here.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "analysis/model_size.h"
#include "io/model_io.h"
#include "model/spec.h"
#include "simulation.h"

namespace flexmbd {

struct LoadedModel {
  std::vector<spec::Issue> issues;   // every problem, with its path; empty when loaded
  spec::Model spec;                  // the spec read (complete when issues is empty)
  std::unique_ptr<Simulation> sim;   // compiled, when asked for and valid
  bool ok() const { return issues.empty(); }
};

enum class Compile { No, Yes };

// Parses `text`, applies `sets` to the spec (io::applyOverrides), refuses a model above
// `limits` (analysis/model_size.h) before anything is built, reads the files it names (modes
// files, relative to base_dir unless absolute) and, with Compile::Yes, compiles it. Stops at
// the first step with problems. Does not throw.
LoadedModel loadModel(const std::string& text, const std::string& base_dir,
                      const io::Overrides& sets = {}, Compile compile = Compile::Yes,
                      const SizeLimits& limits = {});

// A variant of a loaded spec: `sets` applied to a copy of `base`, the files it names read
// (those it holds already are kept), compiled with Compile::Yes. The text is not parsed again.
LoadedModel loadVariant(const spec::Model& base, const std::string& base_dir,
                        const io::Overrides& sets, Compile compile = Compile::Yes,
                        const SizeLimits& limits = {});

}  // namespace flexmbd
