// Modal bodies in assembled systems, against stated references: the simply supported
// Euler-Bernoulli beam (modal superposition and frequencies), the rigid body (no modes, or
// stiffness -> infinity), finite differences of the assembled Jacobians, energy conservation;
// the modal coordinates' scales (their bound from the modal mass) and adaptive runs of the
// flexible slider-crank against a fine fixed-step one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "bodies/modal/modal_body.h"
#include "io/csv.h"
#include "io/model_io.h"
#include "support/fixture.h"
#include "support/frequencies.h"
#include "support/seed_beam.h"

namespace flexmbd {
namespace {

// The seed's 6.1 scene (models/seed-modal-beam.json) with overrides.
std::string seedScene(const std::vector<std::pair<std::string, std::string>>& sets) {
  std::string json = test::readModel("seed-modal-beam.json");
  EXPECT_TRUE(io::applyOverrides(json, sets).empty());
  return json;
}

// Max |mid.z - analytic| over the run, relative to the analytic amplitude.
double seedError(const std::vector<std::pair<std::string, std::string>>& sets) {
  RunResult r;
  const auto rows = test::runRows(seedScene(sets), r);
  EXPECT_EQ(r.status, "ok") << r.error;
  double err = 0, peak = 0;
  for (const auto& row : rows) {
    const double ref = test::simplySupportedMidspan(row[0]);
    err = std::max(err, std::abs(row[1] - ref));
    peak = std::max(peak, std::abs(ref));
  }
  return err / peak;
}

TEST(ModalScenes, SeedBeamMatchesModalSuperpositionAndConvergesWithModes) {
  // Free-free modes: the z-bending ones are every other mode or so; the error falls with the
  // count (measured 16 %, 3.3 %, 0.4 % at 2, 4, 10 modes).
  const double e2 = seedError({{"bodies.beam.formulation.mode_set", "\"free\""},
                               {"bodies.beam.formulation.modes", "2"}});
  const double e4 = seedError({{"bodies.beam.formulation.mode_set", "\"free\""},
                               {"bodies.beam.formulation.modes", "4"}});
  const double e10 = seedError({{"bodies.beam.formulation.mode_set", "\"free\""},
                                {"bodies.beam.formulation.modes", "10"}});
  EXPECT_LT(e10, 0.01);
  EXPECT_LT(e4, e2);
  EXPECT_LT(e10, e4);
  // Craig-Bampton as in the model file (4 fixed-interface modes), and with 1 and 2: the
  // constraint modes of the pins and the load point carry most of it (measured 2.2 %, 0.12 %).
  const double cb = seedError({});
  EXPECT_LT(cb, 0.01);
  const double cb1 = seedError({{"bodies.beam.formulation.modes", "1"}});
  const double cb2 = seedError({{"bodies.beam.formulation.modes", "2"}});
  EXPECT_LT(cb2, cb1);
  EXPECT_LT(cb2, e10);
}

TEST(ModalScenes, PinnedPinnedFrequenciesOfTheSeedBeam) {
  // Euler-Bernoulli, simply supported: f_n = (n pi / L)^2 sqrt(EI / rho A) / (2 pi).
  auto sim = test::build(seedScene({{"bodies.beam.formulation.mode_set", "\"free\""},
                                    {"bodies.beam.formulation.modes", "10"}}));
  const std::vector<double> w = test::naturalFrequencies(sim->system());
  ASSERT_GE(w.size(), 3u);
  const double c = std::sqrt(207e9 * 0.1 * std::pow(0.01, 3) / 12 / 7.7);
  for (int n = 1; n <= 3; ++n)
    EXPECT_NEAR(w[n - 1] / (std::pow(n * M_PI / 2, 2) * c), 1.0, 0.01) << "mode " << n;
}

// A 1 m steel bar pinned at one end, released horizontal under gravity.
std::string pendulum(const std::string& formulation, double E = 2e11) {
  return R"J({"gravity": [0, 0, -9.81],
    "bodies": [{"name": "bar", "type": "beam", "from": [0, 0, 0], "to": [1, 0, 0], "up": [0, 0, 1],
      "section": {"shape": "rectangle", "width": 0.02, "height": 0.005},
      "material": {"density": 7800, "youngs_modulus": )J" + io::formatNumber(E) + R"J(},
      "formulation": )J" + formulation + R"J(}],
    "joints": [{"name": "pin", "type": "spherical", "a": {"body": "bar", "s": 0}, "b": {"body": "ground"}}],
    "sensors": [{"name": "tip", "type": "position", "at": {"body": "bar", "s": 1}},
                {"name": "e", "type": "energy"}],
    "solver": {"t_end": 1.0, "integrator": "hht", "step": 1e-3, "output_step": 0.01}})J";
}

