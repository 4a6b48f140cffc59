// Stability at the extremes, stiffness: one cantilever with Young's modulus from 1e5 to 1e12 Pa
// (ANCF beam, ANCF cable, modal) against the elastica and Euler-Bernoulli; a slender (L/h =
// 1e4) and a stubby (L/h = 2, Timoshenko) beam, the stubby cable under its weight; the softest
// and stiffest beams in dynamics.
#include <gtest/gtest.h>

#include <cmath>

#include "extremes/extremes.h"
#include "linalg/kkt_solver.h"
#include "support/frequencies.h"

namespace flexmbd {
namespace {

using extremes::num;

struct Beam {
  std::string type = "ancf-beam";
  int elements = 16;
  double E = 2e11, L = 1.0, h = 0.01, rho = 7800, nu = 0.3;
  double EI() const { return E * std::pow(h, 4) / 12; }  // square section h x h
  double rhoA() const { return rho * h * h; }
};

// The beam along x clamped at s = 0, square h x h section, with forces and a solver.
std::string cantilever(const Beam& b, const std::string& forces, const std::string& solver,
                       const std::string& gravity = "[0, 0, 0]") {
  return R"J({"gravity": )J" + gravity + R"J(,
    "bodies": [{"name": "bar", "type": "beam", "from": [0, 0, 0], "to": [)J" + num(b.L) +
         R"J(, 0, 0], "up": [0, 0, 1],
      "section": {"shape": "rectangle", "width": )J" + num(b.h) + R"J(, "height": )J" + num(b.h) +
         R"J(},
      "material": {"density": )J" + num(b.rho) + R"J(, "youngs_modulus": )J" + num(b.E) +
         R"J(, "poisson_ratio": )J" + num(b.nu) + R"J(},
      "formulation": {"type": ")J" + b.type + R"J(", "elements": )J" +
         std::to_string(b.elements) + R"J(, "modes": 4, "mode_set": "craig-bampton"}}],
    "joints": [{"name": "clamp", "type": "fixed", "a": {"body": "bar", "s": 0}, "b": {"body": "ground"}}],
    "forces": [)J" + forces + R"J(],
    "sensors": [{"name": "tip", "type": "position", "at": {"body": "bar", "s": 1}},
                {"name": "e", "type": "energy"},
                {"name": "c", "type": "constraint_violation", "component": "position"}],
    "solver": )J" + solver + "}";
}

std::string tipLoad(double P) {
  return R"J({"name": "p", "type": "point_force", "at": {"body": "bar", "s": 1},
              "direction": [0, 0, -1], "value": )J" + num(P) + "}";
}

// Static tip position (x, z) under a dead tip load P (10 load steps).
std::pair<double, double> staticTip(const Beam& b, double P) {
  const extremes::Run r =
      extremes::run(cantilever(b, tipLoad(P), R"J({"analysis": "static", "load_steps": 10})J"));
  EXPECT_EQ(r.result.status, "ok") << b.type << " E = " << b.E << ": " << r.result.error;
  if (r.rows.empty()) return {NAN, NAN};
  return {r.last("tip.x"), r.last("tip.z")};
}

// One tip load for the whole sweep: P L^2 / EI = 2 at E = 1e5 (the elastica's tip then at
// (0.839, -0.493) L), 2e-7 at E = 1e12 (a deflection of 6.7e-8 m: it must still be resolved,
// not lost in the Newton tolerance; measured 2e-13 from P L^3 / 3 EI).
const double kSweepLoad = 2 * 1e5 * 1e-8 / 12;

TEST(ExtremesStiffness, AncfStaticTipFollowsTheElasticaFromE1e5To1e12) {
  // Reference: the inextensible Euler-Bernoulli elastica (extremes::elasticaTip, shooting),
  // which is P L^3 / 3 EI at small loads. 16 elements, measured at k = 2: the cable 4e-5 of
  // the deflection, the beam 1.3e-3 (its large-rotation softness, tests/bodies/ancf); at
  // k <= 0.2 both below 1e-5. Axial stretch P / EA <= 2e-5.
  for (const char* type : {"ancf-beam", "ancf-cable"}) {
    for (double E = 1e5; E <= 1.01e12; E *= 10) {
      Beam b;
      b.type = type;
      b.E = E;
      const double k = kSweepLoad * b.L * b.L / b.EI();
      const auto ref = extremes::elasticaTip(k);
      const auto tip = staticTip(b, kSweepLoad);
      const double deflection = -ref.second * b.L;
      extremes::measured(std::string(type) + ".E" + num(E) + ".rel_error", -tip.second / deflection - 1);
      EXPECT_NEAR(-tip.second / deflection, 1.0, k > 1 ? 2e-3 : 1e-4) << type << " E = " << E;
      EXPECT_NEAR(b.L - tip.first, (1 - ref.first) * b.L, 1e-3 * deflection)
          << type << " E = " << E;
    }
  }
}

