// CPU time per time step of the foundation scenes under each integrator (Google Benchmark).
// Run: scripts/bench (records nothing by itself; results go to docs/benchmarks.md by hand).
#include <benchmark/benchmark.h>

#include <stdexcept>

#include "analysis/initial_conditions.h"
#include "bodies/ancf/beam_element.h"
#include "bodies/ancf/cable_element.h"
#include "bodies/ancf/plate_element.h"
#include "io/model_io.h"
#include "linalg/kkt_solver.h"
#include "model_loader.h"
#include "simulation.h"

namespace flexmbd {
namespace {

// Loads a scene with `sets` and then its integrator overridden.
std::unique_ptr<Simulation> fromText(const std::string& text, const std::string& integrator,
                                     const std::string& file, io::Overrides sets = {}) {
  sets.emplace_back("solver.integrator", "\"" + integrator + "\"");
  LoadedModel loaded = loadModel(text, FLEXMBD_MODELS_DIR, sets);
  if (!loaded.ok()) throw std::runtime_error(file + ": " + loaded.issues[0].message);
  return std::move(loaded.sim);
}

std::unique_ptr<Simulation> load(const std::string& file, const std::string& integrator) {
  return fromText(io::readFile(std::string(FLEXMBD_MODELS_DIR) + "/" + file), integrator, file);
}

// The issue 3 speed scene: a cable cantilever under gravity, L = 1 m, steel, 0.01 m square
// section, n elements, h = 1e-3.
std::string cableCantilever(int n) {
  return R"({"bodies": [{"name": "beam", "type": "beam", "from": [0, 0, 0], "to": [1, 0, 0],
      "up": [0, 0, 1], "section": {"shape": "rectangle", "width": 0.01, "height": 0.01},
      "material": {"density": 7800, "youngs_modulus": 2e11},
      "formulation": {"type": "ancf-cable", "elements": )" + std::to_string(n) + R"(}}],
    "joints": [{"name": "clamp", "type": "fixed", "a": {"body": "beam", "s": 0}, "b": {"body": "ground"}}],
    "solver": {"integrator": "hht", "step": 1e-3}})";
}

// Steps a scene with the model's own step h, after `warmup` untimed steps; reports the time
// per step.
void stepSimulation(benchmark::State& st, std::unique_ptr<Simulation> sim,
                    const std::string& integrator, int warmup = 0) {
  const spec::Solver& so = sim->model().solver;
  IntegratorOptions o;
  o.alpha = so.alpha;
  o.tolerance = so.tolerance;
  o.max_iterations = so.max_iterations;
  auto integ = makeIntegrator(integrator, o);
  State s;
  consistentInitialConditions(sim->system(), s, "klu");
  integ->initialize(sim->system(), s);
  for (int i = 0; i < warmup; ++i) integ->step(sim->system(), s, so.step);
  const IntegratorStats before = integ->stats();
  for (auto _ : st) integ->step(sim->system(), s, so.step);
  const IntegratorStats stats = integ->stats();
  const double steps = static_cast<double>(stats.steps - before.steps);
  st.counters["newton_per_step"] = (stats.newton_iterations - before.newton_iterations) / steps;
  st.counters["factor_per_step"] = (stats.factorizations - before.factorizations) / steps;
  st.counters["coords"] = sim->system().numCoordinates();
  st.counters["constraints"] = sim->system().numConstraints();
}

void stepScene(benchmark::State& st, const std::string& file, const std::string& integrator) {
  stepSimulation(st, load(file, integrator), integrator);
}

// A scene file with --set style overrides.
void stepSceneWith(benchmark::State& st, const std::string& file,
                   std::vector<std::pair<std::string, std::string>> sets) {
  const std::string text = io::readFile(std::string(FLEXMBD_MODELS_DIR) + "/" + file);
  stepSimulation(st, fromText(text, "hht", file, std::move(sets)), "hht");
}

