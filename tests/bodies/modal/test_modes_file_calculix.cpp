// core/bodies/modal/modes_file.cpp with what a real FE program writes: a steel beam meshed
// with 20-node bricks and run by CalculiX (ccx) in the test, imported from its .frd
// (io/frd_io.h), against Euler-Bernoulli and flexmbd's own FE beam (beam_modes.h); then the
// seed's 6.1 scene run with the CalculiX modes. Skipped when ccx is absent, unless
// FLEXMBD_CCX_REQUIRED is set.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "bodies/modal/beam_modes.h"
#include "bodies/modal/eigen_modes.h"
#include "bodies/modal/modal_body.h"
#include "bodies/modal/modal_descriptor.h"
#include "bodies/modal/modes_file.h"
#include "io/frd_io.h"
#include "io/model_io.h"
#include "support/calculix.h"
#include "support/fixture.h"
#include "support/frequencies.h"
#include "support/seed_beam.h"

namespace flexmbd {
namespace {

constexpr double kTwoPi = 6.283185307179586476925;

// The modes data of a CalculiX job's .frd (and its matrices when written).
spec::ModesData importJob(const std::string& dir, const std::string& job, double density,
                          bool matrices) {
  io::CalculixMatrixFiles m;
  if (matrices) {
    m.dof = io::readFile(dir + "/" + job + ".dof");
    m.sti = io::readFile(dir + "/" + job + ".sti");
    m.mas = io::readFile(dir + "/" + job + ".mas");
    m.dof_name = job + ".dof", m.sti_name = job + ".sti", m.mas_name = job + ".mas";
  }
  spec::ModesData d;
  const auto issues = io::modesDataFromFrd(io::readFile(dir + "/" + job + ".frd"), job + ".frd",
                                           density, m, d);
  for (const auto& i : issues) ADD_FAILURE() << i.path << ": " << i.message;
  return d;
}

// Euler-Bernoulli free-free bending: f_n = (beta_n L)^2 / (2 pi L^2) sqrt(EI / rho A), beta_n L
// the roots of cos x cosh x = 1.
double eulerBernoulliFreeFree(int n, double L, double EI, double rhoA) {
  static const double betaL[] = {4.730040745, 7.853204624, 10.99560784};
  return std::pow(betaL[n - 1], 2) / (kTwoPi * L * L) * std::sqrt(EI / rhoA);
}

// Body-frame point of the beam at s (origin at the midpoint).
auto beamPoint(double L) {
  return [L](double s, double) { return Eigen::Vector3d((s - 0.5) * L, 0, 0); };
}

TEST(ModesFileCalculix, FreeFreeBeamMatchesEulerBernoulliAndTheFeBeam) {
  FLEXMBD_REQUIRE_CCX();
  // 1 m x 20 mm x 20 mm steel, 40 x 2 x 2 C3D20R: free-free, 16 modes (6 rigid).
  test::CalculixBeam b;
  const std::string dir = test::calculixDirectory("free");
  const test::CalculixCleanup cleanup{dir};
  ASSERT_TRUE(test::runCalculix(dir, "beam", b)) << "see " << dir << "/beam.log";
  const spec::ModesData d = importJob(dir, "beam", b.density, false);
  ASSERT_EQ(d.nodes.size(), 1221u);  // 41 x 9 corner + 40 x 9 + 41 x 12 midside nodes
  ASSERT_TRUE(d.solid);
  // Mass: the node masses add up to rho L b h.
  double mass = 0;
  for (const auto& n : d.nodes) mass += n.mass;
  const double A = b.width * b.height, I = b.width * std::pow(b.height, 3) / 12;
  EXPECT_NEAR(mass, b.density * b.length * A, 1e-9 * mass);

  const ModalBasis solid = basisFromModesData(d, 4, beamPoint(b.length));
  // flexmbd's FE beam of the same body: 40 Euler-Bernoulli elements with rotary inertia.
  BeamModalInput in;
  in.length = b.length;
  in.rhoA = b.density * A;
  in.rhoIy = in.rhoIz = b.density * I;
  in.EA = b.E * A;
  in.EIy = in.EIz = b.E * I;
  in.GJ = b.E / (2 * (1 + b.nu)) * 0.1406 * std::pow(b.width, 4);
  in.fe_elements = 40;
  in.modes = 4;
  const ModalBasis beam = beamModes(in);
  // ccx's own frequencies (consistent mass): the 7th to 10th modes of the .frd (6 rigid first).
  std::vector<double> file_hz;
  for (const auto& m : d.modes)
    if (m.frequency_hz > 1.0) file_hz.push_back(m.frequency_hz);
  ASSERT_GE(file_hz.size(), 4u);
  // Modes 1-2 and 3-4: the first two bending pairs (y and z, equal on a square section).
  // Tolerance 1 %: the solid includes shear deformation and rotary inertia, which lower the
  // frequencies by about (n pi r / L)^2 relative (r = h / sqrt 12; 0.1 % and 0.4 % here), and
  // C3D20R at 40 x 2 x 2 is converged to better than that. The body's frequencies are those of
  // the shapes with its lumped (HRZ) node masses (Rayleigh-Ritz), 0.15 % to 0.25 % below ccx's
  // with its consistent mass: also within 1 %.
  for (int k = 0; k < 4; ++k) {
    const double eb = eulerBernoulliFreeFree(k / 2 + 1, b.length, b.E * I, b.density * A);
    std::printf("mode %d: CalculiX %.3f Hz (the body, node masses: %.3f Hz), Euler-Bernoulli "
                "%.3f Hz, flexmbd FE beam %.3f Hz\n",
                k + 1, file_hz[k], solid.frequencies_hz(k), eb, beam.frequencies_hz(k));
    EXPECT_NEAR(file_hz[k], eb, 0.01 * eb) << k;
    EXPECT_NEAR(file_hz[k], beam.frequencies_hz(k), 0.01 * eb) << k;
    EXPECT_NEAR(solid.frequencies_hz(k), file_hz[k], 0.01 * eb) << k;
  }
  // The end section's rotation: on the FE beam the first y-bending mode turns the end by
  // Psi_z = r Phi_y (v' = r v at s = 1). The solid's first pair mixes y and z bending; each
  // of its modes must turn the end the same way: Psi_z = r Phi_y and Psi_y = -r Phi_z (w' = r w,
  // theta_y = -w'). Tolerance 2 %: shear adds to the solid's end rotation.
  const ModalPoint fe_end = beam.at(1.0, -1);
  int y_mode = std::abs(fe_end.Phi(1, 0)) > std::abs(fe_end.Phi(2, 0)) ? 0 : 1;
  const double r = fe_end.Psi(2, y_mode) / fe_end.Phi(1, y_mode);
  const ModalPoint end = solid.at(1.0, -1);
  for (int k = 0; k < 2; ++k) {
    const double scale = end.Phi.col(k).norm() * std::abs(r);
    EXPECT_NEAR(end.Psi(2, k), r * end.Phi(1, k), 0.02 * scale) << k;
    EXPECT_NEAR(end.Psi(1, k), -r * end.Phi(2, k), 0.02 * scale) << k;
    EXPECT_NEAR(end.Psi(0, k), 0.0, 1e-3 * scale) << k;  // no torsion in bending
  }
}

// The seed's 6.1 beam (models/seed-modal-beam.json: 2 m x 0.1 m x 0.01 m, E = 207 GPa,
// 7700 kg/m^3) as C3D20R bricks, 40 x 2 x 1: nodes on the axis at both ends and at mid-span
// (where the joints, the load and the sensor are).
test::CalculixBeam seedBeam() {
  test::CalculixBeam b;
  b.length = 2.0;
  b.width = 0.1;
  b.height = 0.01;
  b.nx = 40, b.ny = 2, b.nz = 1;
  b.E = 207e9, b.nu = 0.3, b.density = 7700;
  return b;
}

// Euler-Bernoulli, simply supported: (pi / L)^2 sqrt(EI / rho A) / (2 pi), Hz.
const double kSeedFirstHz =
    std::pow(M_PI / 2, 2) * std::sqrt(207e9 * 0.1 * std::pow(0.01, 3) / 12 / 7.7) / kTwoPi;

// The lowest natural frequency (Hz) of the seed's scene with the overrides `sets`, linearized
// (the pinned-pinned beam's first bending mode).
double seedFirstFrequency(const std::vector<std::pair<std::string, std::string>>& sets) {
  std::string json = test::readModel("seed-modal-beam.json");
  EXPECT_TRUE(io::applyOverrides(json, sets).empty());
  auto sim = test::build(json);
  const std::vector<double> w = test::naturalFrequencies(sim->system());
  return w.empty() ? 0.0 : w[0] / kTwoPi;
}

// Rows (t, mid.z, ...) of the seed's run with the overrides `sets`.
std::vector<std::vector<double>> seedRun(const std::vector<std::pair<std::string, std::string>>& sets) {
  std::string json = test::readModel("seed-modal-beam.json");
  EXPECT_TRUE(io::applyOverrides(json, sets).empty());
  RunResult r;
  auto rows = test::runRows(json, r);
  EXPECT_EQ(r.status, "ok") << r.error;
  return rows;
}

TEST(ModesFileCalculix, SeedBeamRunsWithCalculixFreeModes) {
  FLEXMBD_REQUIRE_CCX();
  const std::string dir = test::calculixDirectory("seed");
  const test::CalculixCleanup cleanup{dir};
  ASSERT_TRUE(test::runCalculix(dir, "seed", seedBeam())) << "see " << dir << "/seed.log";
  // 10 free-free modes either way: flexmbd's FE beam, and CalculiX's solid.
  const auto builtin = seedRun({{"bodies.beam.formulation.mode_set", "\"free\""},
                                    {"bodies.beam.formulation.modes", "10"}});
  const auto calculix = seedRun({{"bodies.beam.formulation.mode_set", "\"free\""},
                                     {"bodies.beam.formulation.modes", "10"},
                                     {"bodies.beam.formulation.modes_file",
                                      "\"" + dir + "/seed.frd\""}});
  ASSERT_EQ(calculix.size(), builtin.size());
  // First pinned-pinned frequency against Euler-Bernoulli, (pi / L)^2 sqrt(EI / rho A) / 2 pi
  // = 5.879 Hz; ccx's own solid pinned at the same nodes gives 5.8778 Hz (measured). 0.1 %.
  const double f_builtin = seedFirstFrequency({{"bodies.beam.formulation.mode_set", "\"free\""},
                                               {"bodies.beam.formulation.modes", "10"}});
  const double f_calculix =
      seedFirstFrequency({{"bodies.beam.formulation.mode_set", "\"free\""},
                          {"bodies.beam.formulation.modes", "10"},
                          {"bodies.beam.formulation.modes_file", "\"" + dir + "/seed.frd\""}});
  std::printf("first pinned-pinned frequency: built-in %.5f Hz, CalculiX %.5f Hz\n", f_builtin,
              f_calculix);
  EXPECT_NEAR(f_calculix, kSeedFirstHz, 1e-3 * kSeedFirstHz);
  // Reference: the simply supported Euler-Bernoulli beam by modal superposition (seed 6.1);
  // the built-in free set is within 0.4 % of it (test_modal_scenes.cpp). The history is
  // sensitive to the first pinned-pinned frequency (the free vibration from rest runs for 6
  // periods: 0.1 % of frequency is about 1 % of the peak), which the solid with its node
  // masses and the FE beam give within 0.01 % of each other here. Measured: 0.11 % of the peak
  // from the built-in run, 0.42 % from the analytic one; tolerances 0.5 % and 1 %.
  double peak = 0, vs_builtin = 0, vs_analytic = 0;
  for (std::size_t i = 0; i < builtin.size(); ++i) {
    const double ref = test::simplySupportedMidspan(calculix[i][0]);
    peak = std::max(peak, std::abs(ref));
    vs_builtin = std::max(vs_builtin, std::abs(calculix[i][1] - builtin[i][1]));
    vs_analytic = std::max(vs_analytic, std::abs(calculix[i][1] - ref));
  }
  std::printf("seed 6.1, mid-span z: CalculiX modes vs built-in %.3g, vs analytic %.3g of the "
              "peak %.4g m\n", vs_builtin / peak, vs_analytic / peak, peak);
  EXPECT_LT(vs_builtin, 0.005 * peak);
  EXPECT_LT(vs_analytic, 0.01 * peak);
}

// A solid mesh's matrix over its node translations, both triangles.
Eigen::SparseMatrix<double> sparseOf(const spec::SparseDofMatrix& A) {
  std::vector<Eigen::Triplet<double>> t;
  for (std::size_t k = 0; k < A.values.size(); ++k) {
    t.emplace_back(A.rows[k], A.columns[k], A.values[k]);
    if (A.rows[k] != A.columns[k]) t.emplace_back(A.columns[k], A.rows[k], A.values[k]);
  }
  Eigen::SparseMatrix<double> S(A.size, A.size);
  S.setFromTriplets(t.begin(), t.end());
  return S;
}

TEST(ModesFileCalculix, TheJobsMatricesGiveItsFrequencies) {
  FLEXMBD_REQUIRE_CCX();
  // The import of job.sti, job.mas and job.dof (node-major reordering included) checked
  // against ccx's own eigenvalues: the free-free problem of the matrices read, solved by
  // flexmbd's sparse Lanczos, gives the .frd's frequencies (printed there to 10 digits).
  const std::string dir = test::calculixDirectory("matrices");
  const test::CalculixCleanup cleanup{dir};
  test::CalculixBeam b = seedBeam();
  b.matrices = true;
  ASSERT_TRUE(test::runCalculix(dir, "seed", b)) << "see " << dir << "/seed.log";
  const spec::ModesData d = importJob(dir, "seed", b.density, true);
  ASSERT_TRUE(d.solid_stiffness && d.solid_mass);
  EigenSolveOptions o;
  o.shift = -1.0;  // below the rigid-body modes (K is singular)
  const EigenModes e = lowestModes(sparseOf(*d.solid_stiffness), sparseOf(*d.solid_mass), 16, o);
  for (int k = 6; k < 16; ++k) {
    const double hz = std::sqrt(e.values(k)) / kTwoPi, file_hz = d.modes[k].frequency_hz;
    EXPECT_NEAR(hz, file_hz, 1e-6 * file_hz) << k;
  }
  // And the shapes: the .frd's first elastic mode, as ccx normalizes it (unit modal mass).
  const Eigen::SparseMatrix<double> M = sparseOf(*d.solid_mass);
  Eigen::VectorXd phi(M.rows());
  for (std::size_t i = 0; i < d.nodes.size(); ++i)
    for (int j = 0; j < 3; ++j) phi(3 * i + j) = d.modes[6].shape[i][j];
  EXPECT_NEAR(phi.dot(M * phi), 1.0, 1e-4);  // the .frd prints 6 digits
}

TEST(ModesFileCalculix, SeedBeamRunsWithCraigBamptonModesOfCalculixMatrices) {
  FLEXMBD_REQUIRE_CCX();
  const std::string dir = test::calculixDirectory("seed-cb");
  const test::CalculixCleanup cleanup{dir};
  test::CalculixBeam b = seedBeam();
  b.matrices = true;
  ASSERT_TRUE(test::runCalculix(dir, "seed", b)) << "see " << dir << "/seed.log";
  // The model's own set: craig-bampton, 4 fixed-interface modes, at the two pins and the load.
  const std::vector<std::pair<std::string, std::string>> cb = {
      {"bodies.beam.formulation.modes_file", "\"" + dir + "/seed.frd\""}};
  std::string json = test::readModel("seed-modal-beam.json");
  ASSERT_TRUE(io::applyOverrides(json, cb).empty());
  auto sim = test::build(json);
  // Coordinates as the built-in set: 4 + 3 translations at each of the 3 points + 1 rotation
  // (the spin about the axis) - 6 rigid = 8 modes.
  const auto* body = dynamic_cast<const ModalBody*>(sim->compiledModel().bodies[1].get());
  ASSERT_NE(body, nullptr);
  EXPECT_EQ(body->modes(), 8);
  EXPECT_NE(body->basis().description.find("Craig-Bampton modes of seed.sti"), std::string::npos)
      << body->basis().description;
  // Drawn along its axis: the 41 nodes at y = z = 0 (of 773).
  const Drawing drawing = modalFormulation().draw(sim->model().bodies[0], *body);
  ASSERT_TRUE(drawing.line.has_value());
  EXPECT_EQ(drawing.line->size(), 41u);
  EXPECT_EQ(drawing.node_points.size(), 773u);
  const auto builtin = seedRun({});
  const auto calculix = seedRun(cb);
  // The CLI reports what was done: a model beside the job, its modes_file relative to it.
  std::string beside = test::readModel("seed-modal-beam.json");
  ASSERT_TRUE(io::applyOverrides(beside, {{"bodies.beam.formulation.modes_file", "\"seed.frd\""}}).empty());
  std::ofstream(dir + "/seed-model.json") << beside;
  const std::string cmd = std::string(FLEXMBD_BINARY) + " modes '" + dir + "/seed-model.json' beam > '" +
                          dir + "/modes.out' 2> '" + dir + "/modes.err'";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << io::readFile(dir + "/modes.err");
  const std::string told = io::readFile(dir + "/modes.err");
  EXPECT_NE(told.find("Craig-Bampton modes of seed.sti and seed.mas"), std::string::npos) << told;
  EXPECT_NE(told.find("CalculiX seed.frd: 80 elements"), std::string::npos) << told;
  const double f_calculix = seedFirstFrequency(cb);
  std::printf("first pinned-pinned frequency: built-in %.5f Hz, CalculiX %.5f Hz\n",
              seedFirstFrequency({}), f_calculix);
  EXPECT_NEAR(f_calculix, kSeedFirstHz, 1e-3 * kSeedFirstHz);
  ASSERT_EQ(calculix.size(), builtin.size());
  double peak = 0, vs_builtin = 0, vs_analytic = 0;
  for (std::size_t i = 0; i < builtin.size(); ++i) {
    const double ref = test::simplySupportedMidspan(calculix[i][0]);
    peak = std::max(peak, std::abs(ref));
    vs_builtin = std::max(vs_builtin, std::abs(calculix[i][1] - builtin[i][1]));
    vs_analytic = std::max(vs_analytic, std::abs(calculix[i][1] - ref));
  }
  std::printf("seed 6.1 craig-bampton, mid-span z: CalculiX vs built-in %.3g, vs analytic %.3g "
              "of the peak %.4g m\n", vs_builtin / peak, vs_analytic / peak, peak);
  // As for the free set (above). Measured: 0.15 % of the peak from the built-in run, 0.14 %
  // from the analytic one (the built-in craig-bampton run is within 1 %: test_modal_scenes.cpp).
  EXPECT_LT(vs_builtin, 0.005 * peak);
  EXPECT_LT(vs_analytic, 0.005 * peak);
}

}  // namespace
}  // namespace flexmbd