double maxTipDifference(const std::vector<std::vector<double>>& a,
                        const std::vector<std::vector<double>>& b) {
  double d = 0;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    for (int k = 1; k <= 3; ++k) d = std::max(d, std::abs(a[i][k] - b[i][k]));
  return d;
}

// The pendulum's tip as a rigid beam and as a modal beam with no modes, both with `sets`
// applied: their largest difference (m).
double rigidAgainstNoModes(const std::vector<std::pair<std::string, std::string>>& sets) {
  std::string rigid_json = pendulum(R"J({"type": "rigid"})J");
  std::string modal_json = pendulum(R"J({"type": "modal", "modes": 0})J");
  EXPECT_TRUE(io::applyOverrides(rigid_json, sets).empty());
  EXPECT_TRUE(io::applyOverrides(modal_json, sets).empty());
  RunResult r1, r2;
  const auto rigid = test::runRows(rigid_json, r1);
  const auto modal = test::runRows(modal_json, r2);
  EXPECT_EQ(r2.status, "ok") << r2.error;
  EXPECT_EQ(rigid.size(), modal.size());
  return maxTipDifference(rigid, modal);
}

TEST(ModalScenes, WithoutModesTheModalBeamIsTheRigidBeam) {
  // Same mass, inertia and equations on the manifold p^T p_dot = 0. Under abm-pece, which
  // projects the velocities onto it, the two runs agree to round-off (measured 1e-15 m); under
  // index-3 HHT p^T p_dot drifts slightly and the two quadratic-velocity forms, which differ
  // by a multiple of that drift, part by about 1e-6 m over 2 s.
  EXPECT_LT(rigidAgainstNoModes({{"solver.integrator", "\"abm-pece\""}, {"solver.step", "1e-4"}}),
            1e-9);
}

TEST(ModalScenes, WithoutModesTheModalBeamConvergesToTheRigidBeamUnderTheImplicitIntegrators) {
  // Reference: the rigid beam. The index-3 implicit integrators hold p^T p_dot = 0 only to
  // O(h^2), and the rigid and the modal quadratic-velocity forms differ by a multiple of it,
  // so the two runs differ by O(h^2) and meet as h -> 0. Measured (hht and generalized-alpha
  // alike): 1.3e-6, 3.3e-7, 8.3e-8 m at h = 2e-3, 1e-3, 5e-4 (ratio 4.0: second order). The
  // hht of before issue 13 gave the same numbers (measured with its build): the difference
  // reported then (1e-6 m over 2 s at h = 1e-3) is this discretization error, not a defect.
  for (const char* integrator : {"hht", "generalized-alpha"}) {
    double last = 0;
    for (const char* h : {"2e-3", "1e-3", "5e-4"}) {
      const double d = rigidAgainstNoModes(
          {{"solver.integrator", std::string("\"") + integrator + "\""}, {"solver.step", h}});
      if (last > 0) EXPECT_NEAR(last / d, 4.0, 0.4) << integrator << " h = " << h;
      last = d;
    }
    EXPECT_LT(last, 1e-7) << integrator;
  }
}

TEST(ModalScenes, StiffModalBeamApproachesTheRigidBeam) {
  // The elastic part of the tip motion scales as 1/E: a thousand times stiffer, a thousand
  // times closer (within a factor of 3 for the discrete time stepping).
  RunResult r;
  const auto rigid = test::runRows(pendulum(R"J({"type": "rigid"})J"), r);
  const std::string modal = R"J({"type": "modal", "modes": 4})J";
  const double d1 = maxTipDifference(rigid, test::runRows(pendulum(modal, 2e11), r));
  const double d3 = maxTipDifference(rigid, test::runRows(pendulum(modal, 2e14), r));
  EXPECT_GT(d1, 1e-5);
  EXPECT_LT(d3, 3e-3 * d1);
}

