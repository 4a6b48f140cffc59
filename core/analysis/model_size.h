// The size check done on a spec before anything is built or allocated: every body's
// coordinates and bytes from its formulation's descriptor (SizeEstimate, bodies/descriptor.h),
// the KKT matrix's size and nonzeros, and the memory a run needs. A model above the limit is
// refused with the path of the key that makes it large, so that a client cannot make the
// server allocate what the machine does not have.
#pragma once

#include <string>
#include <vector>

#include "model/spec.h"

namespace flexmbd {

struct SizeLimits {
  double max_bytes = 4e9;  // memory a model may need (B); the CLI and the server default
  // How the limit is raised, for the message ("serve --max-model-gb").
  std::string raise_with = "--max-model-gb";
};

struct ModelSize {
  double coordinates = 0;  // n
  double rows = 0;         // m (joints at most 6 rows each, one per Euler parameter set)
  double nonzeros = 0;     // of the KKT matrix
  double bytes = 0;        // memory the run needs, about
};

ModelSize estimateModelSize(const spec::Model& model);

// The problems: a body above the limit (at its formulation key: "bodies.beam.formulation.
// elements: 100000000 elements need about 1.2e3 GB; the limit is 4 GB (--max-model-gb)"),
// else a whole model above it (at "bodies"). Empty when the model fits. Does not throw.
std::vector<spec::Issue> checkModelSize(const spec::Model& model, const SizeLimits& limits);

}  // namespace flexmbd