TEST(ExtremesStiffness, ModalStaticTipIsEulerBernoulliWhereTheDeflectionIsSmall) {
  // Reference: P L^3 / (3 EI) (linear Euler-Bernoulli; the elastica differs by 4e-5 at
  // k = 0.02, E = 1e7). Craig-Bampton modes with the clamp and the load point as interfaces
  // reproduce the FE beam's static deflection exactly (cubic elements, tip load).
  for (double E = 1e7; E <= 1.01e12; E *= 10) {
    Beam b;
    b.type = "modal";
    b.E = E;
    const double exact = kSweepLoad * std::pow(b.L, 3) / (3 * b.EI());
    const auto tip = staticTip(b, kSweepLoad);
    extremes::measured("E" + num(E) + ".rel_error", -tip.second / exact - 1);
    EXPECT_NEAR(-tip.second / exact, 1.0, 1e-3) << "E = " << E;
  }
}

TEST(ExtremesStiffness, FirstFrequencyScalesAsSqrtEFromE1e5To1e12) {
  // Reference: w1 = 1.875104^2 sqrt(EI / (rho A L^4)) (Euler-Bernoulli cantilever): 0.036 rad/s
  // at E = 1e5, 115 rad/s at E = 1e12. Linearized at the undeformed state, so valid at every
  // E (measured at every E: cable +2e-7, beam and modal -1.9e-5, the same at each E). The ANCF
  // beam's cross-section modes sit 1e8 above w1^2 here (L/h = 100), which the dense
  // eigensolver still resolves; at L/h = 1e4 (below) it does not.
  for (const char* type : {"ancf-cable", "ancf-beam", "modal"}) {
    for (double E : {1e5, 1e7, 1e9, 1e12}) {
      Beam b;
      b.type = type;
      b.E = E;
      auto sim = test::build(cantilever(b, "", "{}"));
      const double w_exact = 1.875104 * 1.875104 * std::sqrt(b.EI() / (b.rhoA() * std::pow(b.L, 4)));
      const std::vector<double> w = test::naturalFrequencies(sim->system(), 1e-4 * w_exact * w_exact);
      ASSERT_FALSE(w.empty()) << type << " E = " << E;
      extremes::measured(std::string(type) + ".E" + num(E) + ".w1_rel_error", w[0] / w_exact - 1);
      EXPECT_NEAR(w[0] / w_exact, 1.0, 1e-3) << type << " E = " << E;
    }
  }
}

TEST(ExtremesStiffness, SlenderBeamLOverH1e4) {
  // L = 1 m, h = 0.1 mm: EA / (EI / L^2) = 1.2e9, first frequency 0.51 rad/s against ~1e7 rad/s
  // for the axial and cross-section modes. References (Euler-Bernoulli):
  //  - static: P L^3 / 3 EI at P L^2 / EI = 0.01 (the elastica differs by 1e-5);
  //  - dynamic: the tip load applied suddenly at t = 0, HHT (alpha = -0.3) at h = 0.1 s
  //    (omega h = 0.05 for the first mode, ~1e6 for the stiff ones): the tip swings about
  //    the static deflection with the first period 2 pi / (1.875104^2 sqrt(EI / rho A L^4))
  //    = 12.225 s (measured over 3 periods: +0.23 %, HHT's period elongation and the higher
  //    modes). The linearized eigenproblem cannot be used here: 1e16 between its eigenvalues.
  for (const char* type : {"ancf-cable", "ancf-beam"}) {
    Beam b;
    b.type = type;
    b.h = 1e-4;
    const double P = 0.01 * b.EI() / (b.L * b.L), exact = P * std::pow(b.L, 3) / (3 * b.EI());
    const auto tip = staticTip(b, P);
    extremes::measured(std::string(type) + ".static_rel_error", -tip.second / exact - 1);
    EXPECT_NEAR(-tip.second / exact, 1.0, 1e-4) << type;
    const double T1 = 2 * M_PI / (1.875104 * 1.875104 * std::sqrt(b.EI() / (b.rhoA() * std::pow(b.L, 4))));
    const extremes::Run r = extremes::run(cantilever(
        b, tipLoad(P), R"J({"t_end": 50, "integrator": "hht", "alpha": -0.3, "step": 0.1})J"));
    ASSERT_TRUE(r.ok()) << type << ": " << r.result.error;
    // Downward crossings of the static deflection.
    std::vector<double> down;
    for (size_t i = 1; i < r.rows.size(); ++i) {
      const double z0 = r.at(i - 1, "tip.z") + exact, z1 = r.at(i, "tip.z") + exact;
      if (z0 > 0 && z1 <= 0) down.push_back(r.t[i - 1] + (r.t[i] - r.t[i - 1]) * z0 / (z0 - z1));
    }
    ASSERT_GE(down.size(), 4u) << type;
    extremes::measured(std::string(type) + ".period_rel_error", (down[3] - down[0]) / 3 / T1 - 1);
    EXPECT_NEAR((down[3] - down[0]) / 3 / T1, 1.0, 5e-3) << type;
  }
}