TEST(ModalScenes, UndampedPendulumKeepsItsEnergy) {
  // Reference: energy is conserved; abm-pece at h = 1e-4 resolves the kept modes.
  std::string json = pendulum(R"J({"type": "modal", "modes": 4, "mode_set": "free"})J");
  ASSERT_TRUE(io::applyOverrides(json, {{"solver.integrator", "\"abm-pece\""},
                                        {"solver.step", "1e-4"}, {"solver.t_end", "0.5"}})
                  .empty());
  RunResult r;
  const auto rows = test::runRows(json, r);
  ASSERT_EQ(r.status, "ok") << r.error;
  double drift = 0, swing = 0;
  for (const auto& row : rows) {
    drift = std::max(drift, std::abs(row[7] - rows.front()[7]));  // e.total
    swing = std::max(swing, std::abs(row[4]));                     // e.kinetic
  }
  EXPECT_GT(swing, 1.0);
  EXPECT_LT(drift, 1e-6 * swing);
}

TEST(ModalScenes, AssembledJacobiansWithModalRigidAndAncfBodies) {
  // A modal beam pinned to ground, welded to a rigid block, tied by a spring to an ANCF cable,
  // by a revolute joint to a rigid link and by a spherical joint to a second (Craig-Bampton)
  // modal beam; a point force on the modal beam.
  auto sim = test::build(R"J({"gravity": [0, 0, -9.81],
    "bodies": [
      {"name": "m", "type": "beam", "from": [0, 0, 0], "to": [1, 0, 0], "up": [0, 0.3, 1],
       "section": {"shape": "rectangle", "width": 0.03, "height": 0.01},
       "material": {"density": 7800, "youngs_modulus": 2e9, "damping": {"stiffness_proportional": 1e-3}},
       "formulation": {"type": "modal", "modes": 3, "mode_set": "free", "fe_elements": 8}},
      {"name": "block", "type": "rigid", "mass": 0.5, "inertia": [1e-3, 0, 0, 0, 2e-3, 0, 0, 0, 3e-3],
       "position": [1, 0, 0]},
      {"name": "link", "type": "rigid", "mass": 0.2, "inertia": [1e-4, 0, 0, 0, 1e-4, 0, 0, 0, 1e-4],
       "position": [0.5, 0, -0.2]},
      {"name": "m2", "type": "beam", "from": [1, 0, 0], "to": [1, 0.6, 0.1], "up": [0, 0, 1],
       "section": {"shape": "rectangle", "width": 0.02, "height": 0.01},
       "material": {"density": 2700, "youngs_modulus": 7e8},
       "formulation": {"type": "modal", "modes": 2, "mode_set": "craig-bampton", "fe_elements": 6}},
      {"name": "c", "type": "beam", "from": [0, 0.5, 0], "to": [1, 0.5, 0],
       "section": {"shape": "circle", "diameter": 0.01},
       "material": {"density": 7800, "youngs_modulus": 2e9},
       "formulation": {"type": "ancf-cable", "elements": 2}}],
    "joints": [
      {"name": "pin", "type": "spherical", "a": {"body": "m", "s": 0}, "b": {"body": "ground"}},
      {"name": "weld", "type": "fixed", "a": {"body": "block"}, "b": {"body": "m", "s": 1}},
      {"name": "hinge", "type": "revolute", "axis": [0, 1, 0], "a": {"body": "link", "point": [0, 0, 0.2]},
       "b": {"body": "m", "s": 0.5}},
      {"name": "modal-modal", "type": "spherical", "a": {"body": "m2", "s": 0}, "b": {"body": "m", "s": 1}}],
    "forces": [
      {"name": "push", "type": "point_force", "at": {"body": "m", "s": 0.7}, "direction": [0, 0, 1], "value": "3*sin(t)"},
      {"name": "tie", "type": "spring_damper", "a": {"body": "m", "s": 0.3}, "b": {"body": "c", "s": 0.5},
       "stiffness": 100, "damping": 2}]})J");
  test::checkSystemJacobians(sim->system(), 0.02);
}

