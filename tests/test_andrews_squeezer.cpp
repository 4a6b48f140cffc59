// Andrews' squeezing mechanism (models/andrews-squeezer.json) against the reference solution of
// the Test Set for IVP Solvers (Mazzia & Magherini, problem 'andrews', andrews.f rev. 1.2,
// subroutine andsoln: PSIDE at rtol = atol = 1e-14; also in the R package deTestSet,
// src/Ex_andrews.f), the seven angles of Hairer & Wanner, Solving ODEs II, sec. VII.7, at
// t = 0.03 s.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "io/csv.h"
#include "support/fixture.h"

namespace flexmbd {
namespace {

using Overrides = std::vector<std::pair<std::string, std::string>>;

// beta, Theta, gamma, Phi, delta, Omega, epsilon (rad) at t = 0.03 s: andsoln's y(1) ... y(7).
constexpr std::array<double, 7> kReference = {
    0.1581077119629904e+2, -0.1575637105984298e+2, 0.4082224013073101e-1,
    -0.5347301163226948e+0, 0.5244099658805304e+0, 0.5347301163226948e+0,
    0.1048080741042263e+1};

// Largest |angle - reference| at t = 0.03 s of the model run with `sets` applied (rad);
// infinity when the run fails. Each body's absolute angle about z is 2 atan2(q.z, q.w) of its
// orientation sensor, unwrapped from one output row to the next; the test set's angles are
// those of bodies 1, 3, 5, 7 and the relative ones of bodies 2, 4, 6 (the model's description).
double andrewsErrorWith(const Overrides& sets) {
  std::string json = test::readModel("andrews-squeezer.json");
  EXPECT_TRUE(io::applyOverrides(json, sets).empty());
  auto sim = test::build(json);
  std::array<int, 7> w{}, z{};
  for (int b = 0; b < 7; ++b) {
    const std::string q = "q" + std::to_string(b + 1);
    for (int c = 0; c < static_cast<int>(sim->columns().size()); ++c) {
      if (sim->columns()[c] == q + ".w") w[b] = c;
      if (sim->columns()[c] == q + ".z") z[b] = c;
    }
  }
  std::array<double, 7> psi{}, last{};
  bool first = true;
  double t_last = 0, largest_increment = 0;
  const RunResult r = sim->run([&](double t, const std::vector<double>& v) {
    for (int b = 0; b < 7; ++b) {
      const double a = 2 * std::atan2(v[z[b]], v[w[b]]);
      if (first) {
        psi[b] = a;
      } else {
        const double d = std::remainder(a - last[b], 2 * M_PI);
        largest_increment = std::max(largest_increment, std::abs(d));
        psi[b] += d;
      }
      last[b] = a;
    }
    first = false;
    t_last = t;
  });
  EXPECT_EQ(r.status, "ok") << r.error;
  EXPECT_NEAR(t_last, 0.03, 1e-12);
  // Unwrapping needs well under half a turn between rows (the crank turns about 0.15 rad).
  EXPECT_LT(largest_increment, 1.0) << "output_step too coarse to unwrap the angles";
  if (r.status != "ok") return std::numeric_limits<double>::infinity();
  const std::array<double, 7> angles = {psi[0], psi[1] - psi[0], psi[2], psi[3] - psi[4],
                                        psi[4], psi[5] - psi[6], psi[6]};
  double err = 0;
  for (int i = 0; i < 7; ++i) err = std::max(err, std::abs(angles[i] - kReference[i]));
  return err;
}

// The same with `integrator` at a fixed `step` (rtol = 0), or adaptive with `rtol` from a
// first sub-step `step`; t_end 0.03 s, output every 1e-4 s.
double andrewsError(const std::string& integrator, double step, double rtol = 0) {
  std::string solver = R"({"t_end": 0.03, "output_step": 1e-4, "integrator": ")" + integrator +
                       R"(", "step": )" + io::formatNumber(step);
  if (rtol > 0) solver += R"(, "rtol": )" + io::formatNumber(rtol);
  return andrewsErrorWith({{"solver", solver + "}"}});
}

TEST(AndrewsSqueezer, AndrewsSqueezerMatchesTheTestSetReference) {
  // Reference: the test set's solution at t = 0.03 s (kReference). rk45 at rtol 1e-8 (about
  // 360 steps, 0.1 s) measured 1.4e-9 rad; converged runs (rk45 fixed h <= 2e-5, abm-pece
  // h <= 1e-6) and an independent RK4 integration of the test set's own 7-angle equations in
  // double precision all land 1.43e-9 rad (Theta) from it.
  EXPECT_LT(andrewsError("rk45", 1e-6, 1e-8), 1e-6);
}

TEST(AndrewsSqueezer, DefaultIntegratorAtTheRecommendedSettingIsWithin1e6) {
  // Reference: the test set's solution at t = 0.03 s. The format's default integrator
  // (generalized-alpha) adaptive at rtol 1e-7, the setting docs/tradeoff.md recommends for
  // this scene (its error is 0.3 to 2 times rtol times the excursion; beta sweeps 15.8 rad):
  // measured 7.0e-7 rad in 37,207 sub-steps (2.6 s); rtol 1e-8: 1.3e-7 rad (116,629, 11 s).
  const double err = andrewsErrorWith(
      {{"solver", R"({"t_end": 0.03, "output_step": 1e-4, "step": 1e-6, "rtol": 1e-7})"}});
  EXPECT_LT(err, 1e-6);
}

TEST(AndrewsSqueezer, HhtAndGeneralizedAlphaAreSecondOrderOnIt) {
  // Reference: the test set's solution. Before the fix (issue 13) hht measured 4.2e-2 rad at
  // h = 1e-5 and 1.0e-2 at 2.5e-6 (first order); now 2.7e-4 and 1.7e-5 (ratio 16.2, order
  // 2.0); generalized-alpha 2.3e-4 and 1.4e-5 (order 2.0).
  for (const char* integrator : {"hht", "generalized-alpha"}) {
    const double e1 = andrewsError(integrator, 1e-5), e2 = andrewsError(integrator, 2.5e-6);
    const double order = std::log(e1 / e2) / std::log(4.0);
    EXPECT_GT(order, 1.8) << integrator << ": " << e1 << ", " << e2;
    EXPECT_LT(e2, 3e-5) << integrator;
  }
}

}  // namespace
}  // namespace flexmbd
