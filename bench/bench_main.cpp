// CPU time per time step of the foundation scenes under each integrator (Google Benchmark).
// Run: scripts/bench (records nothing by itself; results go to docs/benchmarks.md by hand).
#include <benchmark/benchmark.h>

#include <stdexcept>

#include "analysis/initial_conditions.h"
#include "io/model_io.h"
#include "simulation.h"

namespace flexmbd {
namespace {

std::unique_ptr<Simulation> load(const std::string& file, const std::string& integrator) {
  std::string text = io::readFile(std::string(FLEXMBD_MODELS_DIR) + "/" + file);
  spec::Model model;
  auto issues = io::applyOverrides(text, {{"solver.integrator", "\"" + integrator + "\""}});
  if (issues.empty()) issues = io::parseModel(text, model);
  std::unique_ptr<Simulation> sim;
  if (issues.empty()) sim = Simulation::create(model, issues);
  if (!issues.empty()) throw std::runtime_error(file + ": " + issues[0].message);
  return sim;
}

// Steps the scene with the model's own step h; reports the time per step.
void stepScene(benchmark::State& st, const std::string& file, const std::string& integrator) {
  auto sim = load(file, integrator);
  const spec::Solver& so = sim->model().solver;
  IntegratorOptions o;
  o.alpha = so.alpha;
  o.tolerance = so.tolerance;
  o.max_iterations = so.max_iterations;
  auto integ = makeIntegrator(integrator, o);
  State s;
  consistentInitialConditions(sim->system(), s, "klu");
  integ->initialize(sim->system(), s);
  for (auto _ : st) integ->step(sim->system(), s, so.step);
  const IntegratorStats stats = integ->stats();
  st.counters["newton_per_step"] = static_cast<double>(stats.newton_iterations) / stats.steps;
  st.counters["factor_per_step"] = static_cast<double>(stats.factorizations) / stats.steps;
  st.counters["coords"] = sim->system().numCoordinates();
  st.counters["constraints"] = sim->system().numConstraints();
}

}  // namespace
}  // namespace flexmbd

// Registered at start-up, one per scene and integrator.
int registerScenes() {
  const char* scenes[] = {"double-pendulum", "slider-crank", "spatial-fourbar"};
  const char* integrators[] = {"abm-pece", "hht"};
  for (const char* scene : scenes)
    for (const char* integ : integrators)
      benchmark::RegisterBenchmark((std::string(scene) + "/" + integ).c_str(), flexmbd::stepScene,
                                   std::string(scene) + ".json", std::string(integ))
          ->Unit(benchmark::kMicrosecond);
  return 0;
}
const int registered = registerScenes();

BENCHMARK_MAIN();