TEST(ModalScenes, RigidBlockWeldedToAModalTipStaysWelded) {
  // Reference: a fixed joint leaves no gap and no relative rotation (solver tolerance).
  RunResult r;
  const auto rows = test::runRows(R"J({"gravity": [0, 0, -9.81],
    "bodies": [
      {"name": "m", "type": "beam", "from": [0, 0, 0], "to": [1, 0, 0], "up": [0, 0, 1],
       "section": {"shape": "rectangle", "width": 0.03, "height": 0.01},
       "material": {"density": 7800, "youngs_modulus": 2e10},
       "formulation": {"type": "modal", "modes": 4}},
      {"name": "block", "type": "rigid", "mass": 0.5, "inertia": [1e-3, 0, 0, 0, 1e-3, 0, 0, 0, 1e-3],
       "position": [1, 0, 0]}],
    "joints": [
      {"name": "pin", "type": "spherical", "a": {"body": "m", "s": 0}, "b": {"body": "ground"}},
      {"name": "weld", "type": "fixed", "a": {"body": "block"}, "b": {"body": "m", "s": 1}}],
    "sensors": [{"name": "tip", "type": "position", "at": {"body": "m", "s": 1}},
                {"name": "block", "type": "position", "at": {"body": "block"}},
                {"name": "q", "type": "modal_coordinates", "body": "m"}],
    "solver": {"t_end": 1.0, "integrator": "hht", "step": 1e-3, "output_step": 0.01}})J", r);
  ASSERT_EQ(r.status, "ok") << r.error;
  double gap = 0, deformation = 0;
  for (const auto& row : rows) {
    for (int k = 0; k < 3; ++k) gap = std::max(gap, std::abs(row[1 + k] - row[4 + k]));
    for (int k = 7; k < 11; ++k) deformation = std::max(deformation, std::abs(row[k]));
  }
  EXPECT_LT(gap, 1e-8);
  EXPECT_GT(deformation, 1e-6);  // the beam does bend
}

}  // namespace
}  // namespace flexmbd

namespace flexmbd {
namespace {

TEST(ModalScenes, ModesFromAFileMatchTheBuiltInFeBeam) {
  // models/modes/rod-modes.json: the slider-crank rod as 10 lumped-mass frame elements.
  // Reference: the free-free Euler-Bernoulli rod, f1 = 4.730^2 / (2 pi L^2) sqrt(EI / rho A)
  // (302 Hz); lumped masses on 10 elements come out a few percent low.
  auto file = test::build(test::readModel("slider-crank-modes-file.json"));
  const auto* a = dynamic_cast<const ModalBody*>(file->compiledModel().bodies[2].get());
  ASSERT_NE(a, nullptr);
  const double d = 0.006, E = 7e10, rho = 2700, L = 0.3;
  const double EI = E * M_PI * std::pow(d, 4) / 64, rhoA = rho * M_PI * d * d / 4;
  const double f1 = std::pow(4.730041, 2) / (2 * M_PI * L * L) * std::sqrt(EI / rhoA);
  ASSERT_GE(a->modes(), 2);
  EXPECT_NEAR(a->basis().frequencies_hz[0] / f1, 1.0, 0.05);
  EXPECT_NEAR(a->basis().frequencies_hz[1] / f1, 1.0, 0.05);  // the other bending plane
}

}  // namespace
}  // namespace flexmbd

