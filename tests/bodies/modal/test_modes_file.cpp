// core/bodies/modal/modes_file.cpp: a ModalBasis from a modes file's content. The models are
// lumped masses on springs or on a massless beam, whose modes are known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bodies/modal/modes_file.h"
#include "support/truss_beam.h"

namespace flexmbd {
namespace {

using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

constexpr double kTwoPi = 6.283185307179586476925;

spec::ModesNode node(double x, double m, std::optional<std::array<double, 9>> J = std::nullopt,
                     double y = 0.0) {
  spec::ModesNode n;
  n.position = {x, y, 0.0};
  n.mass = m;
  n.inertia = J;
  return n;
}

// Nodes at x = -1, 0, 1 (a beam of length 2, origin at its midpoint), each of mass m.
spec::ModesData threeMasses(double m) {
  spec::ModesData d;
  for (int i = 0; i < 3; ++i) {
    d.nodes.push_back(node(i - 1.0, m));
    d.nodes.back().path = "nodes[" + std::to_string(i) + "]";
  }
  return d;
}

// A mode translating the three nodes along axis `dir` by w.
spec::ModeShapeData mode(double frequency_hz, int dir, std::array<double, 3> w) {
  spec::ModeShapeData mode;
  mode.frequency_hz = frequency_hz;
  for (double wi : w) {
    std::array<double, 6> entry{};
    entry[static_cast<std::size_t>(dir)] = wi;
    mode.shape.push_back(entry);
    mode.has_rotations.push_back(false);
  }
  return mode;
}

double hz(double omega2) { return std::sqrt(omega2) / kTwoPi; }

spec::DofMatrix dofMatrix(const std::string& path, const MatrixXd& A) {
  spec::DofMatrix m;
  m.path = path;
  m.size = static_cast<int>(A.rows());
  for (int i = 0; i < A.rows(); ++i) {
    for (int j = 0; j < A.cols(); ++j) m.values.push_back(A(i, j));
  }
  return m;
}

// A free chain of `nodes` nodes, neighbours joined by a spring of stiffness k[c] on each
// node dof c (3 or 6 per node): K = K_chain (x) diag(k).
MatrixXd chainStiffness(int nodes, const std::vector<double>& k) {
  const int d = static_cast<int>(k.size());
  MatrixXd K = MatrixXd::Zero(nodes * d, nodes * d);
  for (int e = 0; e + 1 < nodes; ++e) {
    for (int c = 0; c < d; ++c) {
      const int a = d * e + c, b = d * (e + 1) + c;
      K(a, a) += k[c];
      K(b, b) += k[c];
      K(a, b) -= k[c];
      K(b, a) -= k[c];
    }
  }
  return K;
}

// sum m Phi^T Phi + Psi^T J Psi over the mass points: the modal mass.
MatrixXd modalMass(const ModalBasis& b) {
  MatrixXd M = MatrixXd::Zero(b.modes(), b.modes());
  for (const auto& p : b.mass_points)
    M += p.m * p.Phi.transpose() * p.Phi + p.Psi.transpose() * p.J * p.Psi;
  return M;
}

void expectUnitModalMass(const ModalBasis& b) {
  EXPECT_LT((modalMass(b) - MatrixXd::Identity(b.modes(), b.modes())).cwiseAbs().maxCoeff(), 1e-12);
}

void expectDiagonal(const MatrixXd& A, const VectorXd& diagonal, double rel) {
  ASSERT_EQ(A.rows(), diagonal.size());
  const double scale = diagonal.cwiseAbs().maxCoeff();
  MatrixXd expected = diagonal.asDiagonal();
  EXPECT_LT((A - expected).cwiseAbs().maxCoeff(), rel * scale) << A;
}

// Three equal masses m on a free chain of springs k along one axis: omega^2 = k/m with shape
// (1, 0, -1) and 3 k/m with shape (1, -2, 1), plus the rigid translation (the eigenproblem
// of K = k [[1, -1, 0], [-1, 2, -1], [0, -1, 1]], M = m I, solved by hand).
TEST(ModesFile, ShapesGetUnitModalMassAndKaaFromTheFrequencies) {
  const double m = 2.0, k = 50.0;
  spec::ModesData d = threeMasses(m);
  d.modes = {mode(hz(k / m), 2, {5, 0, -5}), mode(hz(3 * k / m), 2, {0.3, -0.6, 0.3})};
  const ModalBasis b = basisFromModesData(d, 2);
  ASSERT_EQ(b.modes(), 2);
  expectUnitModalMass(b);
  expectDiagonal(b.Kaa, Eigen::Vector2d(k / m, 3 * k / m), 1e-12);
  // Unit modal mass: 2 m c^2 = 1 for (1, 0, -1) c, 6 m c^2 = 1 for (1, -2, 1) c.
  EXPECT_NEAR(b.mass_points[0].Phi(2, 0), 1 / std::sqrt(2 * m), 1e-12);
  EXPECT_NEAR(b.mass_points[2].Phi(2, 0), -1 / std::sqrt(2 * m), 1e-12);
  EXPECT_NEAR(b.mass_points[1].Phi(2, 1), -2 / std::sqrt(6 * m), 1e-12);
  EXPECT_NEAR(b.mass_points[0].Phi.topRows(2).cwiseAbs().maxCoeff(), 0.0, 1e-15);
  EXPECT_EQ(b.mass_points.size(), 3u);
  EXPECT_EQ(b.nodes.size(), 3u);
  EXPECT_EQ(b.nodes[1].Phi, b.mass_points[1].Phi);
  EXPECT_EQ(b.mass_points[1].m, m);
  EXPECT_NEAR(b.frequencies_hz(1), hz(3 * k / m), 1e-12);
  EXPECT_EQ(b.description.find("not orthogonal"), std::string::npos) << b.description;
}

// The same chain with springs of different stiffness along x, y, z (K = K_chain (x) diag(kx,
// ky, kz)): omega^2 = {1, 3} k_c / m per axis, and 3 rigid translations.
TEST(ModesFile, MatricesGiveTheAnalyticFrequenciesOfASpringChain) {
  const double m = 2.0;
  spec::ModesData d = threeMasses(m);
  d.stiffness = dofMatrix("stiffness", chainStiffness(3, {2.0, 10.0, 50.0}));
  const ModalBasis b = basisFromModesData(d, 6);
  const VectorXd omega2 = (VectorXd(6) << 1, 3, 5, 15, 25, 75).finished();
  ASSERT_EQ(b.modes(), 6);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(b.frequencies_hz(i), hz(omega2(i)), 1e-12 * hz(75));
  expectDiagonal(b.Kaa, omega2, 1e-12);
  expectUnitModalMass(b);
  EXPECT_NE(b.description.find("3 rigid-body modes dropped"), std::string::npos) << b.description;
  // The lowest mode moves along x only, as (1, 0, -1) / sqrt(2 m), its largest component > 0.
  EXPECT_NEAR(std::abs(b.mass_points[0].Phi(0, 0)), 1 / std::sqrt(2 * m), 1e-12);
  EXPECT_NEAR(b.mass_points[1].Phi.col(0).norm(), 0.0, 1e-12);
  EXPECT_NEAR(b.mass_points[0].Phi.col(0).tail(2).norm(), 0.0, 1e-12);
}

// One model given both ways: the analytic shapes (unnormalized, out of order) and frequencies
// of the spring chain above, and its matrices with an explicit lumped mass matrix.
TEST(ModesFile, ShapesAndMatricesAgree) {
  const double m = 2.0;
  const std::vector<double> k{2.0, 10.0, 50.0};
  spec::ModesData shapes = threeMasses(m);
  for (int c = 2; c >= 0; --c) {
    shapes.modes.push_back(mode(hz(3 * k[c] / m), c, {-1, 2, -1}));
    shapes.modes.push_back(mode(hz(k[c] / m), c, {7, 0, -7}));
  }
  spec::ModesData matrices = threeMasses(m);
  matrices.stiffness = dofMatrix("stiffness", chainStiffness(3, k));
  matrices.mass_matrix = dofMatrix("mass_matrix", m * MatrixXd::Identity(9, 9));
  const ModalBasis a = basisFromModesData(shapes, 6), b = basisFromModesData(matrices, 6);
  EXPECT_LT((a.frequencies_hz - b.frequencies_hz).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((a.Kaa - b.Kaa).cwiseAbs().maxCoeff(), 1e-10);
  // Same shapes up to the sign of each mode: the cross modal mass is diagonal with entries +-1.
  MatrixXd cross = MatrixXd::Zero(6, 6);
  for (std::size_t i = 0; i < 3; ++i)
    cross += m * a.mass_points[i].Phi.transpose() * b.mass_points[i].Phi;
  EXPECT_LT((cross.cwiseAbs() - MatrixXd::Identity(6, 6)).cwiseAbs().maxCoeff(), 1e-10) << cross;
}

// Shapes that are not mass-orthogonal: the second contains half of the first. Gram-Schmidt in
// order of frequency gives back the chain's (1, -2, 1) / sqrt(6 m) and keeps the first's
// direction (shapes as in the first test).
TEST(ModesFile, NonOrthogonalShapesAreOrthonormalized) {
  const double m = 2.0, k = 50.0;
  spec::ModesData d = threeMasses(m);
  d.modes = {mode(hz(k / m), 2, {3, 0, -3}), mode(hz(3 * k / m), 2, {1.5, -2, 0.5})};
  d.modes[0].path = "modes[0]";
  d.modes[1].path = "modes[1]";
  const ModalBasis b = basisFromModesData(d, 2);
  expectUnitModalMass(b);
  expectDiagonal(b.Kaa, Eigen::Vector2d(k / m, 3 * k / m), 1e-12);
  const double c = 1 / std::sqrt(6 * m);
  EXPECT_NEAR(b.mass_points[0].Phi(2, 1), c, 1e-12);
  EXPECT_NEAR(b.mass_points[1].Phi(2, 1), -2 * c, 1e-12);
  EXPECT_NEAR(b.mass_points[2].Phi(2, 1), c, 1e-12);
  EXPECT_NEAR(b.mass_points[0].Phi(2, 0), 1 / std::sqrt(2 * m), 1e-12);
  // Coupling of the input: |w0^T M w1| / sqrt(...) = 3 / sqrt(18 * 6.5) (m cancels).
  EXPECT_NE(b.description.find("not orthogonal"), std::string::npos) << b.description;
  EXPECT_NE(b.description.find("modes[0] and modes[1]"), std::string::npos) << b.description;
  EXPECT_NE(b.description.find("0.27735"), std::string::npos) << b.description;
}

TEST(ModesFile, ModesAreSortedAndTheLowestKept) {
  spec::ModesData d = threeMasses(1.0);
  d.modes = {mode(30.0, 1, {1, -2, 1}), mode(20.0, 2, {1, -2, 1}), mode(10.0, 0, {1, 0, -1})};
  const ModalBasis b = basisFromModesData(d, 2);
  ASSERT_EQ(b.modes(), 2);
  EXPECT_EQ(b.frequencies_hz(0), 10.0);
  EXPECT_EQ(b.frequencies_hz(1), 20.0);
  EXPECT_GT(std::abs(b.mass_points[0].Phi(0, 0)), 0.1);  // the x mode first
  EXPECT_NEAR((kTwoPi * 20.0) * (kTwoPi * 20.0), b.Kaa(1, 1), 1e-9);
  EXPECT_EQ(basisFromModesData(d, 0).modes(), 0);
}

// An FE program's free-free run lists its rigid-body modes at 0 Hz or at round-off
// frequencies: below kRigidModeFrequencyRatio of the highest they are dropped.
TEST(ModesFile, RigidBodyModesOfTheFileAreDropped) {
  spec::ModesData d = threeMasses(1.0);
  d.modes = {mode(0.0, 0, {1, 1, 1}), mode(2e-5, 2, {1, 1, 1}), mode(10.0, 0, {1, 0, -1})};
  const ModalBasis b = basisFromModesData(d, 1);
  ASSERT_EQ(b.modes(), 1);
  EXPECT_EQ(b.frequencies_hz(0), 10.0);
  EXPECT_NE(b.description.find("2 rigid-body modes dropped"), std::string::npos) << b.description;
}

TEST(ModesFile, FewerModesThanAskedThrows) {
  spec::ModesData d = threeMasses(1.0);
  d.modes = {mode(10.0, 0, {1, 0, -1}), mode(20.0, 2, {1, -2, 1})};
  try {
    basisFromModesData(d, 3);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("has 2 elastic modes"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("the 3 asked for"), std::string::npos) << e.what();
  }
  // The spring chain has 6 elastic modes (3 dofs x 3 nodes - 3 rigid).
  spec::ModesData chain = threeMasses(1.0);
  chain.stiffness = dofMatrix("stiffness", chainStiffness(3, {1.0, 2.0, 3.0}));
  EXPECT_THROW(basisFromModesData(chain, 7), std::invalid_argument);
  EXPECT_THROW(basisFromModesData(chain, -1), std::invalid_argument);
}

// Adds a 3D Euler-Bernoulli frame element along x (length L) between nodes n1 and n2, dofs
// (ux, uy, uz, rx, ry, rz): bars for axial and torsion, and in each bending plane the cubic
// Hermite element EI / L^3 [[12, 6L, -12, 6L], [6L, 4L^2, -6L, 2L^2], ...] over (deflection,
// slope) at both ends (textbook, e.g. Przemieniecki, Theory of Matrix Structural Analysis,
// 1968), with slopes dv/dx = rz and dw/dx = -ry.
void addFrameElement(MatrixXd& K, int n1, int n2, double L, double EA, double EIy, double EIz,
                     double GJ) {
  const int a = 6 * n1, b = 6 * n2;
  const auto bar = [&K](int i, int j, double k) {
    K(i, i) += k;
    K(j, j) += k;
    K(i, j) -= k;
    K(j, i) -= k;
  };
  bar(a, b, EA / L);
  bar(a + 3, b + 3, GJ / L);
  // Bending over (deflection, slope) at both ends, the slope being s times the rotation dof.
  const auto bending = [&](int w, int r, double s, double EI) {
    const int dofs[4] = {a + w, a + r, b + w, b + r};
    const double sign[4] = {1, s, 1, s};
    const double kb[4][4] = {{12, 6 * L, -12, 6 * L},
                             {6 * L, 4 * L * L, -6 * L, 2 * L * L},
                             {-12, -6 * L, 12, -6 * L},
                             {6 * L, 2 * L * L, -6 * L, 4 * L * L}};
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j)
        K(dofs[i], dofs[j]) += sign[i] * sign[j] * kb[i][j] * EI / (L * L * L);
    }
  };
  bending(1, 5, 1.0, EIz);
  bending(2, 4, -1.0, EIy);
}

// Three masses m at x = -L, 0, L on a massless two-element free beam, rotary inertia Jxx only:
// the dofs ry, rz have no mass and are condensed. Closed form: each half is a cantilever from
// the midpoint loaded at its end (deflection F L^3 / 3 EI, slope F L^2 / 2 EI), so the bending
// mode (1, -2, 1) c has omega^2 = 9 EI / (m L^3) and end slopes +-9 c / (2 L); axial and torsion
// are chains with omega^2 = {1, 3} EA / (L m) and {1, 3} GJ / (L Jxx). Six rigid-body modes.
TEST(ModesFile, MasslessRotationsAreCondensed) {
  const double L = 1.0, m = 2.0, Jxx = 0.01, EA = 1000, EIy = 3, EIz = 5, GJ = 7;
  spec::ModesData d;
  for (int i = 0; i < 3; ++i) d.nodes.push_back(node((i - 1) * L, m, std::array<double, 9>{Jxx}));
  MatrixXd K = MatrixXd::Zero(18, 18);
  addFrameElement(K, 0, 1, L, EA, EIy, EIz, GJ);
  addFrameElement(K, 1, 2, L, EA, EIy, EIz, GJ);
  d.stiffness = dofMatrix("stiffness", K);
  const ModalBasis b = basisFromModesData(d, 6);
  const VectorXd omega2 = (VectorXd(6) << 9 * EIy / (m * L * L * L), 9 * EIz / (m * L * L * L),
                           EA / (L * m), GJ / (L * Jxx), 3 * EA / (L * m), 3 * GJ / (L * Jxx))
                              .finished();
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(b.frequencies_hz(i), hz(omega2(i)), 1e-10 * hz(omega2(i)));
  expectDiagonal(b.Kaa, omega2, 1e-10);
  expectUnitModalMass(b);
  EXPECT_NE(b.description.find("6 rigid-body modes dropped"), std::string::npos) << b.description;
  EXPECT_NE(b.description.find("6 without mass condensed"), std::string::npos) << b.description;
  // Mode 0: deflection along z, |c| = 1 / sqrt(6 m), ry = -dw/dx = -+9 c / (2 L) at the ends.
  const double c = b.mass_points[2].Phi(2, 0);
  EXPECT_NEAR(std::abs(c), 1 / std::sqrt(6 * m), 1e-10);
  EXPECT_NEAR(b.mass_points[1].Phi(2, 0), -2 * c, 1e-10);
  EXPECT_NEAR(b.mass_points[2].Psi(1, 0), -9 * c / (2 * L), 1e-9);
  EXPECT_NEAR(b.mass_points[0].Psi(1, 0), 9 * c / (2 * L), 1e-9);
  EXPECT_NEAR(b.mass_points[1].Psi(1, 0), 0.0, 1e-9);
  // Mode 1: deflection along y, rz = dv/dx.
  const double cy = b.mass_points[2].Phi(1, 1);
  EXPECT_NEAR(b.mass_points[2].Psi(2, 1), 9 * cy / (2 * L), 1e-9);
  // Mode 3: torsion (1, 0, -1) with unit modal mass 2 Jxx psi^2 = 1.
  EXPECT_NEAR(std::abs(b.mass_points[0].Psi(0, 3)), 1 / std::sqrt(2 * Jxx), 1e-9);
}

// A two-element bar with a consistent mass matrix, element mass me: K = k [[1,-1,0],[-1,2,-1],
// [0,-1,1]], M = me/6 [[2,1,0],[1,4,1],[0,1,2]] (per axis). Its modes (1, 0, -1) and
// (1, -1, 1) have omega^2 = 3 k / me and 12 k / me; with the lumped node masses me (1/2, 1, 1/2)
// the same shapes have 2 k / me and 4 k / me (all by hand), which the body gets.
TEST(ModesFile, ConsistentMassMatrixGivesTheFrequenciesOfTheNodeMasses) {
  const double me = 2.0;
  const std::vector<double> k{2.0, 10.0, 50.0};
  spec::ModesData d;
  for (int i = 0; i < 3; ++i) d.nodes.push_back(node(i - 1.0, i == 1 ? me : me / 2));
  MatrixXd M1 = MatrixXd::Zero(3, 3);
  M1 << 2, 1, 0, 1, 4, 1, 0, 1, 2;
  MatrixXd M = MatrixXd::Zero(9, 9);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j)
      M.block(3 * i, 3 * j, 3, 3).diagonal().setConstant(me / 6 * M1(i, j));
  }
  d.stiffness = dofMatrix("stiffness", chainStiffness(3, k));
  d.mass_matrix = dofMatrix("mass_matrix", M);
  const ModalBasis b = basisFromModesData(d, 2);
  EXPECT_NEAR(b.frequencies_hz(0), hz(2 * k[0] / me), 1e-12);
  EXPECT_NEAR(b.frequencies_hz(1), hz(4 * k[0] / me), 1e-12);
  expectDiagonal(b.Kaa, Eigen::Vector2d(2 * k[0] / me, 4 * k[0] / me), 1e-12);
  expectUnitModalMass(b);
  EXPECT_NE(b.description.find("Rayleigh-Ritz"), std::string::npos) << b.description;
  EXPECT_NE(b.description.find(std::to_string(hz(3 * k[0] / me)).substr(0, 6)), std::string::npos)
      << b.description;
  // All six elastic modes: the body's frequencies are those of the node masses on every axis.
  const ModalBasis all = basisFromModesData(d, 6);
  const VectorXd omega2 = (VectorXd(6) << 2 * k[0] / me, 4 * k[0] / me, 2 * k[1] / me,
                           4 * k[1] / me, 2 * k[2] / me, 4 * k[2] / me)
                              .finished();
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(all.frequencies_hz(i), hz(omega2(i)), 1e-12);
}

