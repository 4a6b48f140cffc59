// House rule: no heap allocation inside a time step (sizes and patterns are fixed at compile
// time). This binary is linked with -Wl,--wrap=malloc,calloc,realloc and replaces operator
// new, so that every allocation of the project's code (Eigen and the standard library
// included) is counted; the steps of a model with every joint and force type are
// run after a warm-up and must allocate nothing; ANCF cable, beam and plate bodies and modal
// beams (with geometric stiffening) and plates included, and the joint library (composite
// rows, a gear and a coupler over several sides).
#include <gtest/gtest.h>

#include <algorithm>

#include <atomic>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "analysis/initial_conditions.h"
#include "linalg/kkt_solver.h"
#include "support/element_scene.h"
#include "support/grid_kkt.h"
#include "support/fixture.h"
#include "support/names.h"

namespace {
std::atomic<long> g_mallocs{0};
}

extern "C" void* __real_malloc(std::size_t n);
extern "C" void* __real_calloc(std::size_t n, std::size_t size);
extern "C" void* __real_realloc(void* p, std::size_t n);
extern "C" void* __wrap_malloc(std::size_t n) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __real_malloc(n);
}
extern "C" void* __wrap_calloc(std::size_t n, std::size_t size) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __real_calloc(n, size);
}
extern "C" void* __wrap_realloc(void* p, std::size_t n) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __real_realloc(p, n);
}
// operator new lives in libstdc++, whose own call of malloc --wrap does not reach: the
// replaceable global forms count here (std::vector, std::string, std::function, new).
void* operator new(std::size_t n) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  if (void* p = __real_malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, std::align_val_t a) {
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  const std::size_t al = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(al, (n + al - 1) / al * al)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace flexmbd {
namespace {

const char* kEverything = R"J({
  "bodies": [
    {"name": "a", "type": "rigid", "mass": 1, "inertia": [0.1, 0.1, 0.1], "position": [1, 0, 0]},
    {"name": "b", "type": "rigid", "mass": 1, "inertia": [0.1, 0.2, 0.15], "position": [2, 0, 0]},
    {"name": "c", "type": "rigid", "mass": 1, "inertia": [0.1, 0.1, 0.1], "position": [0, 2, 0]},
    {"name": "d", "type": "rigid", "mass": 1, "inertia": [0.1, 0.1, 0.1], "position": [0, 4, 0]},
    {"name": "e", "type": "rigid", "mass": 1, "inertia": [0.1, 0.1, 0.1], "position": [0, 6, 0]},
    {"name": "f", "type": "rigid", "mass": 1, "inertia": [0.1, 0.1, 0.1], "position": [0, 8, 0]},
    {"name": "g", "type": "rigid", "mass": 1, "inertia": [0.1, 0.1, 0.1], "position": [3, 0, 0], "angular_velocity": [1, 2, 0]},
    {"name": "h", "type": "rigid", "mass": 1, "inertia": [0.1, 0.1, 0.1], "position": [4, 0, 0], "velocity": [1, 0, 0]},
    {"name": "i", "type": "rigid", "mass": 1, "inertia": [0.1, 0.1, 0.1], "position": [5, 0, 0]},
    {"name": "k", "type": "rigid", "mass": 1, "inertia": [0.1, 0.1, 0.1], "position": [6, 0, 0]},
    {"name": "l", "type": "rigid", "mass": 1, "inertia": [0.1, 0.1, 0.1], "position": [7, 0, 0]},
    {"name": "n", "type": "rigid", "mass": 1, "inertia": [0.1, 0.1, 0.1], "position": [8, 0, 0]},
    {"name": "o", "type": "rigid", "mass": 1, "inertia": [0.1, 0.1, 0.1], "position": [9, 0, 0], "angular_velocity": [0, 0, 3]},
    {"name": "r", "type": "rigid", "mass": 1, "inertia": [0.1, 0.1, 0.1], "position": [10, 0, 0]},
    {"name": "u", "type": "rigid", "mass": 1, "inertia": [0.1, 0.1, 0.1], "position": [11, 0, 0]},
    {"name": "w", "type": "rigid", "mass": 1, "inertia": [0.1, 0.1, 0.1], "position": [1.5, 0, -2]},
    {"name": "cable", "type": "beam", "from": [0, 0, -1], "to": [1, 0, -1], "section": {"shape": "circle", "diameter": 0.01},
     "material": {"density": 7800, "youngs_modulus": 1e9, "damping": {"stiffness_proportional": 1e-4}},
     "formulation": {"type": "ancf-cable", "elements": 3}},
    {"name": "bar", "type": "beam", "from": [0, 0, -2], "to": [1, 0, -2], "section": {"shape": "circle", "diameter": 0.01},
     "material": {"density": 7800, "youngs_modulus": 1e9}, "formulation": {"type": "ancf-beam", "elements": 2}},
    {"name": "sheet", "type": "plate", "origin": [0, 0, -3], "u": [0.2, 0, 0], "v": [0, 0.2, 0], "thickness": 0.002,
     "material": {"density": 7800, "youngs_modulus": 1e9}, "formulation": {"type": "ancf-plate", "elements": [2, 2]}},
    {"name": "flex", "type": "beam", "from": [0, 0, -4], "to": [1, 0, -4], "section": {"shape": "rectangle", "width": 0.02, "height": 0.01},
     "material": {"density": 7800, "youngs_modulus": 1e9, "damping": {"stiffness_proportional": 1e-4}},
     "formulation": {"type": "modal", "modes": 3, "fe_elements": 6, "mode_set": "craig-bampton", "geometric_stiffening": true}},
    {"name": "panel", "type": "plate", "origin": [0, 0, -5], "u": [0.2, 0, 0], "v": [0, 0.2, 0], "thickness": 0.002,
     "material": {"density": 7800, "youngs_modulus": 1e9}, "formulation": {"type": "modal", "modes": 3, "fe_elements": [2, 2]}}],
  "joints": [
    {"name": "j1", "type": "revolute", "axis": [0, 1, 0], "a": {"body": "a", "point": [-1, 0, 0]}, "b": {"body": "ground"}},
    {"name": "j2", "type": "spherical", "a": {"body": "b", "point": [-0.5, 0, 0]}, "b": {"body": "a"}},
    {"name": "j3", "type": "prismatic", "axis": [1, 0, 0], "a": {"body": "c"}, "b": {"body": "ground"}},
    {"name": "j4", "type": "motion", "dof": "x", "value": "0.1*sin(t)", "a": {"body": "c"}, "b": {"body": "ground"}},
    {"name": "j5", "type": "cylindrical", "axis": [0, 0, 1], "a": {"body": "d"}, "b": {"body": "ground"}},
    {"name": "j6", "type": "revolute", "axis": [0, 0, 1], "a": {"body": "e"}, "b": {"body": "ground"}},
    {"name": "j7", "type": "motion", "dof": "rz", "value": "2*t", "a": {"body": "e"}, "b": {"body": "ground"}},
    {"name": "j8", "type": "fixed", "a": {"body": "f"}, "b": {"body": "e", "point": [0, 2, 0]}},
    {"name": "j9", "type": "fixed", "a": {"body": "cable", "s": 0}, "b": {"body": "ground"}},
    {"name": "j10", "type": "fixed", "a": {"body": "bar", "s": 0}, "b": {"body": "ground"}},
    {"name": "j11", "type": "spherical", "a": {"body": "sheet", "uv": [0, 0]}, "b": {"body": "ground"}},
    {"name": "j12", "type": "spherical", "a": {"body": "sheet", "uv": [1, 0]}, "b": {"body": "ground"}},
    {"name": "j13", "type": "revolute", "axis": [0, 1, 0], "a": {"body": "flex", "s": 0}, "b": {"body": "ground"}},
    {"name": "j14", "type": "fixed", "a": {"body": "panel", "uv": [0, 0]}, "b": {"body": "ground"}},
    {"name": "j15", "type": "universal", "axis_a": [1, 0, 0], "axis_b": [0, 1, 0], "a": {"body": "g"}, "b": {"body": "ground"}},
    {"name": "j16", "type": "planar", "axis": [0, 0, 1], "a": {"body": "h"}, "b": {"body": "ground"}},
    {"name": "j17", "type": "distance", "a": {"body": "i"}, "b": {"body": "ground", "point": [5, 0, 1]}},
    {"name": "j18", "type": "screw", "axis": [0, 0, 1], "pitch": 0.1, "a": {"body": "k"}, "b": {"body": "ground"}},
    {"name": "j19", "type": "inline", "axis": [0, 0, 1], "a": {"body": "l"}, "b": {"body": "ground"}},
    {"name": "j20", "type": "orientation", "a": {"body": "l"}, "b": {"body": "ground"}},
    {"name": "j21", "type": "inplane", "axis": [0, 0, 1], "a": {"body": "n"}, "b": {"body": "ground"}},
    {"name": "j22", "type": "parallel_axes", "axis": [0, 0, 1], "a": {"body": "n"}, "b": {"body": "ground"}},
    {"name": "j23", "type": "spherical", "a": {"body": "o"}, "b": {"body": "ground"}},
    {"name": "j24", "type": "perpendicular", "axis_a": [1, 0, 0], "axis_b": [0, 1, 0], "a": {"body": "o"}, "b": {"body": "ground"}},
    {"name": "j25", "type": "revolute", "axis": [0, 0, 1], "a": {"body": "r"}, "b": {"body": "ground"}},
    {"name": "j26", "type": "gear", "joints": ["j6", "j25"], "ratio": -2},
    {"name": "j27", "type": "revolute", "axis": [0, 1, 0], "a": {"body": "u"}, "b": {"body": "ground"}},
    {"name": "j28", "type": "coupler", "joints": ["j3", "j27"], "coefficients": [1, -0.2]},
    {"name": "j29", "type": "universal", "axis_a": [0, 1, 0], "axis_b": [0, 0, 1], "a": {"body": "w", "point": [-0.5, 0, 0]}, "b": {"body": "bar", "s": 1}}],
  "forces": [
    {"name": "f1", "type": "point_force", "at": {"body": "b", "point": [0.5, 0, 0]}, "direction": [0, 0, 1], "value": "sin(3*t)"},
    {"name": "f2", "type": "torque", "at": {"body": "d"}, "axis": [0, 0, 1], "value": "0.5"},
    {"name": "f3", "type": "spring_damper", "a": {"body": "b"}, "b": {"body": "ground", "point": [2, 0, 1]},
     "stiffness": 100, "damping": 1},
    {"name": "f4", "type": "point_force", "at": {"body": "cable", "s": 1}, "direction": [0, 0, 1], "value": "sin(t)"},
    {"name": "f5", "type": "torque", "at": {"body": "bar", "s": 1}, "axis": [0, 1, 0], "value": "0.1"},
    {"name": "f10", "type": "rotational_spring_damper", "a": {"body": "r"}, "b": {"body": "ground"}, "axis": [0, 0, 1],
     "stiffness": 5, "damping": 0.1},
    {"name": "f11", "type": "bushing", "a": {"body": "w"}, "b": {"body": "bar", "s": 0.5},
     "stiffness": [100, 100, 100, 5, 5, 5], "damping": [1, 1, 1, 0.1, 0.1, 0.1]},
    {"name": "f12", "type": "contact", "a": {"body": "h"}, "radius": 0.1, "b": {"body": "ground", "point": [4, 0, -0.05]},
     "normal": [0, 0, 1], "stiffness": 1e4, "damping": 0.5, "friction": 0.3},
    {"name": "f13", "type": "contact", "a": {"body": "bar", "s": 1}, "radius": 0.05, "b": {"body": "w"},
     "normal": [-1, 0, 0], "stiffness": 1e4},
    {"name": "f6", "type": "point_force", "at": {"body": "c"}, "direction": [1, 0, 0], "value": "-5*(p.x - 0.5) - 0.2*v.z*abs(v.z)"},
    {"name": "f7", "type": "torque", "at": {"body": "bar", "s": 1}, "axis": [0, 1, 0], "value": "-2*(tip.z + 4) - 0.1*tipv.x + sin(t)"}],
  "sensors": [{"name": "e", "type": "energy"}, {"name": "r", "type": "reaction", "joint": "j8"},
              {"name": "p", "type": "position", "at": {"body": "b"}},
              {"name": "v", "type": "velocity", "at": {"body": "b"}},
              {"name": "c", "type": "constraint_violation"},
              {"name": "m", "type": "modal_coordinates", "body": "flex"},
              {"name": "tip", "type": "position", "at": {"body": "flex", "s": 1}},
              {"name": "tipv", "type": "velocity", "at": {"body": "sheet", "uv": [1, 1]}}]
})J";

struct Case {
  std::string integrator;
  double rtol;  // 0: fixed step; else adaptive (sub-steps, error norm, the shared stepper)
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.integrator << " rtol " << c.rtol; }

// Every registered integrator at a fixed step and adaptive.
std::vector<Case> everyIntegratorFixedAndAdaptive() {
  std::vector<Case> cases;
  for (double rtol : {0.0, 1e-4})
    for (const std::string& name : registeredIntegrators()) cases.push_back({name, rtol});
  return cases;
}

class NoAllocation : public ::testing::TestWithParam<Case> {};

TEST_P(NoAllocation, StepsDoNotAllocate) {
  auto sim = test::build(kEverything);
  IntegratorOptions o;
  o.rtol = GetParam().rtol;
  auto integrator = makeIntegrator(GetParam().integrator, o);
  State s;
  consistentInitialConditions(sim->system(), s, "klu");
  integrator->initialize(sim->system(), s);
  // Implicit integrators take the scene's step; the explicit ones a tiny stable one (the
  // ANCF beam's and plate's thickness modes).
  const double h = integrator->traits().implicit ? 1e-3 : 1e-9;
  for (int i = 0; i < 10; ++i) integrator->step(sim->system(), s, h);
  const long before = g_mallocs.load();
  for (int i = 0; i < 50; ++i) integrator->step(sim->system(), s, h);
  EXPECT_EQ(g_mallocs.load() - before, 0) << "mallocs in 50 steps of " << GetParam().integrator
                                          << " (rtol " << GetParam().rtol << ")";
}

INSTANTIATE_TEST_SUITE_P(Registered, NoAllocation,
                         ::testing::ValuesIn(everyIntegratorFixedAndAdaptive()),
                         [](const auto& info) {
                           return test::testName(info.param.integrator) +
                                  (info.param.rtol > 0 ? "_adaptive" : "");
                         });

}  // namespace
}  // namespace flexmbd