namespace flexmbd {
namespace {

// Lateral tip deflection of the spin-up beam in the hub frame, at each row.
std::vector<double> spinUpDeflection(const std::string& formulation, bool stiffening) {
  std::string json = test::readModel("spin-up-beam.json");
  EXPECT_TRUE(io::applyOverrides(json, {{"bodies.beam.formulation.type", "\"" + formulation + "\""},
                                        {"bodies.beam.formulation.geometric_stiffening",
                                         stiffening ? "true" : "false"},
                                        {"solver.t_end", "12"},
                                        {"solver.step", "2e-3"},
                                        {"solver.output_step", "0.1"}})
                  .empty());
  RunResult r;
  const auto rows = test::runRows(json, r);
  EXPECT_EQ(r.status, "ok") << r.error;
  std::vector<double> y;
  for (const auto& row : rows) {  // t, tip.x, tip.y, tip.z, hub.w, hub.x, hub.y, hub.z, ...
    const double th = 2 * std::atan2(row[7], row[4]);
    y.push_back(-row[1] * std::sin(th) + row[2] * std::cos(th));
  }
  return y;
}

TEST(ModalScenes, GeometricStiffeningRemovesTheSpuriousSofteningOfASpunUpBeam) {
  // Kane, Ryan & Banerjee (1987), Omega_s = 4 rad/s above the first bending frequency (3.8
  // rad/s). Reference: the geometrically exact ANCF cable (10 elements). Linear FFRF lags
  // too far behind the hub (measured 10 % deeper at the peak); with the inertial axial load's
  // geometric stiffness the modal beam follows the cable (measured 0.5 %).
  const std::vector<double> exact = spinUpDeflection("ancf-cable", false);
  const std::vector<double> linear = spinUpDeflection("modal", false);
  const std::vector<double> stiffened = spinUpDeflection("modal", true);
  double peak = 0, e_lin = 0, e_gs = 0;
  for (size_t i = 0; i < exact.size(); ++i) {
    peak = std::max(peak, std::abs(exact[i]));
    e_lin = std::max(e_lin, std::abs(linear[i] - exact[i]));
    e_gs = std::max(e_gs, std::abs(stiffened[i] - exact[i]));
  }
  EXPECT_GT(peak, 0.3);
  EXPECT_GT(e_lin, 0.08 * peak);
  EXPECT_LT(e_gs, 0.02 * peak);
}

}  // namespace
}  // namespace flexmbd

namespace flexmbd {
namespace {

TEST(ModalScenes, OneKeySwitchesTheSeedBeamBetweenFormulations) {
  // The seed 6.1 model runs as rigid, modal, ancf-cable and ancf-beam by changing only
  // bodies.beam.formulation.type (the modal_coordinates sensor then has no columns).
  for (const char* type : {"rigid", "modal", "ancf-cable", "ancf-beam"}) {
    RunResult r;
    const auto rows = test::runRows(seedScene({{"bodies.beam.formulation.type",
                                                std::string("\"") + type + "\""},
                                               {"solver.t_end", "0.05"}}),
                                    r);
    EXPECT_EQ(r.status, "ok") << type << ": " << r.error;
    EXPECT_FALSE(rows.empty()) << type;
  }
}

TEST(ModalScenes, ModalAndAncfPartWaysWhereMembraneStiffeningMatters) {
  // Both ends held in space: at a small load (1 N, 0.2 mm) the geometrically exact ANCF beam is
  // the linear simply supported beam (measured 0.5 % of the amplitude). At the seed's 100 N
  // (2 cm, twice the thickness) the stretching it must undergo carries an axial force several
  // times pi^2 EI / L^2: it comes out far stiffer than the linear modal superposition, which
  // the modal body reproduces (measured: ANCF peak about 40 % of the linear one).
  const auto peak = [](const std::string& file, const std::string& load, double scale,
                       double& err) {
    std::string json = test::readModel(file);
    EXPECT_TRUE(io::applyOverrides(json, {{"forces.drive.value", "\"" + load + "\""}}).empty());
    RunResult r;
    const auto rows = test::runRows(json, r);
    EXPECT_EQ(r.status, "ok") << r.error;
    double p = 0, ref = 0;
    err = 0;
    for (const auto& row : rows) {
      p = std::max(p, std::abs(row[1] * scale));
      ref = std::max(ref, std::abs(test::simplySupportedMidspan(row[0])));
      err = std::max(err, std::abs(row[1] * scale - test::simplySupportedMidspan(row[0])));
    }
    err /= ref;
    return p / ref;
  };
  double err_small, err_large, err_modal;
  peak("seed-modal-beam-ancf.json", "1*sin(20*t)", 100, err_small);
  const double ancf = peak("seed-modal-beam-ancf.json", "100*sin(20*t)", 1, err_large);
  const double modal = peak("seed-modal-beam.json", "100*sin(20*t)", 1, err_modal);
  EXPECT_LT(err_small, 0.01);
  EXPECT_LT(err_modal, 0.01);
  EXPECT_NEAR(modal, 1.0, 0.01);
  EXPECT_LT(ancf, 0.6);
}

}  // namespace
}  // namespace flexmbd