// The cable cantilever with range(0) elements over a fixed window of steps, so that every mesh
// size is timed over the same stretch of the motion: range(1) = 0 times the first 100 steps
// from rest (the start-up transient, where fine meshes need more Newton iterations), range(1)
// = 1 the 200 steps after those. "per_element" is CPU time per element per step.
void stepCable(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  stepSimulation(st, fromText(cableCantilever(n), "hht", "cable"), "hht",
                 st.range(1) == 0 ? 0 : 100);
  st.counters["elements"] = n;
  st.counters["per_element"] =
      benchmark::Counter(n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// One element's elastic force (and, with state.range(0) = 1, its tangent stiffness) at the
// bent configuration e: the hot loop of ANCF bodies.
template <class Element, class VecE>
void elementKernel(benchmark::State& st, const Element& el, const VecE& e) {
  const bool with_k = st.range(0) == 1;
  VecE Q;
  Eigen::Matrix<double, VecE::RowsAtCompileTime, VecE::RowsAtCompileTime> K;
  for (auto _ : st) {
    Q.setZero();
    K.setZero();
    el.addForce(e, Q, with_k ? &K : nullptr, 1.0);
    benchmark::DoNotOptimize(Q.data());
    benchmark::DoNotOptimize(K.data());
  }
}

void cableElementForce(benchmark::State& st) {
  Vec12 e;
  e << 0, 0, 0, 1, 0, 0.1, 1.0 / 64, 0, 0.001, 0.99, 0.01, 0.12;
  elementKernel(st, CableElement(1.0 / 64, 2e7, 166.67), e);
}

// The fully parameterized beam element (24 coordinates).
void beamElementForce(benchmark::State& st) {
  Vec24 e;
  e << 0, 0, 0, 1, 0, 0.1, 0, 1, 0, -0.1, 0, 1, 1.0 / 64, 0, 0.001, 0.99, 0.01, 0.12, 0, 1, 0.01,
      -0.12, 0, 0.99;
  elementKernel(st, BeamElement(1.0 / 64, BeamSection{2e7, 166.67, 166.67, 280, 6.4e6, 7.7e6}), e);
}

// The 4-node plate element (48 coordinates).
void plateElementForce(benchmark::State& st) {
  Vec48 e;
  for (int c = 0; c < 4; ++c) {
    const double x = (c == 1 || c == 2) ? 0.075 : 0.0, y = c >= 2 ? 0.075 : 0.0;
    e.segment<12>(12 * c) << x, y, 0.001 * x * y, 1, 0, 0.01, 0, 1, 0.02, -0.01, -0.02, 1;
  }
  elementKernel(st, PlateElement(0.075, 0.075, 0.001, 2e11, 0.3), e);
}

// N rigid links (0.1 m, 0.5 kg) joined by revolutes about y, the first to the ground: the
// chain of bench/targets.py.
std::string revoluteChain(int n) {
  std::string bodies, joints;
  for (int i = 0; i < n; ++i) {
    const std::string li = "l" + std::to_string(i);
    bodies += std::string(i ? "," : "") + R"({"name": ")" + li +
              R"(", "type": "rigid", "mass": 0.5, "inertia": [1e-4, 4e-4, 4e-4], "position": [)" +
              std::to_string((i + 0.5) * 0.1) + ", 0, 0]}";
    joints += std::string(i ? "," : "") + R"({"name": "j)" + std::to_string(i) +
              R"(", "type": "revolute", "axis": [0, 1, 0], "a": {"body": ")" + li +
              R"(", "point": [-0.05, 0, 0]}, "b": {"body": ")" +
              (i ? "l" + std::to_string(i - 1) + R"(", "point": [0.05, 0, 0]})"
                 : std::string(R"(ground", "point": [0, 0, 0]})")) +
              "}";
  }
  return R"({"bodies": [)" + bodies + R"(], "joints": [)" + joints +
         R"(], "solver": {"integrator": "hht", "step": 1e-3}})";
}

