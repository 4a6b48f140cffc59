// Beam modes for modal bodies: free-free frequencies against Euler-Bernoulli, axial and torsion
// theory; mass normalization and mean-axis conditions from the mass points; the shape field
// at(s); Craig-Bampton bounds and static deflections; dense against sparse (Lanczos) solves.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/SparseCholesky>

#include "bodies/modal/beam_modes.h"
#include "bodies/modal/eigen_modes.h"

namespace flexmbd {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using SpMat = Eigen::SparseMatrix<double>;

const double kPi = 3.14159265358979323846;
// Steel bar, 20 mm (along y) x 10 mm (along z): the two bending planes differ by a factor 2
// in frequency. Torsion constant of the 2:1 rectangle 0.229 b h^3 (Timoshenko & Goodier,
// torsion of rectangular bars; only an input here).
const double kE = 2.1e11, kG = 8.1e10, kRho = 7800, kB = 0.02, kH = 0.01;

BeamModalInput steelBar(double L, int elements, int modes) {
  BeamModalInput in;
  in.length = L;
  in.rhoA = kRho * kB * kH;
  in.rhoIy = kRho * kB * kH * kH * kH / 12;
  in.rhoIz = kRho * kH * kB * kB * kB / 12;
  in.EA = kE * kB * kH;
  in.EIy = kE * kB * kH * kH * kH / 12;
  in.EIz = kE * kH * kB * kB * kB / 12;
  in.GJ = kG * 0.229 * kB * kH * kH * kH;
  in.fe_elements = elements;
  in.modes = modes;
  return in;
}

// A shaft stiff in bending, so that its lowest modes are axial and torsional.
BeamModalInput stiffShaft(int elements, int modes) {
  BeamModalInput in;
  in.length = 1.0;
  in.rhoA = 2.0, in.rhoIy = 0.01, in.rhoIz = 0.02;
  in.EA = 100.0, in.GJ = 3.0, in.EIy = 1e4, in.EIz = 2e4;
  in.fe_elements = elements;
  in.modes = modes;
  return in;
}

// Which motion a mode is, by where its modal mass sits.
enum class Family { Axial, Torsion, BendingXY, BendingXZ };

Family family(const ModalBasis& b, int k) {
  double share[4] = {0, 0, 0, 0};
  for (const MassPoint& p : b.mass_points) {
    const Eigen::Vector3d u = p.Phi.col(k), t = p.Psi.col(k);
    share[0] += p.m * u.x() * u.x();
    share[1] += p.J(0, 0) * t.x() * t.x();
    share[2] += p.m * u.y() * u.y() + p.J(2, 2) * t.z() * t.z();
    share[3] += p.m * u.z() * u.z() + p.J(1, 1) * t.y() * t.y();
  }
  return static_cast<Family>(std::max_element(share, share + 4) - share);
}

// Frequencies (rad/s) of one family, ascending.
std::vector<double> omegas(const ModalBasis& b, Family f) {
  std::vector<double> w;
  for (int k = 0; k < b.modes(); ++k)
    if (family(b, k) == f) w.push_back(2 * kPi * b.frequencies_hz[k]);
  return w;
}

// Euler-Bernoulli free-free bending: beta_n L = 4.730041, 7.853205, 10.995608 (roots of
// cos(bL) cosh(bL) = 1; Blevins, "Formulas for natural frequency and mode shape", Table 8-1),
// omega = (beta L)^2 sqrt(EI / (rhoA L^4)).
double eulerBernoulliFreeFree(int n, double EI, double rhoA, double L) {
  const double bL[3] = {4.730041, 7.853205, 10.995608};
  return bL[n] * bL[n] * std::sqrt(EI / (rhoA * std::pow(L, 4)));
}

// The mode matrix on the FE dofs, from the nodes.
MatrixXd feShapes(const ModalBasis& b) {
  MatrixXd V(6 * b.nodes.size(), b.modes());
  for (size_t k = 0; k < b.nodes.size(); ++k) {
    V.middleRows(6 * k, 3) = b.nodes[k].Phi;
    V.middleRows(6 * k + 3, 3) = b.nodes[k].Psi;
  }
  return V;
}

MatrixXd modalMass(const ModalBasis& b) {
  MatrixXd m = MatrixXd::Zero(b.modes(), b.modes());
  for (const MassPoint& p : b.mass_points)
    m += p.m * p.Phi.transpose() * p.Phi + p.Psi.transpose() * p.J * p.Psi;
  return m;
}

// Mean-axis residuals: |sum m Phi| and |sum m u0 x Phi + J Psi| (per unit modal mass).
void meanAxisResiduals(const ModalBasis& b, double& linear, double& angular) {
  MatrixXd l = MatrixXd::Zero(3, b.modes()), a = MatrixXd::Zero(3, b.modes());
  for (const MassPoint& p : b.mass_points) {
    l += p.m * p.Phi;
    for (int k = 0; k < b.modes(); ++k)
      a.col(k) += p.m * p.u0.cross(Eigen::Vector3d(p.Phi.col(k))) + p.J * p.Psi.col(k);
  }
  linear = l.cwiseAbs().maxCoeff();
  angular = a.cwiseAbs().maxCoeff();
}

double relError(double value, double reference) { return std::abs(value / reference - 1); }

TEST(BeamModes, FreeFreeBendingMatchesEulerBernoulli) {
  // 40 elements, L = 4 m: Hermite FE error ~1e-6; the rotary inertia the Euler-Bernoulli
  // values leave out lowers them by up to ~1e-4 (Rayleigh beam, (r beta)^2 / 2).
  const BeamModalInput in = steelBar(4.0, 40, 14);
  const ModalBasis b = beamModes(in);
  const std::vector<double> wy = omegas(b, Family::BendingXY), wz = omegas(b, Family::BendingXZ);
  ASSERT_GE(wy.size(), 3u);
  ASSERT_GE(wz.size(), 3u);
  for (int n = 0; n < 3; ++n) {
    EXPECT_LT(relError(wy[n], eulerBernoulliFreeFree(n, in.EIz, in.rhoA, in.length)), 1e-3) << n;
    EXPECT_LT(relError(wz[n], eulerBernoulliFreeFree(n, in.EIy, in.rhoA, in.length)), 1e-3) << n;
  }
  // The planes differ: sqrt(EIz / EIy) = 2.
  EXPECT_NEAR(wy[0] / wz[0], 2.0, 2e-3);
}

TEST(BeamModes, FreeFreeAxialAndTorsionMatchTheory) {
  // Free-free rods (classical rod theory, e.g. Blevins ch. 8): omega_n = n pi / L sqrt(EA /
  // rhoA) and n pi / L sqrt(GJ / (rhoIy + rhoIz)). Linear consistent-mass elements overestimate
  // by (n pi h / L)^2 / 24 (h = L / 80): 5.8e-4 at n = 3, as measured.
  const BeamModalInput in = stiffShaft(80, 8);
  const ModalBasis b = beamModes(in);
  const std::vector<double> wa = omegas(b, Family::Axial), wt = omegas(b, Family::Torsion);
  ASSERT_GE(wa.size(), 3u);
  ASSERT_GE(wt.size(), 3u);
  for (int n = 1; n <= 3; ++n) {
    const double axial = n * kPi / in.length * std::sqrt(in.EA / in.rhoA);
    const double torsion = n * kPi / in.length * std::sqrt(in.GJ / (in.rhoIy + in.rhoIz));
    EXPECT_LT(relError(wa[n - 1], axial), 1e-3) << n;
    EXPECT_LT(relError(wt[n - 1], torsion), 1e-3) << n;
    EXPECT_GT(wa[n - 1], axial);  // consistent-mass FE: upper bound
  }
}

TEST(BeamModes, FrequencyErrorDecreasesWithMeshRefinement) {
  // Third bending mode (x-z plane) against Euler-Bernoulli with negligible rotary inertia
  // (rhoI scaled down), and the first axial mode of the shaft: errors shrink like h^4 and h^2
  // (measured bending: 2.1e-3, 1.5e-4, 9.6e-6 at 8, 16, 32 elements).
  double previous_bending = 1, previous_axial = 1;
  for (int ne : {8, 16, 32}) {
    BeamModalInput in = steelBar(4.0, ne, 14);
    in.rhoIy *= 1e-6, in.rhoIz *= 1e-6;
    const double bending =
        relError(omegas(beamModes(in), Family::BendingXZ)[2],
                 eulerBernoulliFreeFree(2, in.EIy, in.rhoA, in.length));
    const BeamModalInput shaft = stiffShaft(ne, 2);
    const double axial = relError(omegas(beamModes(shaft), Family::Axial)[0],
                                  kPi / shaft.length * std::sqrt(shaft.EA / shaft.rhoA));
    EXPECT_LT(bending, previous_bending / 8) << ne;
    EXPECT_LT(axial, previous_axial / 3) << ne;
    previous_bending = bending, previous_axial = axial;
  }
}

TEST(BeamModes, MassPointsGiveUnitModalMassAndTheTotalMass) {
  const BeamModalInput in = steelBar(2.0, 20, 8);
  const ModalBasis b = beamModes(in);
  ASSERT_EQ(b.modes(), 8);
  EXPECT_EQ(b.mass_points.size(), 80u);
  EXPECT_EQ(b.nodes.size(), 21u);
  EXPECT_EQ(b.description,
            "free-free modes of a 20-element Euler-Bernoulli FE beam "
            "(126 dofs, dense eigensolver)");
  // Reference: identity (mass normalization), rhoA L, diag((2 pi f)^2).
  EXPECT_LT((modalMass(b) - MatrixXd::Identity(8, 8)).cwiseAbs().maxCoeff(), 1e-10);
  double mass = 0;
  for (const MassPoint& p : b.mass_points) mass += p.m;
  EXPECT_NEAR(mass, in.rhoA * in.length, 1e-12 * mass);
  const VectorXd w = 2 * kPi * b.frequencies_hz;
  EXPECT_LT((b.Kaa - MatrixXd(w.cwiseAbs2().asDiagonal())).norm(), 1e-10 * b.Kaa.norm());
  // The same from the assembled FE matrices.
  const BeamFeModel fe = beamFeModel(in);
  const MatrixXd V = feShapes(b);
  EXPECT_LT((V.transpose() * (fe.M * V) - MatrixXd::Identity(8, 8)).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((V.transpose() * (fe.K * V) - b.Kaa).norm(), 1e-9 * b.Kaa.norm());
}

TEST(BeamModes, FreeModesSatisfyTheMeanAxisConditions) {
  // Reference: zero (elastic modes M-orthogonal to rigid translation and rotation).
  for (int ne : {20, 150}) {
    const ModalBasis b = beamModes(steelBar(2.0, ne, 8));
    double linear, angular;
    meanAxisResiduals(b, linear, angular);
    EXPECT_LT(linear, 1e-10) << ne;
    EXPECT_LT(angular, 1e-10) << ne;
  }
}

TEST(BeamModes, ShapeFieldReproducesNodesIsContinuousAndRotationsAreSlopes) {
  const BeamModalInput in = steelBar(2.0, 10, 6);
  const ModalBasis b = beamModes(in);
  // At a node: the node itself (reference: ModalBasis::nodes).
  for (int k : {0, 3, 10}) {
    const ModalPoint p = b.at(0.1 * k, 0);
    EXPECT_LT((p.Phi - b.nodes[k].Phi).norm(), 1e-12) << k;
    EXPECT_LT((p.Psi - b.nodes[k].Psi).norm(), 1e-12) << k;
    EXPECT_NEAR(p.u0.x(), (0.1 * k - 0.5) * in.length, 1e-12);
  }
  // Continuous across the element boundary at s = 0.3.
  const ModalPoint l = b.at(0.3 - 1e-9, 0), r = b.at(0.3 + 1e-9, 0);
  EXPECT_LT((l.Phi - r.Phi).norm(), 1e-6);
  EXPECT_LT((l.Psi - r.Psi).norm(), 1e-6);
  // Inside an element: theta_z = dv/dx, theta_y = -dw/dx (central differences, step 1e-5 L).
  const double s = 0.437, ds = 1e-5, dx = ds * in.length;
  const ModalPoint p = b.at(s, 0), a = b.at(s + ds, 0), c = b.at(s - ds, 0);
  const VectorXd dv = (a.Phi.row(1) - c.Phi.row(1)).transpose() / (2 * dx);
  const VectorXd dw = (a.Phi.row(2) - c.Phi.row(2)).transpose() / (2 * dx);
  EXPECT_LT((VectorXd(p.Psi.row(2).transpose()) - dv).norm(), 1e-6 * dv.norm());
  EXPECT_LT((VectorXd(p.Psi.row(1).transpose()) + dw).norm(), 1e-6 * dw.norm());
  // Outside [0, 1] (beyond the 1e-12 slack) throws; the slack itself does not.
  EXPECT_NO_THROW(b.at(1 + 1e-13, 0));
  EXPECT_THROW(b.at(-1e-6, 0), std::invalid_argument);
  EXPECT_THROW(b.at(1.001, 0), std::invalid_argument);
}

TEST(BeamModes, InterfaceStationsBecomeNodes) {
  BeamModalInput in = steelBar(2.0, 10, 4);
  // 0.25 is inserted; 0.3 + 1e-11 merges with the node at 0.3 (closer than 1e-9 L).
  in.interface_s = {0.25, 0.3 + 1e-11, 1.0};
  const BeamFeModel fe = beamFeModel(in);
  ASSERT_EQ(fe.s.size(), 12u);
  EXPECT_EQ(fe.interface_nodes, (std::vector<int>{3, 4, 11}));
  EXPECT_DOUBLE_EQ(fe.s[3], 0.25);
  EXPECT_NEAR(fe.x[4], (0.3 - 0.5) * 2.0, 1e-12);
  // The free set on this mesh still has unit modal mass from its 11 elements' points.
  const ModalBasis b = beamModes(in);
  EXPECT_EQ(b.mass_points.size(), 44u);
  EXPECT_LT((modalMass(b) - MatrixXd::Identity(4, 4)).cwiseAbs().maxCoeff(), 1e-10);
}

// The 6 rigid-body modes on the FE dofs (translations; rotations about the body axes).
MatrixXd rigidModes(const BeamFeModel& fe) {
  MatrixXd R = MatrixXd::Zero(6 * fe.x.size(), 6);
  for (size_t k = 0; k < fe.x.size(); ++k) {
    R.middleRows(6 * k, 6).setIdentity();
    R(6 * k + 2, 4) = -fe.x[k];
    R(6 * k + 1, 5) = fe.x[k];
  }
  return R;
}

// Static deflection at dof `probe` under load f with the `fixed` dofs held: the FE solution
// (V empty) or the one a modal body with modes V finds (Galerkin in span(rigid, V)).
double staticDeflection(const BeamFeModel& fe, const MatrixXd& V, const std::vector<int>& fixed,
                        const VectorXd& f, int probe) {
  const int n = static_cast<int>(fe.K.rows());
  MatrixXd B(n, 6 + V.cols());
  B << rigidModes(fe), V;
  if (V.cols() == 0) B = MatrixXd::Identity(n, n);
  const int r = static_cast<int>(B.cols()), c = static_cast<int>(fixed.size());
  MatrixXd A = MatrixXd::Zero(r + c, r + c);
  VectorXd rhs = VectorXd::Zero(r + c);
  A.topLeftCorner(r, r) = B.transpose() * (fe.K * B);
  rhs.head(r) = B.transpose() * f;
  for (int i = 0; i < c; ++i) {
    A.block(r + i, 0, 1, r) = B.row(fixed[i]);
    A.block(0, r + i, r, 1) = B.row(fixed[i]).transpose();
  }
  const VectorXd a = A.partialPivLu().solve(rhs).head(r);
  return B.row(probe).dot(a);
}

TEST(BeamModes, CraigBamptonFrequenciesBoundTheFreeOnesFromAboveAndConverge) {
  // Reference: free-free frequencies of the same FE mesh. The CB basis spans a subspace of the
  // FE space, so its Rayleigh-Ritz frequencies are upper bounds; they converge as modes grow.
  // As many free modes as the largest CB set keeps (16 + 6): every CB frequency has its bound.
  BeamModalInput in = steelBar(2.0, 40, 16 + 6);
  const ModalBasis free = beamModes(in);
  in.mode_set = "craig-bampton";
  in.interface_s = {0.0, 1.0};
  double previous = 1;
  for (int m : {4, 8, 16}) {
    in.modes = m;
    const ModalBasis cb = beamModes(in);
    // The whole orthonormalized set is kept: m fixed-interface + 12 constraint modes - 6 rigid.
    const int kept = m + 6;
    ASSERT_EQ(cb.modes(), kept);
    ASSERT_LE(kept, free.modes());
    double error = 0;
    for (int k = 0; k < kept; ++k) {
      EXPECT_GE(cb.frequencies_hz[k], free.frequencies_hz[k] * (1 - 1e-10)) << m << " " << k;
      if (k < 4) error = std::max(error, relError(cb.frequencies_hz[k], free.frequencies_hz[k]));
    }
    EXPECT_LT(error, previous) << m;
    previous = error;
    // No rigid-body mode left: mean-axis conditions, unit modal mass, a positive spectrum.
    double linear, angular;
    meanAxisResiduals(cb, linear, angular);
    EXPECT_LT(linear, 1e-10);
    EXPECT_LT(angular, 1e-10);
    EXPECT_LT((modalMass(cb) - MatrixXd::Identity(kept, kept)).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_GT(cb.frequencies_hz[0], 0.99 * free.frequencies_hz[0]);
  }
  // Measured, worst of the first 4: 4.4e-3 (4 modes), 1.3e-3 (8), 1.9e-4 (16), 1.5e-5 (32).
  EXPECT_LT(previous, 3e-4);
  EXPECT_NE(beamModes(in).description.find("Craig-Bampton modes (interface at s = 0, 1: 16 "
                                            "fixed-interface + 12 constraint modes"),
            std::string::npos);
}

TEST(BeamModes, CraigBamptonModesReproduceStaticDeflections) {
  // Reference: the FE static solution; the modal body's is the Galerkin solution in
  // span(rigid, modes). L = 2 m, 40 elements, 4 modes, load along z.
  BeamModalInput in = steelBar(2.0, 40, 4);
  const BeamFeModel fe = beamFeModel(in);
  const int n = static_cast<int>(fe.K.rows()), tip = 6 * 40 + 2, mid = 6 * 20 + 2;
  auto deflectionError = [&](const std::string& set, const std::vector<double>& s,
                             const std::vector<int>& fixed, int load) {
    in.mode_set = set;
    in.interface_s = s;
    VectorXd f = VectorXd::Zero(n);
    f[load] = 1.0;
    const double exact = staticDeflection(fe, MatrixXd(n, 0), fixed, f, load);
    return relError(staticDeflection(fe, feShapes(beamModes(in)), fixed, f, load), exact);
  };
  // Clamped at the interface s = 0, tip load: the CB modes (cantilever modes) get the tip
  // deflection to 0.46 %; free-free modes, with no curvature at the free ends, miss it by 27 %.
  const std::vector<int> clamp = {0, 1, 2, 3, 4, 5};
  const double cb = deflectionError("craig-bampton", {0.0}, clamp, tip);
  const double free = deflectionError("free", {}, clamp, tip);
  EXPECT_LT(cb, 1e-2);
  EXPECT_GT(free, 0.2);
  // Pinned at s = 0 and s = 1: the whole orthonormalized CB set (4 + 12 - 6 modes) holds the
  // static response to loads at its interface points exactly (end moments, measured 1e-11),
  // where the free set of as many modes misses it (measured 17 % with 4 modes). A midspan load
  // (not at an interface point) is close for both.
  const std::vector<int> pins = {0, 1, 2, 3, 6 * 40 + 1, 6 * 40 + 2};
  const int end_moment = 6 * 40 + 4;
  const double cb2 = deflectionError("craig-bampton", {0.0, 1.0}, pins, end_moment);
  const double free2 = deflectionError("free", {}, pins, end_moment);
  EXPECT_LT(cb2, 1e-8);
  EXPECT_GT(free2, 0.05);
  EXPECT_LT(deflectionError("craig-bampton", {0.0, 1.0}, pins, mid), 1e-2);
}

TEST(BeamModes, TranslationOnlyInterfacePointsKeepThreeConstraintModesEach) {
  // Reference: the FE static solution (Galerkin in span(rigid, modes), as above) and the
  // free-free frequencies of the same mesh (Rayleigh-Ritz upper bounds). Pins at s = 0, 1
  // and a load point at s = 0.5 whose orientation is not used: 3 translational constraint
  // modes each, and one rotation (the spin about the axis through the 3 points, which
  // translations cannot hold) so that the rigid modes can be dropped: 4 + 9 + 1 - 6 = 8.
  BeamModalInput in = steelBar(2.0, 40, 4 + 6);
  const ModalBasis free = beamModes(in);
  in.modes = 4;
  in.mode_set = "craig-bampton";
  in.interface_s = {0.0, 0.5, 1.0};
  in.interface_rotations = {false, false, false};
  const ModalBasis cb = beamModes(in);
  ASSERT_EQ(cb.modes(), 8);
  EXPECT_NE(cb.description.find("4 fixed-interface + 10 constraint modes"), std::string::npos)
      << cb.description;
  double linear, angular;
  meanAxisResiduals(cb, linear, angular);
  EXPECT_LT(linear, 1e-10);
  EXPECT_LT(angular, 1e-10);
  EXPECT_LT((modalMass(cb) - MatrixXd::Identity(8, 8)).cwiseAbs().maxCoeff(), 1e-10);
  for (int k = 0; k < cb.modes(); ++k)
    EXPECT_GE(cb.frequencies_hz[k], free.frequencies_hz[k] * (1 - 1e-10)) << k;
  // Forces at the interface points are held exactly (the load's static response).
  const BeamFeModel fe = beamFeModel(in);
  const int n = static_cast<int>(fe.K.rows()), mid = 6 * 20 + 2;
  const std::vector<int> pins = {0, 1, 2, 3, 6 * 40 + 1, 6 * 40 + 2};
  VectorXd f = VectorXd::Zero(n);
  f[mid] = 1.0;
  const double exact = staticDeflection(fe, MatrixXd(n, 0), pins, f, mid);
  EXPECT_LT(relError(staticDeflection(fe, feShapes(cb), pins, f, mid), exact), 1e-8);
  // A station that needs its rotations (or no flags at all) keeps 6: 4 + 3 + 3 + 6 - 6.
  in.interface_rotations = {false, true, false};
  EXPECT_EQ(beamModes(in).modes(), 10);
  in.interface_rotations.clear();
  EXPECT_EQ(beamModes(in).modes(), 16);
  // Two stations at one node: the node needs rotations if either does.
  in.interface_s = {0.0, 0.5, 0.5, 1.0};
  in.interface_rotations = {false, false, true, false};
  EXPECT_EQ(beamModes(in).modes(), 10);
  in.interface_rotations = {false, true};
  EXPECT_THROW(beamModes(in), std::invalid_argument);
}

TEST(BeamModes, CraigBamptonWithoutInterfaceIsTheFreeSet) {
  // Reference: the free set of the same input.
  BeamModalInput in = steelBar(2.0, 20, 4);
  const ModalBasis free = beamModes(in);
  in.mode_set = "craig-bampton";
  const ModalBasis cb = beamModes(in);
  EXPECT_LT((cb.frequencies_hz - free.frequencies_hz).norm(), 1e-12 * free.frequencies_hz.norm());
  EXPECT_NE(cb.description.find("without interface stations: free-free set used"),
            std::string::npos);
}

TEST(BeamModes, SquareSectionGivesUnmixedDegeneratePairs) {
  // Equal bending stiffness in both planes: exactly repeated eigenvalues. The canonical basis
  // keeps each mode in one plane (reference: the pure-plane shape, the other plane's share 0).
  BeamModalInput in = steelBar(1.0, 30, 6);
  in.EIy = in.EIz, in.rhoIy = in.rhoIz;
  const ModalBasis b = beamModes(in);
  for (int k = 0; k + 1 < 6; k += 2) {
    EXPECT_NEAR(b.frequencies_hz[k], b.frequencies_hz[k + 1], 1e-8 * b.frequencies_hz[k]);
    EXPECT_NE(family(b, k), family(b, k + 1));
    for (int j : {k, k + 1}) {
      double y = 0, z = 0;
      for (const ModalPoint& p : b.nodes) y += p.Phi.col(j).y() * p.Phi.col(j).y();
      for (const ModalPoint& p : b.nodes) z += p.Phi.col(j).z() * p.Phi.col(j).z();
      EXPECT_LT(std::min(y, z), 1e-16 * std::max(y, z)) << j;
    }
  }
}

TEST(BeamModes, SparseLanczosMatchesTheDenseSolver) {
  // 120 elements (726 dofs), solved both ways: eigenvalues to 1e-8 relative (measured 6e-10
  // at most), the same (canonical) vectors (measured 1e-9).
  const BeamFeModel fe = beamFeModel(steelBar(2.0, 120, 8));
  EigenSolveOptions o;
  o.shift = -1e-3 * std::pow(2 * kPi * 13.33, 2);  // first elastic: 13.33 Hz
  o.method = EigenSolveOptions::Method::Dense;
  const EigenModes dense = lowestModes(fe.K, fe.M, 14, o);
  o.method = EigenSolveOptions::Method::Sparse;
  const EigenModes sparse = lowestModes(fe.K, fe.M, 14, o);
  EXPECT_FALSE(dense.sparse);
  EXPECT_TRUE(sparse.sparse);
  for (int k = 6; k < 14; ++k) {
    EXPECT_LT(relError(sparse.values[k], dense.values[k]), 1e-8) << k;
    EXPECT_LT((sparse.vectors.col(k) - dense.vectors.col(k)).norm(),
              1e-6 * dense.vectors.col(k).norm())
        << k;
  }
}

TEST(BeamModes, LargeModelGoesThroughLanczos) {
  // 2000 elements (12006 dofs): the sparse path. Reference: the dense 99-element model (600
  // dofs, the largest that Auto solves densely), converged to ~2e-8 (60 and 99 elements
  // differ by that); measured difference 3.4e-7 at most (round-off of K on a 1 mm mesh of a
  // 20 mm section).
  const ModalBasis big = beamModes(steelBar(2.0, 2000, 6));
  const ModalBasis ref = beamModes(steelBar(2.0, 99, 6));
  EXPECT_NE(big.description.find("12006 dofs, sparse shift-invert Lanczos"), std::string::npos);
  EXPECT_NE(ref.description.find("600 dofs, dense eigensolver"), std::string::npos);
  for (int k = 0; k < 6; ++k)
    EXPECT_LT(relError(big.frequencies_hz[k], ref.frequencies_hz[k]), 2e-6) << k;
  EXPECT_LT((modalMass(big) - MatrixXd::Identity(6, 6)).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(BeamModes, SturmCheckFindsEveryCopyOfAMultipleEigenvalue) {
  // K = diag(1 + floor(i / mult)), M = I (700 dofs): eigenvalue j + 1 repeated mult times. A
  // single-vector Lanczos run misses copies (measured: 34 of them for mult = 40, count = 8);
  // the Sturm count finds them missing and deflated runs recover them.
  const int n = 700;
  for (int mult : {20, 40}) {
    for (int count : {8, 25}) {
      std::vector<Eigen::Triplet<double>> kt, mt;
      for (int i = 0; i < n; ++i) kt.emplace_back(i, i, 1.0 + i / mult), mt.emplace_back(i, i, 1.0);
      SpMat K(n, n), M(n, n);
      K.setFromTriplets(kt.begin(), kt.end());
      M.setFromTriplets(mt.begin(), mt.end());
      EigenSolveOptions o;
      o.shift = 0.5;
      o.method = EigenSolveOptions::Method::Sparse;
      const EigenModes e = lowestModes(K, M, count, o);
      for (int k = 0; k < count; ++k)
        EXPECT_NEAR(e.values[k], 1.0 + k / mult, 1e-12) << mult << " " << k;
      const MatrixXd gram = e.vectors.transpose() * e.vectors;
      EXPECT_LT((gram - MatrixXd::Identity(count, count)).norm(), 1e-10);
    }
  }
}

TEST(BeamModes, BadInputThrows) {
  auto throws = [](const BeamModalInput& in, const std::string& what) {
    try {
      beamModes(in);
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "no std::invalid_argument for " << what;
  };
  BeamModalInput in = steelBar(1.0, 1, 7);  // 12 dofs: 6 elastic modes at most
  throws(in, "modes = 7 must be in [1, 6]");
  in.modes = 0;
  throws(in, "modes = 0");
  in = steelBar(1.0, 0, 4);
  throws(in, "fe_elements");
  in = steelBar(1.0, 10, 4);
  in.interface_s = {0.5, 1.5};
  throws(in, "outside [0, 1]");
  in.interface_s = {-0.01};
  throws(in, "outside [0, 1]");
  in = steelBar(1.0, 10, 4);
  in.EA = 0;
  throws(in, "EA, EIy, EIz and GJ");
  in = steelBar(1.0, 10, 4);
  in.mode_set = "fixed";
  throws(in, "mode_set");
  in = steelBar(0.0, 10, 4);
  throws(in, "length");
  EXPECT_THROW(lowestModes(MatrixXd::Identity(3, 3), MatrixXd::Identity(3, 3), 4),
               std::invalid_argument);
}

}  // namespace
}  // namespace flexmbd