namespace flexmbd {
namespace {

TEST(ModalScenes, ModesOfAFineFeModelGiveTheSameAnswer) {
  // 2000 FE elements (1 mm, the section's thickness): the Lanczos path, with round-off in the
  // rigid-body eigenvalues at 4e-3 of the first elastic one. Reference: the analytic
  // superposition, as for 20 elements (the step's cost does not grow with the FE model).
  const double e = seedError({{"bodies.beam.formulation.mode_set", "\"free\""},
                              {"bodies.beam.formulation.modes", "10"},
                              {"bodies.beam.formulation.fe_elements", "2000"}});
  EXPECT_LT(e, 0.01);
}

}  // namespace
}  // namespace flexmbd

namespace flexmbd {
namespace {

// A 0.4 x 0.3 x 2 mm steel plate pinned at its four corners, as `formulation`.
std::string pinnedPlate(const std::string& formulation) {
  std::string joints;
  for (const char* uv : {"[0, 0]", "[1, 0]", "[0, 1]", "[1, 1]"})
    joints += std::string(joints.empty() ? "" : ",") + R"J({"name": "p)J" + uv[1] + uv[4] +
              R"J(", "type": "spherical", "a": {"body": "plate", "uv": )J" + uv +
              R"J(}, "b": {"body": "ground"}})J";
  return R"J({"gravity": [0, 0, 0], "bodies": [{"name": "plate", "type": "plate",
      "origin": [0, 0, 0], "u": [0.4, 0, 0], "v": [0, 0.3, 0], "thickness": 0.002,
      "material": {"density": 7800, "youngs_modulus": 2e11, "poisson_ratio": 0.3},
      "formulation": )J" + formulation + R"J(}], "joints": [)J" + joints + "]}";
}

TEST(ModalScenes, ModalPlateAndAncfPlateAgreeOnTheFirstFrequency) {
  // Two formulations of the same corner-pinned plate, linearized at rest: the modal plate
  // (Craig-Bampton at the four corners, 8 x 6 ACM elements) and the ANCF plate (8 x 6
  // elements), both with Adini's mid-surface shapes. Measured: 26.4438 and 26.4428 Hz (a
  // 16 x 12 ANCF mesh gives 26.29 Hz; 10 free-free modes, 27.30 Hz).
  auto modal = test::build(pinnedPlate(
      R"J({"type": "modal", "modes": 6, "mode_set": "craig-bampton", "fe_elements": [8, 6]})J"));
  auto ancf = test::build(pinnedPlate(R"J({"type": "ancf-plate", "elements": [8, 6]})J"));
  const std::vector<double> wm = test::naturalFrequencies(modal->system());
  const std::vector<double> wa = test::naturalFrequencies(ancf->system());
  ASSERT_FALSE(wm.empty());
  ASSERT_FALSE(wa.empty());
  EXPECT_NEAR(wm[0] / wa[0], 1.0, 1e-3) << wm[0] << " vs " << wa[0];
}