// One factorization and one solve of a model's system matrix (Eq. 9 at its initial state) by
// "klu" with the dense LU up to range(1) unknowns: range(1) = 0 is KLU's sparse path, a large
// one the dense LU. range(0) links of the revolute chain (13 unknowns each), or range(0) = 0
// for Andrews' squeezer. Where the two curves cross sets kDenseLimit.
void linearSolver(benchmark::State& st) {
  const int links = static_cast<int>(st.range(0));
  auto sim = links ? fromText(revoluteChain(links), "hht", "chain")
                   : load("andrews-squeezer.json", "hht");
  auto& dae = sim->system();
  State s;
  consistentInitialConditions(dae, s, "klu");
  dae.evaluate(0.0, s.q, s.v);
  const int n = dae.numCoordinates(), m = dae.numConstraints();
  dae.assembleKkt(Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(m), KktCoefficients{});
  auto solver = makeKktSolver("klu", static_cast<int>(st.range(1)));
  solver->analyze(dae.kkt(), dae.heldKktRows());
  Eigen::VectorXd b = Eigen::VectorXd::Ones(n + m), x(n + m);
  for (auto _ : st) {
    if (!solver->factorize(dae.kkt())) throw std::runtime_error("singular chain matrix");
    x = b;
    solver->solve(x);
    benchmark::DoNotOptimize(x.data());
  }
  st.counters["unknowns"] = n + m;
  st.SetLabel(solver->method());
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
  // Modal bodies (issue 4): the seed's 6.1 scene, HHT at its own step h = 1e-3 (the explicit
  // ABM would need h below the highest kept mode's stability limit).
  benchmark::RegisterBenchmark("seed-modal-beam/hht", flexmbd::stepScene,
                               std::string("seed-modal-beam.json"), std::string("hht"))
      ->Unit(benchmark::kMicrosecond);
  for (int modes : {2, 4, 10, 20})
    benchmark::RegisterBenchmark(("seed-modal-beam/free-" + std::to_string(modes) + "/hht").c_str(),
                                 flexmbd::stepSceneWith, std::string("seed-modal-beam.json"),
                                 std::vector<std::pair<std::string, std::string>>{
                                     {"bodies.beam.formulation.mode_set", "\"free\""},
                                     {"bodies.beam.formulation.modes", std::to_string(modes)}})
        ->Unit(benchmark::kMicrosecond);
  // The step's cost does not depend on the FE model behind the modes.
  for (int fe : {200, 2000})
    benchmark::RegisterBenchmark(("seed-modal-beam/free-10-fe-" + std::to_string(fe) + "/hht").c_str(),
                                 flexmbd::stepSceneWith, std::string("seed-modal-beam.json"),
                                 std::vector<std::pair<std::string, std::string>>{
                                     {"bodies.beam.formulation.mode_set", "\"free\""},
                                     {"bodies.beam.formulation.modes", "10"},
                                     {"bodies.beam.formulation.fe_elements", std::to_string(fe)}})
        ->Unit(benchmark::kMicrosecond);
  for (int modes : {1, 2})
    benchmark::RegisterBenchmark(("seed-modal-beam/cb-" + std::to_string(modes) + "/hht").c_str(),
                                 flexmbd::stepSceneWith, std::string("seed-modal-beam.json"),
                                 std::vector<std::pair<std::string, std::string>>{
                                     {"bodies.beam.formulation.modes", std::to_string(modes)}})
        ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("seed-modal-beam/ancf-beam-16/hht", flexmbd::stepScene,
                               std::string("seed-modal-beam-ancf.json"), std::string("hht"))
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("seed-modal-beam/rigid/hht", flexmbd::stepSceneWith,
                               std::string("seed-modal-beam.json"),
                               std::vector<std::pair<std::string, std::string>>{
                                   {"bodies.beam.formulation.type", "\"rigid\""}})
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("flexible-slider-crank/hht", flexmbd::stepScene,
                               std::string("flexible-slider-crank.json"), std::string("hht"))
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("cable-element/force", flexmbd::cableElementForce)->Arg(0);
  benchmark::RegisterBenchmark("cable-element/force+tangent", flexmbd::cableElementForce)->Arg(1);
  benchmark::RegisterBenchmark("beam-element/force", flexmbd::beamElementForce)->Arg(0);
  benchmark::RegisterBenchmark("beam-element/force+tangent", flexmbd::beamElementForce)->Arg(1);
  benchmark::RegisterBenchmark("plate-element/force", flexmbd::plateElementForce)->Arg(0);
  benchmark::RegisterBenchmark("plate-element/force+tangent", flexmbd::plateElementForce)->Arg(1);
  for (int links : {0, 1, 2, 3, 4, 6, 8, 12, 16})
    for (int dense : {0, 100000})
      benchmark::RegisterBenchmark(dense ? "linear-solver/dense" : "linear-solver/klu",
                                   flexmbd::linearSolver)
          ->Args({links, dense})
          ->Unit(benchmark::kMicrosecond);
  for (int window = 0; window < 2; ++window)
    for (int n : {64, 256, 1024, 4096, 10000})
      benchmark::RegisterBenchmark(window == 0 ? "cable-cantilever/hht/from-rest"
                                               : "cable-cantilever/hht/steady",
                                   flexmbd::stepCable)
          ->Args({n, window})
          ->Iterations(window == 0 ? 100 : 200)
          ->Unit(benchmark::kMicrosecond);
  return 0;
}
const int registered = registerScenes();

BENCHMARK_MAIN();
