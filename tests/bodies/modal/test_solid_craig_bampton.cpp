// core/bodies/modal/solid_craig_bampton.cpp: Craig-Bampton modes of a mesh without
// rotational dofs (a space truss, tests/support/truss_beam.h). References: the dense
// free-free eigenproblem of the same K and M (exact when every fixed-interface mode is kept;
// an upper bound, by Rayleigh-Ritz, otherwise).
#include <gtest/gtest.h>

#include <stdexcept>

#include "bodies/modal/solid_craig_bampton.h"
#include "support/truss_beam.h"

namespace flexmbd {
namespace {

constexpr double kTwoPi = 6.283185307179586476925;

// The free-free elastic frequencies (Hz) of the truss (unit node masses: M = I).
Eigen::VectorXd freeFrequencies(const Eigen::MatrixXd& K) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> e(K);
  EXPECT_LT(e.eigenvalues()(5), 1e-6 * e.eigenvalues()(6));  // 6 rigid-body modes, no more
  return e.eigenvalues().tail(K.rows() - 6).cwiseSqrt() / kTwoPi;
}

std::vector<SolidInterface> ends(const test::TrussBeam& t, bool rotations) {
  return {{Eigen::Vector3d(-t.length / 2, 0, 0), rotations}, {Eigen::Vector3d(t.length / 2, 0, 0), false}};
}

TEST(SolidCraigBampton, EveryFixedInterfaceModeGivesTheFreeFreeFrequencies) {
  test::TrussBeam t;
  Eigen::MatrixXd K;
  const spec::ModesData d = test::trussBeam(t, &K);
  const Eigen::VectorXd exact = freeFrequencies(K);
  // Interface: 3 + 3 translations and the spin about the axis at the first end (7 dofs), so
  // 105 - 7 = 98 interior dofs; all their modes: the basis spans everything.
  const SolidModes m = solidCraigBampton(d, ends(t, false), 1000, 1e-9);
  ASSERT_EQ(m.frequencies_hz.size(), exact.size());
  for (int k = 0; k < exact.size(); ++k) EXPECT_NEAR(m.frequencies_hz(k), exact(k), 1e-7 * exact(k)) << k;
  EXPECT_NE(m.how.find("98 fixed-interface + 7 constraint modes"), std::string::npos) << m.how;
}

TEST(SolidCraigBampton, FewFixedInterfaceModesBoundTheFrequenciesFromAbove) {
  test::TrussBeam t;
  Eigen::MatrixXd K;
  const spec::ModesData d = test::trussBeam(t, &K);
  const Eigen::VectorXd exact = freeFrequencies(K);
  // 4 fixed-interface modes + 9 constraint modes (6 at the first end, which uses its
  // orientation, 3 at the other) - 6 rigid = 7 modes.
  const SolidModes m = solidCraigBampton(d, ends(t, true), 4, 1e-9);
  ASSERT_EQ(m.frequencies_hz.size(), 7);
  for (int k = 0; k < 7; ++k) EXPECT_GE(m.frequencies_hz(k), exact(k) * (1 - 1e-9)) << k;
  // The lowest two bending modes (y and z) are within 3 % (measured 1.6 % on this coarse,
  // 6-bay truss), and closer with 12 fixed-interface modes.
  EXPECT_NEAR(m.frequencies_hz(0), exact(0), 0.03 * exact(0));
  EXPECT_NEAR(m.frequencies_hz(1), exact(1), 0.03 * exact(1));
  const SolidModes more = solidCraigBampton(d, ends(t, true), 12, 1e-9);
  EXPECT_LT(more.frequencies_hz(0) - exact(0), 0.5 * (m.frequencies_hz(0) - exact(0)));
  // Unit modal mass (M = I), and rigid motion is not in the shapes: orthogonal to translations.
  const Eigen::MatrixXd G = m.shapes.transpose() * m.shapes;
  EXPECT_LT((G - Eigen::MatrixXd::Identity(7, 7)).cwiseAbs().maxCoeff(), 1e-8);
  for (int j = 0; j < 3; ++j) {
    Eigen::VectorXd tr = Eigen::VectorXd::Zero(m.shapes.rows());
    for (Eigen::Index i = j; i < tr.size(); i += 3) tr(i) = 1;
    EXPECT_LT((tr.transpose() * m.shapes).cwiseAbs().maxCoeff(), 1e-8) << j;
  }
}

TEST(SolidCraigBampton, ProblemsThrow) {
  test::TrussBeam t;
  spec::ModesData d = test::trussBeam(t);
  // No node on the axis at the station.
  EXPECT_THROW(solidCraigBampton(d, {{Eigen::Vector3d(0.05, 0, 0), false}}, 4, 1e-9),
               std::invalid_argument);
  // No matrices.
  d.solid_stiffness.reset();
  EXPECT_THROW(solidCraigBampton(d, ends(t, false), 4, 1e-9), std::invalid_argument);
}

}  // namespace
}  // namespace flexmbd
