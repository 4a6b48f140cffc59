#include "model_loader.h"

#include "analysis/model_size.h"
#include "io/model_files.h"

namespace flexmbd {

namespace {

// The steps after parsing: overrides, the size check, referenced files, compile.
void finish(LoadedModel& m, const std::string& base_dir, const io::Overrides& sets,
            Compile compile, const SizeLimits& limits) {
  if (m.ok() && !sets.empty()) m.issues = io::applyOverrides(m.spec, sets);
  if (m.ok()) m.issues = checkModelSize(m.spec, limits);
  if (m.ok()) m.issues = io::loadReferencedFiles(m.spec, base_dir);
  if (m.ok() && compile == Compile::Yes) m.sim = Simulation::create(m.spec, m.issues);
}

}  // namespace

LoadedModel loadModel(const std::string& text, const std::string& base_dir,
                      const io::Overrides& sets, Compile compile, const SizeLimits& limits) {
  LoadedModel m;
  m.issues = io::parseModel(text, m.spec);
  finish(m, base_dir, sets, compile, limits);
  return m;
}

LoadedModel loadVariant(const spec::Model& base, const std::string& base_dir,
                        const io::Overrides& sets, Compile compile, const SizeLimits& limits) {
  LoadedModel m;
  m.spec = base;
  finish(m, base_dir, sets, compile, limits);
  return m;
}

}  // namespace flexmbd