TEST(ExtremesStiffness, StubbyBeamLOverH2) {
  // L = 1 m, h = 0.5 m, a small tip load (P L^2 / EI = 1e-3, E = 2e11: P = 1.04 MN). Beam
  // theory references: Euler-Bernoulli P L^3 / 3 EI, and Timoshenko, which adds P L / (k G A)
  // (k = 5/6): +19.5 % here. The cable is Euler-Bernoulli by construction, and so is the
  // ANCF beam (docs/design.md: its curvature is the centreline's, r_xx . d / (|d| |r_x|), and
  // its shear terms only tilt the directors; measured 1e-8 from Euler-Bernoulli on 4 to 64
  // elements). Here: the converged mesh, within the two beam theories.
  Beam b;
  b.h = 0.5;
  const double P = 1e-3 * b.EI() / (b.L * b.L);
  const double G = b.E / (2 * (1 + b.nu)), bending = P * std::pow(b.L, 3) / (3 * b.EI());
  const double timoshenko = bending + P * b.L / (5.0 / 6.0 * G * b.h * b.h);
  b.type = "ancf-beam";
  const double beam = -staticTip(b, P).second;
  b.elements = 32;
  const double beam32 = -staticTip(b, P).second;
  extremes::measured("beam_over_eb", beam / bending);
  extremes::measured("beam_over_timoshenko", beam / timoshenko);
  EXPECT_NEAR(beam32 / beam, 1.0, 1e-3);  // converged mesh
  EXPECT_GT(beam / bending, 1.0 - 1e-4) << "Euler-Bernoulli " << bending << ", Timoshenko " << timoshenko;
  EXPECT_LT(beam / timoshenko, 1.0 + 1e-2) << "Euler-Bernoulli " << bending << ", Timoshenko " << timoshenko;
  b.type = "ancf-cable";
  for (int ne : {8, 16}) {
    b.elements = ne;
    EXPECT_NEAR(-staticTip(b, P).second / bending, 1.0, 1e-4) << "cable, " << ne << " elements";
  }
  // 4 cable elements (30 unknowns: the dense LU). Stiffness entries near 4e11 N/m (E A / l_e
  // = 2e11 N/m per element) against constraint rows of 1 put the smallest pivot at 1.3e-12 of
  // the largest at the start and under 1e-14 (measured 9e-15) by load step 7, where the dense
  // LU's former unscaled test called it singular. Equilibrated, its smallest pivot is 0.05: it
  // is well-posed, and the cubic Hermite cable holds the cubic deflection exactly, so 4
  // elements meet the same 1e-4 as 8 and 16 (measured 6e-8).
  b.elements = 4;
  const extremes::Run four =
      extremes::run(cantilever(b, tipLoad(P), R"J({"analysis": "static", "load_steps": 10})J"));
  ASSERT_EQ(four.result.status, "ok") << four.result.error;
  extremes::measured("cable4_rel_error", -four.last("tip.z") / bending - 1);
  EXPECT_NEAR(-four.last("tip.z") / bending, 1.0, 1e-4);
}