TEST(ModalScenes, ModalCoordinateScalesAreTheAmplitudesThatMoveTheBodyByAMetre) {
  // The scale of modal coordinate j (atol_j = rtol scale_j in the adaptive integrators) moves
  // the mode's most displaced lump by 1 m. Reference: sum m d_j^2 = Maa_jj over the lumps
  // (d_j the lump's displacement per unit a_j, rotation at its radius of gyration included),
  // so the largest d_j is at least the RMS sqrt(Maa_jj / m): scale_j <= sqrt(m / Maa_jj),
  // equality for a mode that moves every lump alike. The beam modes here spread over the whole
  // length (peak over RMS from sqrt(2) for a sine to about 4; measured scale_j / sqrt(m /
  // Maa_jj) 0.23 to 0.59), hence the range [0.1, 1]. Before: the torsion modes, whose
  // centreline does not move, got 1 / round-off (1.6e14 on the slider-crank's rod, 1.1e14 and
  // 1.0e15 on the seed beam).
  for (const char* file :
       {"flexible-slider-crank.json", "seed-modal-beam.json", "slider-crank-modes-file.json"}) {
    auto sim = test::build(test::readModel(file));
    const VecX& scale = sim->system().coordinateScale();
    int checked = 0;
    for (const auto& body : sim->compiledModel().bodies) {
      const auto* modal = dynamic_cast<const ModalBody*>(body.get());
      if (!modal) continue;
      const ModalBasis& b = modal->basis();
      double m = 0;
      for (const MassPoint& p : b.mass_points) m += p.m;
      for (int j = 0; j < modal->modes(); ++j) {
        double Mjj = 0;
        for (const MassPoint& p : b.mass_points)
          Mjj += p.m * p.Phi.col(j).squaredNorm() + p.Psi.col(j).dot(p.J * p.Psi.col(j));
        const double s = scale[body->offset() + 7 + j], bound = std::sqrt(m / Mjj);
        ASSERT_TRUE(std::isfinite(s)) << file << " mode " << j;
        EXPECT_LE(s, bound * (1 + 1e-12)) << file << " mode " << j;
        EXPECT_GE(s, 0.1 * bound) << file << " mode " << j;
        ++checked;
      }
    }
    EXPECT_GT(checked, 0) << file;
  }
}

// Max |column - reference| over the rows, for columns 1.. (t is column 0), relative to the
// largest |reference| of each column.
std::vector<double> relativeDifferences(const std::vector<std::vector<double>>& rows,
                                        const std::vector<std::vector<double>>& ref) {
  std::vector<double> err(ref.front().size(), 0.0), peak(ref.front().size(), 0.0);
  for (size_t i = 0; i < std::min(rows.size(), ref.size()); ++i)
    for (size_t k = 1; k < ref[i].size(); ++k) {
      err[k] = std::max(err[k], std::abs(rows[i][k] - ref[i][k]));
      peak[k] = std::max(peak[k], std::abs(ref[i][k]));
    }
  for (size_t k = 1; k < err.size(); ++k) err[k] /= peak[k];
  return err;
}

TEST(ModalScenes, FlexibleSliderCrankRunsAdaptivelyAtRtol1e4) {
  // Adaptive rk45 and abm-pece at rtol = 1e-4 on models/flexible-slider-crank.json, over
  // 0.15 s (rk45 used to blow up at t = 0.111 s, abm-pece at 0.003 s, with the rod's torsion
  // mode at a scale of 1.6e14). Reference: generalized-alpha at the fixed step 1e-5 s
  // (its own error against rk45 at rtol 1e-7, relative to each sensor's peak: 8e-7 slider.x,
  // 1.2e-3 mid.y, 1.6e-3 mid.z; measured for both adaptive runs against it: 8e-7, 1.2e-3,
  // 1.6e-3). mid.z is the rod's out-of-plane (gravity) bending alone: the mechanism is planar.
  auto scene = [](const std::vector<std::pair<std::string, std::string>>& sets) {
    std::string json = test::readModel("flexible-slider-crank.json");
    EXPECT_TRUE(io::applyOverrides(json, sets).empty());
    return json;
  };
  RunResult r;
  const auto ref = test::runRows(
      scene({{"solver.t_end", "0.15"}, {"solver.integrator", "\"generalized-alpha\""},
             {"solver.step", "1e-5"}}),
      r);
  ASSERT_EQ(r.status, "ok") << r.error;
  for (const char* integrator : {"rk45", "abm-pece"}) {
    const auto rows = test::runRows(
        scene({{"solver.t_end", "0.15"},
               {"solver.integrator", std::string("\"") + integrator + "\""},
               {"solver.rtol", "1e-4"}}),
        r);
    EXPECT_EQ(r.status, "ok") << integrator << ": " << r.error;
    if (r.status != "ok") continue;
    ASSERT_EQ(rows.size(), ref.size()) << integrator;
    const std::vector<double> err = relativeDifferences(rows, ref);
    EXPECT_LT(err[1], 1e-5) << integrator << " slider.x";  // column order: the model's sensors
    EXPECT_LT(err[4], 5e-3) << integrator << " mid.y";
    EXPECT_LT(err[5], 1e-2) << integrator << " mid.z";
  }
}

}  // namespace
}  // namespace flexmbd
