// The plate FE model and its modes against Kirchhoff plate theory (simply supported, Navier),
// Leissa's free square plate and NAFEMS FV12, constant-strain and constant-curvature patch
// tests, the mass-point quadrature (normalization, total mass, inertia, mean axes), the shape
// functions at(u, v), and the Rayleigh-Ritz bound of Craig-Bampton modes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Eigenvalues>

#include "bodies/modal/plate_modes.h"

namespace flexmbd {
namespace {

using MatX = Eigen::MatrixXd;
using VecX = Eigen::VectorXd;
using SpMat = Eigen::SparseMatrix<double>;

double plateD(const PlateModalInput& in) {
  const double h = in.thickness;
  return in.E * h * h * h / (12 * (1 - in.nu * in.nu));
}

// First `count` frequencies (rad/s) of the FE plate with simply supported edges: only the
// bending dofs (uz, theta_x, theta_y) kept (the membrane is uncoupled in a flat plate), w = 0
// on the edges and the tangential slope w_t = 0 along them (theta_x at x = +-a/2, theta_y at
// y = +-b/2).
std::vector<double> simplySupported(const PlateModalInput& in, int count) {
  SpMat K, M;
  plateFeMatrices(in, K, M);
  std::vector<int> keep;
  for (int j = 0; j <= in.fe_nv; ++j)
    for (int i = 0; i <= in.fe_nu; ++i) {
      const bool x_edge = i == 0 || i == in.fe_nu, y_edge = j == 0 || j == in.fe_nv;
      const int o = 6 * (i + (in.fe_nu + 1) * j);
      if (!x_edge && !y_edge) keep.push_back(o + 2);
      if (!x_edge) keep.push_back(o + 3);
      if (!y_edge) keep.push_back(o + 4);
    }
  const MatX Kd(K), Md(M);
  const int n = static_cast<int>(keep.size());
  MatX Kr(n, n), Mr(n, n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) Kr(r, c) = Kd(keep[r], keep[c]), Mr(r, c) = Md(keep[r], keep[c]);
  Eigen::GeneralizedSelfAdjointEigenSolver<MatX> es(Kr, Mr, Eigen::EigenvaluesOnly);
  std::vector<double> w;
  for (int k = 0; k < count; ++k) w.push_back(std::sqrt(es.eigenvalues()(k)));
  return w;
}

// Navier (Kirchhoff theory): omega_mn = pi^2 (m^2/a^2 + n^2/b^2) sqrt(D / (rho h)), ascending.
std::vector<double> navier(const PlateModalInput& in, int count) {
  std::vector<double> w;
  for (int m = 1; m <= 6; ++m)
    for (int n = 1; n <= 6; ++n)
      w.push_back(M_PI * M_PI * (m * m / (in.a * in.a) + n * n / (in.b * in.b)) *
                  std::sqrt(plateD(in) / (in.density * in.thickness)));
  std::sort(w.begin(), w.end());
  w.resize(count);
  return w;
}

double worstRelativeError(const std::vector<double>& fe, const std::vector<double>& ref) {
  double e = 0;
  for (size_t k = 0; k < ref.size(); ++k) e = std::max(e, std::abs(fe[k] / ref[k] - 1));
  return e;
}

TEST(PlateModes, SimplySupportedPlatesMatchNavierAndConverge) {
  // Reference: Navier's solution of Kirchhoff's plate equation, omega_mn above (e.g. Leissa
  // 1969, NASA SP-160, ch. 4), first 5 modes of a square and a 1 x 0.6 plate. The ACM element
  // converges with the square of the element size (error / 4 per halving once fine; measured
  // 2.9-3.6 from 4 x 4 to 16 x 16, checked > 2.5).
  for (double b : {1.0, 0.6}) {
    PlateModalInput in;
    in.a = 1.0, in.b = b;
    double previous = 1.0, first = 1.0;
    for (int n : {4, 8, 16}) {
      in.fe_nu = in.fe_nv = n;
      const std::vector<double> fe = simplySupported(in, 5), ref = navier(in, 5);
      const double err = worstRelativeError(fe, ref);
      first = std::abs(fe[0] / ref[0] - 1);
      RecordProperty("ss_b" + std::to_string(b) + "_n" + std::to_string(n), std::to_string(err));
      EXPECT_GT(previous / err, 2.5) << "b = " << b << ", " << n << " x " << n;
      previous = err;
    }
    EXPECT_LT(previous, 0.01) << "b = " << b;
    EXPECT_LT(first, 0.003) << "b = " << b;
  }
}

// Free square plate, NAFEMS FV12 data: a = 10 m, h = 0.05 m, E = 200 GPa, nu = 0.3,
// rho = 8000 kg/m^3.
PlateModalInput fv12(int n) {
  PlateModalInput in;
  in.a = in.b = 10.0, in.thickness = 0.05, in.E = 2e11, in.nu = 0.3, in.density = 8000;
  in.fe_nu = in.fe_nv = n;
  in.modes = 5;
  return in;
}

TEST(PlateModes, FreeSquarePlateMatchesLeissaAndNafemsFv12) {
  // References: lambda = omega a^2 sqrt(rho h / D) of the free square plate, nu = 0.3:
  // 13.468, 19.596, 24.270, 34.801, 34.801 (Leissa 1969, NASA SP-160, free plate table, the
  // values also behind the NAFEMS FV12 benchmark frequencies 1.622, 2.360, 2.922, 4.190,
  // 4.190 Hz for the data of fv12()).
  const double lambda_ref[5] = {13.468, 19.596, 24.270, 34.801, 34.801};
  const double hz_ref[5] = {1.622, 2.360, 2.922, 4.190, 4.190};
  double previous = 1.0;
  for (int n : {8, 16}) {
    const PlateModalInput in = fv12(n);
    const ModalBasis mb = plateModes(in);
    ASSERT_EQ(mb.modes(), 5);
    const double scale = in.a * in.a * std::sqrt(in.density * in.thickness / plateD(in));
    double err = 0, err_hz = 0;
    for (int k = 0; k < 5; ++k) {
      err = std::max(err, std::abs(2 * M_PI * mb.frequencies_hz(k) * scale / lambda_ref[k] - 1));
      err_hz = std::max(err_hz, std::abs(mb.frequencies_hz(k) / hz_ref[k] - 1));
    }
    RecordProperty("leissa_n" + std::to_string(n), std::to_string(err));
    EXPECT_LT(err, n == 8 ? 0.03 : 0.01) << n << " x " << n;
    EXPECT_LT(err_hz, n == 8 ? 0.03 : 0.01) << n << " x " << n;
    EXPECT_LT(err, previous);
    previous = err;
  }
}

TEST(PlateModes, PatchTestsGiveMembraneAndBendingStiffness) {
  // Reference: plane-stress and Kirchhoff theory for uniform fields, which the bilinear
  // membrane and the ACM element represent exactly: uniaxial stretch ux = e x, uy = -nu e y
  // (edge force E h b e, stiffness E h b / a, energy E e^2 a b h / 2), bending w = k x^2 / 2
  // (energy D k^2 a b / 2) and twist w = t x y (energy D (1 - nu) t^2 a b).
  PlateModalInput in;
  in.a = 1.2, in.b = 0.8, in.fe_nu = 5, in.fe_nv = 3;
  SpMat K, M;
  plateFeMatrices(in, K, M);
  const int n = static_cast<int>(K.rows());
  const double e = 1e-4, k = 0.3, t = 0.2, D = plateD(in), Ehb = in.E * in.thickness * in.b;
  VecX stretch = VecX::Zero(n), bend = VecX::Zero(n), twist = VecX::Zero(n);
  for (int j = 0; j <= in.fe_nv; ++j)
    for (int i = 0; i <= in.fe_nu; ++i) {
      const int o = 6 * (i + (in.fe_nu + 1) * j);
      const double x = -in.a / 2 + i * in.a / in.fe_nu, y = -in.b / 2 + j * in.b / in.fe_nv;
      stretch(o) = e * x, stretch(o + 1) = -in.nu * e * y;
      bend(o + 2) = k * x * x / 2, bend(o + 4) = -k * x;               // theta_y = -w_x
      twist(o + 2) = t * x * y, twist(o + 3) = t * x, twist(o + 4) = -t * y;  // theta_x = w_y
    }
  // Nodal forces of the stretch: E h b e on the edge x = a/2, nothing inside.
  const VecX f = K * stretch;
  double right = 0, left = 0, inside = 0;
  for (int j = 0; j <= in.fe_nv; ++j)
    for (int i = 0; i <= in.fe_nu; ++i) {
      const int o = 6 * (i + (in.fe_nu + 1) * j);
      if (i == in.fe_nu) right += f(o);
      if (i == 0) left += f(o);
      if (i > 0 && i < in.fe_nu) inside = std::max(inside, std::abs(f(o)));
    }
  EXPECT_NEAR(right / (e * in.a), Ehb / in.a, 1e-10 * Ehb / in.a);
  EXPECT_NEAR(left, -right, 1e-10 * right);
  EXPECT_LT(inside, 1e-10 * right);
  const double area = in.a * in.b;
  EXPECT_NEAR(0.5 * stretch.dot(K * stretch), 0.5 * in.E * e * e * area * in.thickness,
              1e-10 * in.E * e * e * area * in.thickness);
  EXPECT_NEAR(0.5 * bend.dot(K * bend), 0.5 * D * k * k * area, 1e-10 * D * k * k * area);
  EXPECT_NEAR(0.5 * twist.dot(K * twist), D * (1 - in.nu) * t * t * area,
              1e-10 * D * t * t * area);
}

// A rectangular plate with unequal mesh: no repeated frequencies.
PlateModalInput rectangle() {
  PlateModalInput in;
  in.a = 1.2, in.b = 0.8, in.fe_nu = 6, in.fe_nv = 4, in.modes = 6;
  return in;
}

// The mode matrix (dofs x nm) read back from the basis' nodes.
MatX nodalModes(const ModalBasis& mb) {
  MatX X(6 * mb.nodes.size(), mb.modes());
  for (size_t n = 0; n < mb.nodes.size(); ++n) {
    X.middleRows(6 * n, 3) = mb.nodes[n].Phi;
    X.middleRows(6 * n + 3, 3) = mb.nodes[n].Psi;
  }
  return X;
}

// Sums over the mass points: modal mass, mass, inertia about the origin, and the mean-axis
// residuals sum m Phi and sum (m u0 x Phi + J Psi).
struct MassSums {
  MatX modal_mass, inertia, lin, ang;
  double mass = 0;
};

MassSums massSums(const ModalBasis& mb) {
  const int nm = mb.modes();
  MassSums s;
  s.modal_mass = MatX::Zero(nm, nm), s.inertia = MatX::Zero(3, 3);
  s.lin = MatX::Zero(3, nm), s.ang = MatX::Zero(3, nm);
  for (const MassPoint& p : mb.mass_points) {
    s.modal_mass += p.m * p.Phi.transpose() * p.Phi + p.Psi.transpose() * p.J * p.Psi;
    s.mass += p.m;
    s.inertia +=
        p.m * (p.u0.squaredNorm() * Eigen::Matrix3d::Identity() - p.u0 * p.u0.transpose()) + p.J;
    s.lin += p.m * p.Phi;
    for (int k = 0; k < nm; ++k)
      s.ang.col(k) += p.m * p.u0.cross(Eigen::Vector3d(p.Phi.col(k))) + p.J * p.Psi.col(k);
  }
  return s;
}

TEST(PlateModes, MassPointsAreTheFeMassQuadrature) {
  // References: mass normalization (identity modal mass), the plate's mass rho a b h and
  // inertia m / 12 diag(b^2 + h^2, a^2 + h^2, a^2 + b^2) (rigid cuboid), the mean-axis
  // conditions of free modes (M-orthogonal to the rigid modes), Kaa = diag(omega^2) and the FE
  // matrices themselves.
  const PlateModalInput in = rectangle();
  const ModalBasis mb = plateModes(in);
  const int nm = mb.modes();
  ASSERT_EQ(nm, in.modes);
  const MassSums sums = massSums(mb);
  EXPECT_LT((sums.modal_mass - MatX::Identity(nm, nm)).cwiseAbs().maxCoeff(), 1e-10);
  const double m_ref = in.density * in.a * in.b * in.thickness, h = in.thickness;
  EXPECT_NEAR(sums.mass, m_ref, 1e-12 * m_ref);
  const Eigen::Vector3d I_ref = m_ref / 12 *
      Eigen::Vector3d(in.b * in.b + h * h, in.a * in.a + h * h, in.a * in.a + in.b * in.b);
  EXPECT_LT((sums.inertia - MatX(I_ref.asDiagonal())).cwiseAbs().maxCoeff(), 1e-6 * I_ref.maxCoeff());
  EXPECT_LT(sums.lin.cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT(sums.ang.cwiseAbs().maxCoeff(), 1e-8);
  // The FE matrices over the nodal modes: identity and Kaa = diag(omega^2).
  SpMat K, M;
  plateFeMatrices(in, K, M);
  const MatX X = nodalModes(mb);
  EXPECT_LT((X.transpose() * (M * X) - sums.modal_mass).cwiseAbs().maxCoeff(), 1e-12);
  const MatX Kaa = X.transpose() * (K * X);
  for (int k = 0; k < nm; ++k) {
    const double w = 2 * M_PI * mb.frequencies_hz(k);
    EXPECT_NEAR(mb.Kaa(k, k), w * w, 1e-12 * w * w);
    EXPECT_NEAR(Kaa(k, k), w * w, 1e-9 * w * w);
    for (int l = 0; l < nm; ++l) {
      if (l != k) EXPECT_LT(std::abs(Kaa(k, l)), 1e-8 * w * w);
    }
  }
}

TEST(PlateModes, AtReproducesNodesMassPointsAndRotationConvention) {
  // References: interpolation reproduces the nodal values; the mass points carry the same
  // shape functions; the convention theta = (dw/dy, -dw/dx) (central differences of at()).
  const PlateModalInput in = rectangle();
  const ModalBasis mb = plateModes(in);
  for (int j = 0; j <= in.fe_nv; ++j)
    for (int i = 0; i <= in.fe_nu; ++i) {
      const ModalPoint p = mb.at(double(i) / in.fe_nu, double(j) / in.fe_nv);
      const ModalPoint& q = mb.nodes[i + (in.fe_nu + 1) * j];
      EXPECT_LT((p.u0 - q.u0).norm(), 1e-14);
      EXPECT_LT((p.Phi - q.Phi).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_LT((p.Psi - q.Psi).cwiseAbs().maxCoeff(), 1e-12);
    }
  const MassPoint& mp = mb.mass_points[37];
  const ModalPoint at_mp = mb.at(mp.u0.x() / in.a + 0.5, mp.u0.y() / in.b + 0.5);
  EXPECT_LT((at_mp.Phi - mp.Phi).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((at_mp.Psi - mp.Psi).cwiseAbs().maxCoeff(), 1e-12);
  const double u = 0.37, v = 0.61, d = 1e-6;
  const ModalPoint c = mb.at(u, v);
  const MatX w_x = (mb.at(u + d, v).Phi.row(2) - mb.at(u - d, v).Phi.row(2)) / (2 * d * in.a);
  const MatX w_y = (mb.at(u, v + d).Phi.row(2) - mb.at(u, v - d).Phi.row(2)) / (2 * d * in.b);
  EXPECT_LT((c.Psi.row(0) - w_y).cwiseAbs().maxCoeff(), 1e-6 * c.Psi.cwiseAbs().maxCoeff());
  EXPECT_LT((c.Psi.row(1) + w_x).cwiseAbs().maxCoeff(), 1e-6 * c.Psi.cwiseAbs().maxCoeff());
  EXPECT_NO_THROW(mb.at(1 + 1e-13, -1e-13));
  EXPECT_THROW(mb.at(-0.01, 0.5), std::invalid_argument);
  EXPECT_THROW(mb.at(0.5, 1.01), std::invalid_argument);
  EXPECT_EQ(plateModes(fv12(8)).description,
            "free-free modes of an 8x8 Kirchhoff (ACM) FE plate (486 dofs)");
}

TEST(PlateModes, BadInputThrows) {
  auto bad = [](auto change) {
    PlateModalInput in = rectangle();
    change(in);
    return in;
  };
  std::vector<PlateModalInput> cases = {
      bad([](PlateModalInput& in) { in.a = 0; }),
      bad([](PlateModalInput& in) { in.thickness = -0.01; }),
      bad([](PlateModalInput& in) { in.E = std::nan(""); }),
      bad([](PlateModalInput& in) { in.nu = 0.5; }),
      bad([](PlateModalInput& in) { in.fe_nv = 0; }),
      bad([](PlateModalInput& in) { in.modes = 0; }),
      bad([](PlateModalInput& in) { in.modes = 1000; }),
      bad([](PlateModalInput& in) { in.mode_set = "fixed"; }),
      bad([](PlateModalInput& in) {
        in.mode_set = "craig-bampton";
        in.interface_uv = {{0.5, 1.2}};
      }),
  };
  for (const PlateModalInput& in : cases) EXPECT_THROW(plateModes(in), std::invalid_argument);
  SpMat K, M;
  EXPECT_THROW(plateFeMatrices(cases[1], K, M), std::invalid_argument);
}

TEST(PlateModes, CraigBamptonIsARitzBoundConvergingToFreeModes) {
  // Reference: Rayleigh-Ritz on the same FE model. The Craig-Bampton subspace contains the
  // rigid modes, so its k-th elastic frequency bounds the FE free-free one from above, and
  // the bound decreases as fixed-interface modes are added (nested subspaces).
  PlateModalInput in = rectangle();
  in.modes = 4;
  const ModalBasis free = plateModes(in);
  in.mode_set = "craig-bampton";
  EXPECT_EQ(plateModes(in).frequencies_hz, free.frequencies_hz);  // no interface: free
  EXPECT_NE(plateModes(in).description.find("without interface points"), std::string::npos);
  in.interface_uv = {{0.0, 0.0}, {1.0, 1.0}};
  VecX previous = VecX::Constant(4, 1e300);
  double err = 1;
  for (int modes : {4, 8, 16, 32}) {
    in.modes = modes;
    const ModalBasis cb = plateModes(in);
    // All of the set is kept: the fixed-interface modes and the 12 constraint modes of the
    // two corners, less the 6 rigid ones.
    const int kept = modes + 12 - 6;
    ASSERT_EQ(cb.modes(), kept);
    const VecX f = cb.frequencies_hz.head(4);
    for (int k = 0; k < 4; ++k) {
      EXPECT_GE(f(k), free.frequencies_hz(k) * (1 - 1e-10)) << modes << " modes, k = " << k;
      EXPECT_LE(f(k), previous(k) * (1 + 1e-10)) << modes << " modes, k = " << k;
    }
    const MassSums sums = massSums(cb);
    EXPECT_LT((sums.modal_mass - MatX::Identity(kept, kept)).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LT(sums.lin.cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_LT(sums.ang.cwiseAbs().maxCoeff(), 1e-8);
    err = (f.array() / free.frequencies_hz.array() - 1).abs().maxCoeff();
    RecordProperty("cb_err_" + std::to_string(modes), std::to_string(err));
    previous = f;
  }
  EXPECT_LT(err, 1e-3);
}

TEST(PlateModes, TranslationOnlyInterfacePointsKeepThreeConstraintModesEach) {
  // Reference: the counts of the Craig-Bampton set (craig_bampton.h) and the Ritz bound on
  // the FE free-free frequencies. Three corners whose orientation is not used hold every
  // rigid motion with their translations: 4 + 9 - 6 modes. Two leave the turn about the
  // diagonal through them free, which one rotation of the first corner holds: 4 + 6 + 1 - 6.
  PlateModalInput in = rectangle();
  in.modes = 4;
  const ModalBasis free = plateModes(in);
  in.mode_set = "craig-bampton";
  in.interface_uv = {{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}};
  in.interface_rotations = {false, false, false};
  const ModalBasis three = plateModes(in);
  ASSERT_EQ(three.modes(), 7);
  EXPECT_NE(three.description.find("4 fixed-interface + 9 constraint modes"), std::string::npos)
      << three.description;
  in.interface_uv = {{0.0, 0.0}, {1.0, 1.0}};
  in.interface_rotations = {false, false};
  const ModalBasis two = plateModes(in);
  ASSERT_EQ(two.modes(), 5);
  for (const ModalBasis* cb : {&three, &two}) {
    const MassSums sums = massSums(*cb);
    const int kept = cb->modes();
    EXPECT_LT((sums.modal_mass - MatX::Identity(kept, kept)).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LT(sums.lin.cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_LT(sums.ang.cwiseAbs().maxCoeff(), 1e-8);
    for (int k = 0; k < 4; ++k)
      EXPECT_GE(cb->frequencies_hz(k), free.frequencies_hz(k) * (1 - 1e-10)) << k;
  }
  // One corner needing its rotations keeps all 6 of it: 4 + 6 + 3 - 6.
  in.interface_rotations = {true, false};
  EXPECT_EQ(plateModes(in).modes(), 7);
  in.interface_rotations = {true};
  EXPECT_THROW(plateModes(in), std::invalid_argument);
}

}  // namespace
}  // namespace flexmbd