TEST(ExtremesStiffness, StubbyCableSagsUnderGravityAsEulerBernoulli) {
  // The L/h = 2 cable of StubbyBeamLOverH2 on 4 elements (the dense LU, stiffness entries near
  // 4e11 N/m next to constraint rows of 1) under its own weight. Reference: Euler-Bernoulli,
  // w = q L^4 / (8 EI) with q = rho A g (2.3e-6 m); the cable is Euler-Bernoulli, its cubic
  // Hermite elements with consistent loads give the exact nodal deflection of the linear beam,
  // and q L^3 / EI = 1.8e-5 leaves the geometric nonlinearity near (q L^3 / EI)^2 = 3e-10.
  // Margin 1e-6: the last Newton correction is below 1e-8 m (1e-8 (scale + |q|)), and the
  // error after it quadratically smaller on this nearly linear problem (measured 5e-13).
  Beam b;
  b.h = 0.5;
  b.type = "ancf-cable";
  b.elements = 4;
  const double sag = b.rhoA() * 9.81 * std::pow(b.L, 4) / (8 * b.EI());
  const extremes::Run r = extremes::run(cantilever(
      b, "", R"J({"analysis": "static", "load_steps": 10})J", "[0, 0, -9.81]"));
  ASSERT_EQ(r.result.status, "ok") << r.result.error;
  extremes::measured("sag_rel_error", -r.last("tip.z") / sag - 1);
  EXPECT_NEAR(-r.last("tip.z") / sag, 1.0, 1e-6);
  // The same cable with no clamp, at its straight state: the tangent stiffness (the static
  // solver's Newton matrix with mu = 0) leaves its rigid motions free, so it is singular in any
  // units, and the dense LU still says so (a clamped one is not).
  for (bool clamped : {true, false}) {
    std::string json = cantilever(b, "", R"J({"analysis": "static"})J", "[0, 0, -9.81]");
    const std::string clamp =
        R"J({"name": "clamp", "type": "fixed", "a": {"body": "bar", "s": 0}, "b": {"body": "ground"}})J";
    if (!clamped) json.replace(json.find(clamp), clamp.size(), "");
    auto sim = test::build(json);
    SystemDae& sys = sim->system();
    ASSERT_EQ(sys.numConstraints() > 0, clamped);
    VecX q, v;
    initialState(sys.model(), q, v);
    sys.evaluate(0.0, q, v);
    sys.assembleKkt(VecX::Zero(q.size()), VecX::Zero(sys.numConstraints()), {0.0, 1.0, 0.0, 1.0});
    auto solver = makeKktSolver("klu");
    solver->analyze(sys.kkt());
    EXPECT_EQ(solver->factorize(sys.kkt()), clamped) << (clamped ? "clamped" : "free");
  }
}

TEST(ExtremesStiffness, StiffestBeamUnderGravityOscillatesAboutItsStaticSag) {
  // E = 1e12: axial and cross-section modes near 1e6 rad/s, far beyond what h = 1e-3 resolves;
  // HHT damps them. Reference: released from straight under gravity, the tip swings between 0
  // and twice the static sag q L^4 / (8 EI) (first mode, w1 = 115 rad/s, resolved: omega h =
  // 0.1; the higher modes add a few %: measured 2.03).
  Beam b;
  b.E = 1e12;
  b.elements = 8;
  const double sag = b.rhoA() * 9.81 * std::pow(b.L, 4) / (8 * b.EI());
  const extremes::Run r = extremes::run(cantilever(
      b, "", R"J({"t_end": 0.3, "integrator": "hht", "step": 1e-3, "alpha": -0.05})J", "[0, 0, -9.81]"));
  ASSERT_TRUE(r.ok()) << r.result.error;
  double lo = 0, hi = 0;
  for (size_t i = 0; i < r.rows.size(); ++i) {
    lo = std::min(lo, r.at(i, "tip.z"));
    hi = std::max(hi, r.at(i, "tip.z"));
    EXPECT_LT(r.at(i, "c.position"), 1e-9);
  }
  extremes::measured("max_over_static_sag", -lo / sag);
  EXPECT_GT(-lo / sag, 1.8);
  EXPECT_LT(-lo / sag, 2.1);
  EXPECT_LT(hi / sag, 0.1);
}

TEST(ExtremesStiffness, SoftestBeamFallsAndHangsWithBoundedEnergy) {
  // E = 1e5 under gravity: q L^3 / EI = 9e4, the bar falls like a rope and whips (large
  // deflection and stretch). Reference: energy conservation: HHT only removes energy, so the
  // total never rises above its start (the round-off of 1e-6 of the potential energy
  // released); the clamp holds.
  Beam b;
  b.E = 1e5;
  b.type = "ancf-cable";
  b.elements = 8;
  const extremes::Run r = extremes::run(cantilever(
      b, "", R"J({"t_end": 1.0, "integrator": "hht", "step": 1e-3, "alpha": -0.1})J", "[0, 0, -9.81]"));
  ASSERT_TRUE(r.ok()) << r.result.error;
  const double e0 = r.at(0, "e.total"), v0 = r.at(0, "e.potential");
  double released = 0, rise = 0, c = 0;
  for (size_t i = 0; i < r.rows.size(); ++i) {
    released = std::max(released, v0 - r.at(i, "e.potential"));
    rise = std::max(rise, r.at(i, "e.total") - e0);
    c = std::max(c, r.at(i, "c.position"));
  }
  extremes::measured("released_J", released);
  extremes::measured("energy_rise_rel", rise / released);
  extremes::measured("phi", c);
  EXPECT_GT(released, 1.0);  // it fell (m g L / 2 = 3.8 J inextensible; it stretches: 6 J)
  EXPECT_LT(rise, 1e-6 * released);
  EXPECT_LT(c, 1e-8);
  EXPECT_LT(r.last("tip.z"), -0.5);
}

}  // namespace
}  // namespace flexmbd