std::string thrown(const spec::ModesData& d, int modes) {
  try {
    basisFromModesData(d, modes);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

TEST(ModesFile, BadModelsThrowWithTheirPath) {
  const std::vector<double> k{1.0, 2.0, 3.0};
  spec::ModesData d = threeMasses(1.0);
  d.stiffness = dofMatrix("stiffness", -chainStiffness(3, k));
  EXPECT_NE(thrown(d, 1).find("stiffness: is not positive semidefinite"), std::string::npos)
      << thrown(d, 1);
  // Springs along x only: 7 zero-frequency modes.
  d.stiffness = dofMatrix("stiffness", chainStiffness(3, {1.0, 0.0, 0.0}));
  EXPECT_NE(thrown(d, 1).find("7 rigid-body"), std::string::npos) << thrown(d, 1);
  // A mass matrix with a negative entry on its diagonal.
  d.stiffness = dofMatrix("stiffness", chainStiffness(3, k));
  MatrixXd M = MatrixXd::Identity(9, 9);
  M(4, 4) = -1.0;
  d.mass_matrix = dofMatrix("mass_matrix", M);
  EXPECT_NE(thrown(d, 1).find("mass_matrix: is not positive definite"), std::string::npos)
      << thrown(d, 1);
  // Rotations without mass and without stiffness of their own (springs on every dof, none
  // coupling rotations to translations): cannot be condensed.
  spec::ModesData loose = threeMasses(1.0);
  loose.stiffness = dofMatrix("stiffness", chainStiffness(3, {1, 2, 3, 4, 5, 6}));
  EXPECT_NE(thrown(loose, 1).find("not restrained"), std::string::npos) << thrown(loose, 1);
  // A mode moving only a node without mass, and a mode repeating a lower one.
  spec::ModesData shapes = threeMasses(1.0);
  shapes.nodes[1].mass = 0.0;
  shapes.modes = {mode(10.0, 0, {1, 0, -1}), mode(20.0, 2, {0, 1, 0}), mode(30.0, 0, {2, 0, -2})};
  shapes.modes[1].path = "modes[1]";
  shapes.modes[2].path = "modes[2]";
  EXPECT_NE(thrown(shapes, 2).find("modes[1]: has no modal mass"), std::string::npos)
      << thrown(shapes, 2);
  shapes.modes.erase(shapes.modes.begin() + 1);
  EXPECT_NE(thrown(shapes, 2).find("modes[2]: is (nearly) a combination"), std::string::npos)
      << thrown(shapes, 2);
}

// The beam of length 2 of the chain tests: s in [0, 1] maps to x = 2 (s - 1/2).
Vector3d beamPoint(double s, double) { return {2.0 * (s - 0.5), 0.0, 0.0}; }

TEST(ModesFile, AtIsTheNearestNode) {
  spec::ModesData d = threeMasses(1.0);
  d.modes = {mode(10.0, 2, {1, 0, -1}), mode(20.0, 2, {1, -2, 1})};
  const ModalBasis b = basisFromModesData(d, 2, beamPoint);
  for (int i = 0; i < 3; ++i) {
    const ModalPoint p = b.at(0.5 * i, 0.0);
    EXPECT_EQ(p.u0, b.nodes[i].u0);
    EXPECT_EQ(p.Phi, b.nodes[i].Phi);
    EXPECT_EQ(p.Psi, b.nodes[i].Psi);
  }
  // 2e-7 m from the end node: within 1e-5 of the body's size (2 m).
  EXPECT_EQ(b.at(1.0 - 1e-7, 0.0).u0, b.nodes[2].u0);
  EXPECT_EQ(b.at(1.0 + 1e-7, 0.0).u0, b.nodes[2].u0);
  // v is not used on a beam (the modal body passes -1).
  EXPECT_EQ(b.at(0.5, -1.0).u0, b.nodes[1].u0);
}

TEST(ModesFile, AtThrowsFarFromEveryNode) {
  spec::ModesData d = threeMasses(1.0);
  d.modes = {mode(10.0, 2, {1, 0, -1})};
  const ModalBasis b = basisFromModesData(d, 1, beamPoint);
  try {
    b.at(0.3, 0.0);  // x = -0.4: 0.4 m from the middle node, 0.6 m from the first
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("the nearest, nodes[1]"), std::string::npos) << what;
    EXPECT_NE(what.find("is 0.4 m away"), std::string::npos) << what;
    EXPECT_NE(what.find("tolerance 2e-05 m"), std::string::npos) << what;
  }
  EXPECT_THROW(b.at(1.5, 0.0), std::invalid_argument);  // 1 m beyond the end node
  // Without a materialPoint the basis has no material coordinates.
  EXPECT_THROW(basisFromModesData(d, 1).at(0.5, 0.0), std::logic_error);
}

// A 0.4 m x 0.2 m plate with a node at each corner: (u, v) = (1, 0) is the corner (0.2, -0.1).
TEST(ModesFile, AtOnAPlate) {
  spec::ModesData d;
  for (int j = 0; j < 2; ++j) {
    for (int i = 0; i < 2; ++i)
      d.nodes.push_back(node(0.4 * i - 0.2, 1.0, std::nullopt, 0.2 * j - 0.1));
  }
  spec::ModeShapeData twist;
  twist.frequency_hz = 5.0;
  twist.shape = {{0, 0, 1}, {0, 0, -1}, {0, 0, -1}, {0, 0, 1}};
  d.modes = {twist};
  const auto plate = [](double u, double v) {
    return Vector3d(0.4 * (u - 0.5), 0.2 * (v - 0.5), 0.0);
  };
  const ModalBasis b = basisFromModesData(d, 1, plate);
  EXPECT_EQ(b.at(1.0, 0.0).u0, Vector3d(0.2, -0.1, 0.0));
  EXPECT_NEAR(b.at(1.0, 0.0).Phi(2, 0), -0.5, 1e-15);  // unit modal mass: 4 c^2 = 1
  EXPECT_THROW(b.at(0.5, 0.5), std::invalid_argument);
}

// A solid mesh (no rotational dofs: the truss of support/truss_beam.h, 1.2 m long) with one
// mode w = x^2 along z, its sections turning by theta_y = -w' = -2 x (u_x = theta_y z): the
// rotation at a point is its section's least-squares rigid rotation, here exact.
TEST(ModesFile, SolidMeshRotationIsTheSectionRotation) {
  test::TrussBeam t;
  spec::ModesData d = test::trussBeam(t);
  d.solid_stiffness.reset();
  d.solid_mass.reset();
  spec::ModeShapeData mode;
  mode.path = "mode 1";
  mode.frequency_hz = 10;
  for (const auto& n : d.nodes) {
    const double x = n.position[0], z = n.position[2];
    mode.shape.push_back({-2 * x * z, 0, x * x, 0, 0, 0});
    mode.has_rotations.push_back(false);
  }
  d.modes.push_back(mode);
  const double L = t.length;
  const auto point = [L](double s, double) { return Vector3d((s - 0.5) * L, 0, 0); };
  const ModalBasis b = basisFromModesData(d, 1, point);
  for (double s : {0.0, 0.5, 1.0}) {
    const ModalPoint p = b.at(s, -1);
    const double x = (s - 0.5) * L, scale = b.at(1.0, -1).Phi(2, 0) / (L * L / 4);
    EXPECT_NEAR(p.Psi(1, 0), -2 * x * scale, 1e-12) << s;
    EXPECT_NEAR(p.Psi(0, 0), 0.0, 1e-12) << s;
    EXPECT_NEAR(p.Psi(2, 0), 0.0, 1e-12) << s;
  }
  // The nodes themselves keep no rotation (display and inertia: translations only).
  EXPECT_EQ(b.nodes.back().Psi.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_NE(b.description.find("least-squares rigid rotation"), std::string::npos);
}

TEST(ModesFile, SolidMeshSectionOnALineThrows) {
  // Only the axis nodes of a section: its rotation about the axis is not defined.
  test::TrussBeam t;
  spec::ModesData d = test::trussBeam(t);
  spec::ModeShapeData mode;
  mode.path = "mode 1";
  mode.frequency_hz = 10;
  for (std::size_t i = 0; i < d.nodes.size(); ++i) {
    mode.shape.push_back({0, 0, d.nodes[i].position[0], 0, 0, 0});
    mode.has_rotations.push_back(false);
  }
  d.modes.push_back(mode);
  // Move the corners of the last section off it: it keeps its axis node alone.
  for (int c = 1; c <= 4; ++c) d.nodes[test::trussNode(t.bays, c)].position[0] -= 0.01;
  const double L = t.length;
  const ModalBasis b =
      basisFromModesData(d, 1, [L](double s, double) { return Vector3d((s - 0.5) * L, 0, 0); });
  EXPECT_THROW(b.at(1.0, -1), std::invalid_argument);
  EXPECT_NO_THROW(b.at(0.0, -1));
}

TEST(ModesFile, CraigBamptonOfASolidMesh) {
  test::TrussBeam t;
  const spec::ModesData d = test::trussBeam(t);
  const double L = t.length;
  const auto point = [L](double s, double) { return Vector3d((s - 0.5) * L, 0, 0); };
  ModesFileOptions o;
  o.mode_set = "craig-bampton";
  o.interface_s = {0.0, 1.0, 1.0};  // the last station twice: merged, rotations if either
  o.interface_rotations = {false, false, true};
  const ModalBasis b = basisFromModesData(d, 4, point, o);
  // 4 fixed-interface + 3 + 6 constraint modes - 6 rigid.
  ASSERT_EQ(b.modes(), 7);
  // Unit modal mass for the node masses (1 kg each), Kaa diagonal and = (2 pi f)^2.
  MatrixXd G = MatrixXd::Zero(7, 7);
  for (const auto& p : b.mass_points) G += p.m * p.Phi.transpose() * p.Phi;
  EXPECT_LT((G - MatrixXd::Identity(7, 7)).cwiseAbs().maxCoeff(), 1e-8);
  for (int k = 0; k < 7; ++k)
    EXPECT_NEAR(b.Kaa(k, k), std::pow(kTwoPi * b.frequencies_hz(k), 2), 1e-8 * b.Kaa(k, k));
  EXPECT_NE(b.description.find("Craig-Bampton modes of truss.sti"), std::string::npos)
      << b.description;
  // Without the matrices: an error, not the free modes silently.
  spec::ModesData no_matrices = d;
  no_matrices.solid_stiffness.reset();
  no_matrices.modes.push_back({"mode 1", 10, std::vector<std::array<double, 6>>(d.nodes.size(), {0, 0, 1, 0, 0, 0}),
                               std::vector<bool>(d.nodes.size(), false)});
  EXPECT_THROW(basisFromModesData(no_matrices, 1, point, o), std::invalid_argument);
}

}  // namespace
}  // namespace flexmbd