namespace flexmbd {
namespace {

// The element loops on two threads (solver.threads = 2): a step on the pool allocates nothing
// either (the loop state lives on the caller's stack, the slots in the body's workspace).
TEST(NoAllocationThreaded, ElementLoopsOnThePoolDoNotAllocate) {
  auto sim = test::build(test::cableAndPlate(256, 8, 2));
  ASSERT_NE(sim->data().pool, nullptr);
  for (const std::string name : {"hht", "generalized-alpha"}) {
    auto integrator = makeIntegrator(name, IntegratorOptions{});
    State s;
    consistentInitialConditions(sim->system(), s, "klu");
    integrator->initialize(sim->system(), s);
    for (int i = 0; i < 10; ++i) integrator->step(sim->system(), s, 1e-3);
    const long before = g_mallocs.load();
    for (int i = 0; i < 30; ++i) integrator->step(sim->system(), s, 1e-3);
    EXPECT_EQ(g_mallocs.load() - before, 0) << "mallocs in 30 threaded steps of " << name;
  }
}

}  // namespace
}  // namespace flexmbd

namespace flexmbd {
namespace {

// UMFPACK (the "auto" solver's choice for plate meshes) allocates its factors anew on every
// numeric factorization; through SuiteSparse's memory cache (linalg/suitesparse_memory.h)
// the blocks of the previous one serve, and a warm factorization and solve allocate nothing.
TEST(NoAllocationUmfpack, WarmFactorizationsTakeTheirBlocksFromTheCache) {
  const SparseMatrix A = test::gridKkt(12);
  for (const char* name : {"auto", "umfpack"}) {
    auto solver = makeKktSolver(name);
    solver->analyze(A);
    ASSERT_STREQ(solver->method(), "umfpack") << name;
    Eigen::VectorXd b = Eigen::VectorXd::Ones(A.rows());
    for (int i = 0; i < 2; ++i) ASSERT_TRUE(solver->factorize(A));
    const long before = g_mallocs.load();
    for (int i = 0; i < 3; ++i) {
      ASSERT_TRUE(solver->factorize(A));
      solver->solve(b);
    }
    EXPECT_EQ(g_mallocs.load() - before, 0) << "mallocs in 3 warm factorizations by " << name;
  }
}

}  // namespace
}  // namespace flexmbd
