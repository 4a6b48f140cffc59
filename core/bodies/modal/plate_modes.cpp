// Thin rectangular plate FE model (bilinear membrane + ACM Kirchhoff bending + drilling
// penalty, see plate_modes.h) and its free-free or Craig-Bampton modes.
#include "bodies/modal/plate_modes.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>

#include "bodies/ancf/adini.h"
#include "bodies/modal/craig_bampton.h"
#include "bodies/modal/eigen_modes.h"
#include "math/gauss_legendre.h"
#include "util/stop.h"

namespace flexmbd {
namespace {

using MatX = Eigen::MatrixXd;
using VecX = Eigen::VectorXd;
using SpMat = Eigen::SparseMatrix<double>;
using Mat324 = Eigen::Matrix<double, 3, 24>;
using Mat24 = Eigen::Matrix<double, 24, 24>;

// Drilling: theta_z stiffness relative to the element's smallest bending-rotation diagonal;
// theta_z frequency relative to the element's highest diagonal one, sqrt(K_rr / M_rr).
constexpr double kDrillStiffness = 1e-6;
constexpr double kDrillFrequencyRatio = 10;
// Rigid-body eigenvalues must be below this fraction of the first elastic one.
constexpr double kRigidTolerance = 1e-4;

// 4-point Gauss-Legendre on [-1, 1], exact to degree 7 (ACM products reach degree 6).
constexpr const double (&kGaussX)[5] = gauss::kPoints[4];
constexpr const double (&kGaussW)[5] = gauss::kWeights[4];

// The uniform grid: nu x nv elements of half-sides hx, hy; corners c as in adini.h.
struct Grid {
  int nu = 1, nv = 1;
  double a = 1, b = 1, hx = 0.5, hy = 0.5;

  int nodes() const { return (nu + 1) * (nv + 1); }
  int dofs() const { return 6 * nodes(); }
  int node(int i, int j) const { return i + (nu + 1) * j; }
  int corner(int i, int j, int c) const {
    return node(i + ((c == 1 || c == 2) ? 1 : 0), j + (c >= 2 ? 1 : 0));
  }
  Eigen::Vector3d nodePosition(int i, int j) const {
    return {-a / 2 + 2 * hx * i, -b / 2 + 2 * hy * j, 0.0};
  }
  Eigen::Vector3d centre(int i, int j) const {
    return nodePosition(i, j) + Eigen::Vector3d(hx, hy, 0);
  }
};

Grid makeGrid(const PlateModalInput& in) {
  Grid g;
  g.nu = in.fe_nu, g.nv = in.fe_nv, g.a = in.a, g.b = in.b;
  g.hx = in.a / (2.0 * in.fe_nu), g.hy = in.b / (2.0 * in.fe_nv);
  return g;
}

// Shape functions of one element at (xi, eta) in [-1, 1]^2, over its 24 dofs (6 per corner):
// translations Nt and fibre rotations Nr of the mid-surface, curvatures Bb = (w_xx, w_yy,
// 2 w_xy), membrane strains Bm = (e_xx, e_yy, g_xy) and the drilling residual
// Bd = theta_z - (uy_x - ux_y) / 2.
struct Shapes {
  Mat324 Nt = Mat324::Zero(), Nr = Mat324::Zero(), Bb = Mat324::Zero(), Bm = Mat324::Zero();
  Eigen::Matrix<double, 1, 24> Bd = Eigen::Matrix<double, 1, 24>::Zero();
};

Shapes shapes(const Grid& g, double xi, double eta) {
  adini::Derivs w[16];
  adini::midSurface(xi, eta, g.hx, g.hy, w);
  Shapes s;
  for (int c = 0; c < 4; ++c) {
    const double xs = adini::cornerXi(c), es = adini::cornerEta(c);
    const double N = adini::bilinear(c, xi, eta);
    const double Nx = xs * (1 + eta * es) / (4 * g.hx), Ny = es * (1 + xi * xs) / (4 * g.hy);
    const int o = 6 * c;
    // In-plane: bilinear ux, uy and theta_z.
    s.Nt(0, o) = N, s.Nt(1, o + 1) = N, s.Nr(2, o + 5) = N;
    s.Bm(0, o) = Nx, s.Bm(1, o + 1) = Ny, s.Bm(2, o) = Ny, s.Bm(2, o + 1) = Nx;
    s.Bd(o + 5) = N, s.Bd(o + 1) = -Nx / 2, s.Bd(o) = Ny / 2;
    // Bending: w = N w_c + N_x w_x,c + N_y w_y,c with w_x,c = -theta_y,c, w_y,c = theta_x,c.
    const adini::Derivs &n0 = w[4 * c], &nx = w[4 * c + 1], &ny = w[4 * c + 2];
    auto put = [&](Mat324& B, int row, double adini::Derivs::*f, double scale) {
      B(row, o + 2) = scale * (n0.*f);
      B(row, o + 3) = scale * (ny.*f);
      B(row, o + 4) = -scale * (nx.*f);
    };
    put(s.Nt, 2, &adini::Derivs::v, 1.0);   // w
    put(s.Nr, 0, &adini::Derivs::y, 1.0);   // theta_x = w_y
    put(s.Nr, 1, &adini::Derivs::x, -1.0);  // theta_y = -w_x
    put(s.Bb, 0, &adini::Derivs::xx, 1.0);
    put(s.Bb, 1, &adini::Derivs::yy, 1.0);
    put(s.Bb, 2, &adini::Derivs::xy, 2.0);
  }
  return s;
}

// Element stiffness and mass (all elements are equal) and the mass per area: rho h and the
// rotary inertia per area rho h^3 / 12 diag(1, 1, 0) plus the drilling term J_zz.
struct ElementMatrices {
  Mat24 K, M;
  double mass_per_area = 0;
  Eigen::Matrix3d J_per_area = Eigen::Matrix3d::Zero();
};

Eigen::Matrix3d isotropic(double nu) {
  Eigen::Matrix3d C;
  C << 1, nu, 0, nu, 1, 0, 0, 0, (1 - nu) / 2;
  return C;
}

ElementMatrices elementMatrices(const PlateModalInput& in, const Grid& g) {
  const double h = in.thickness, nu = in.nu;
  const Eigen::Matrix3d Cm = in.E * h / (1 - nu * nu) * isotropic(nu);
  const Eigen::Matrix3d Cb = in.E * h * h * h / (12 * (1 - nu * nu)) * isotropic(nu);
  ElementMatrices em;
  em.mass_per_area = in.density * h;
  em.J_per_area.diagonal() << in.density * h * h * h / 12, in.density * h * h * h / 12, 0;
  // Membrane, bending and mass by 4 x 4 Gauss; the drilling terms with unit coefficients.
  Mat24 Kd = Mat24::Zero(), Md = Mat24::Zero();
  em.K.setZero(), em.M.setZero();
  for (int p = 0; p < 4; ++p)
    for (int q = 0; q < 4; ++q) {
      const Shapes s = shapes(g, kGaussX[p], kGaussX[q]);
      const double dA = kGaussW[p] * kGaussW[q] * g.hx * g.hy;
      em.K.noalias() += dA * (s.Bm.transpose() * Cm * s.Bm + s.Bb.transpose() * Cb * s.Bb);
      em.M.noalias() += dA * (em.mass_per_area * s.Nt.transpose() * s.Nt +
                              s.Nr.transpose() * em.J_per_area * s.Nr);
      Kd.noalias() += dA * s.Bd.transpose() * s.Bd;
      Md.noalias() += dA * s.Nr.row(2).transpose() * s.Nr.row(2);
    }
  // Drilling: kappa / j_z is the theta_z modes' omega^2 (Kd and Md have the same theta_z
  // block), put above every other element frequency, membrane or bending.
  double top = 0;
  for (int r = 0; r < 24; ++r)
    if (r % 6 != 5) top = std::max(top, em.K(r, r) / em.M(r, r));
  const double kappa = kDrillStiffness * std::min(em.K(3, 3), em.K(4, 4)) / Kd(5, 5);
  const double j_z = kappa / (kDrillFrequencyRatio * kDrillFrequencyRatio * top);
  em.K += kappa * Kd;
  em.M += j_z * Md;
  em.J_per_area(2, 2) = j_z;
  return em;
}

// Sparse assembly of one element matrix over the grid.
SpMat assemble(const Grid& g, const Mat24& Ke) {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<size_t>(g.nu) * g.nv * 24 * 24);
  for (int j = 0; j < g.nv; ++j) {
    checkStop();  // one row of elements at a time
    for (int i = 0; i < g.nu; ++i)
      for (int r = 0; r < 24; ++r)
        for (int c = 0; c < 24; ++c)
          if (Ke(r, c) != 0.0)
            t.emplace_back(6 * g.corner(i, j, r / 6) + r % 6, 6 * g.corner(i, j, c / 6) + c % 6,
                           Ke(r, c));
  }
  SpMat A(g.dofs(), g.dofs());
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

void requirePositive(double v, const char* what) {
  if (!(std::isfinite(v) && v > 0))
    throw std::invalid_argument(std::string("plate modes: ") + what + " must be positive");
}

void validateModel(const PlateModalInput& in) {
  requirePositive(in.a, "a");
  requirePositive(in.b, "b");
  requirePositive(in.thickness, "thickness");
  requirePositive(in.density, "density");
  requirePositive(in.E, "E");
  if (!(in.nu > -1 && in.nu < 0.5))
    throw std::invalid_argument("plate modes: nu must be in (-1, 0.5)");
  if (in.fe_nu < 1 || in.fe_nv < 1)
    throw std::invalid_argument("plate modes: fe_nu and fe_nv must be at least 1");
}

void validateModes(const PlateModalInput& in) {
  if (in.modes < 1) throw std::invalid_argument("plate modes: modes must be at least 1");
  if (in.mode_set != "free" && in.mode_set != "craig-bampton")
    throw std::invalid_argument("plate modes: mode_set must be 'free' or 'craig-bampton', not '" +
                                in.mode_set + "'");
  for (const auto& uv : in.interface_uv)
    for (double s : uv)
      if (!(s >= -1e-12 && s <= 1 + 1e-12))
        throw std::invalid_argument("plate modes: interface point outside [0, 1]^2");
  if (!in.interface_rotations.empty() && in.interface_rotations.size() != in.interface_uv.size())
    throw std::invalid_argument(
        "plate modes: interface_rotations must be empty or have one flag per interface point");
  if (in.modes + 6 > 6 * (in.fe_nu + 1) * (in.fe_nv + 1))
    throw std::invalid_argument("plate modes: more modes than the FE model has");
}

// The 6 rigid-body modes at the nodes: translations e_k and rotations e_k (displacement
// e_k x p, rotation e_k), exactly representable by the element.
MatX rigidModes(const Grid& g) {
  MatX R = MatX::Zero(g.dofs(), 6);
  for (int j = 0; j <= g.nv; ++j)
    for (int i = 0; i <= g.nu; ++i) {
      const Eigen::Vector3d p = g.nodePosition(i, j);
      const int o = 6 * g.node(i, j);
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d e = Eigen::Vector3d::Unit(k);
        R.block<3, 1>(o, k) = e;
        R.block<3, 1>(o, 3 + k) = e.cross(p);
        R(o + 3 + k, 3 + k) = 1.0;
      }
    }
  return R;
}

// M-orthonormalize the columns of X in order (Cholesky of the Gram matrix).
void mOrthonormalize(const SpMat& M, MatX& X) {
  const MatX G = X.transpose() * (M * X);
  Eigen::LLT<MatX> llt(0.5 * (G + G.transpose()));
  if (llt.info() != Eigen::Success) throw std::runtime_error("plate modes: dependent modes");
  X = llt.matrixL().solve(X.transpose()).transpose();
}

// Check that the first 6 eigenpairs are the rigid-body modes, drop them, and take the next
// `count`, M-orthogonal to the exact rigid modes R (mean-axis conditions).
void dropRigid(const SpMat& M, const MatX& R, const VecX& lambda, const MatX& X, int count,
               MatX& elastic) {
  if (lambda.size() < 6 + count) throw std::runtime_error("plate modes: too few eigenpairs");
  const double first = lambda(6);
  bool rigid_ok = first > 0;
  for (int k = 0; k < 6 && rigid_ok; ++k) rigid_ok = std::abs(lambda(k)) <= kRigidTolerance * first;
  if (!rigid_ok)
    throw std::runtime_error("plate modes: the FE model does not have 6 rigid-body modes");
  elastic = X.middleCols(6, count);
  // Remove what the eigen solver left of the rigid modes (round-off only; checked).
  const MatX MR = M * R, RMR = R.transpose() * MR;
  const MatX C = RMR.ldlt().solve(MR.transpose() * elastic);
  if ((C.transpose() * RMR * C).diagonal().maxCoeff() > kRigidTolerance * kRigidTolerance)
    throw std::runtime_error("plate modes: elastic modes not orthogonal to the rigid modes");
  elastic -= R * C;
}

// Final modes: M-orthonormal, canonical, with their Rayleigh quotients as eigenvalues.
VecX finalizeModes(const SpMat& K, const SpMat& M, MatX& X) {
  mOrthonormalize(M, X);
  const VecX lambda = (X.transpose() * (K * X)).diagonal();
  canonicalizeModes(lambda, X);
  return (X.transpose() * (K * X)).diagonal();
}

// Free-free elastic modes. The sparse solver's shift is negative (K is singular), 1e-3 of
// the estimate (pi^2 / max(a, b)^2)^2 D / (rho h) of the first bending eigenvalue.
VecX freeModes(const PlateModalInput& in, const Grid& g, const SpMat& K, const SpMat& M,
               MatX& X) {
  const double h = in.thickness, L = std::max(in.a, in.b);
  const double D = in.E * h * h * h / (12 * (1 - in.nu * in.nu));
  EigenSolveOptions opt;
  opt.shift = -1e-3 * std::pow(M_PI / L, 4) * D / (in.density * h);
  const EigenModes all = lowestModes(K, M, in.modes + 6, opt);
  dropRigid(M, rigidModes(g), all.values, all.vectors, in.modes, X);
  return finalizeModes(K, M, X);
}

// The FE node nearest each interface point (each coordinate rounded to the grid), without
// repeats, in the order given; and whether a point there needs the node's rotations.
std::vector<int> interfaceNodes(const PlateModalInput& in, const Grid& g,
                                std::vector<char>& rotations) {
  std::vector<int> nodes;
  rotations.clear();
  for (size_t k = 0; k < in.interface_uv.size(); ++k) {
    const auto& uv = in.interface_uv[k];
    const int i = static_cast<int>(std::lround(std::clamp(uv[0], 0.0, 1.0) * g.nu));
    const int j = static_cast<int>(std::lround(std::clamp(uv[1], 0.0, 1.0) * g.nv));
    const char rot = in.interface_rotations.empty() || in.interface_rotations[k];
    const auto it = std::find(nodes.begin(), nodes.end(), g.node(i, j));
    if (it != nodes.end()) {
      rotations[it - nodes.begin()] |= rot;
      continue;
    }
    nodes.push_back(g.node(i, j));
    rotations.push_back(rot);
  }
  return nodes;
}

// Selection matrix (n x dofs.size()) picking the listed dofs.
SpMat selection(int n, const std::vector<int>& dofs) {
  std::vector<Eigen::Triplet<double>> t;
  for (size_t c = 0; c < dofs.size(); ++c) t.emplace_back(dofs[c], static_cast<int>(c), 1.0);
  SpMat S(n, static_cast<int>(dofs.size()));
  S.setFromTriplets(t.begin(), t.end());
  return S;
}

// Craig-Bampton basis [fixed-interface modes, constraint modes] of the given interface dofs:
// T = S_i [Phi_i, -K_ii^-1 K_ib] + S_b [0, I].
MatX craigBamptonBasis(const SpMat& K, const SpMat& M, const std::vector<int>& interface,
                       int count) {
  const int n = static_cast<int>(K.rows());
  std::vector<bool> is_b(n, false);
  for (int d : interface) is_b[d] = true;
  std::vector<int> idof, bdof;
  for (int d = 0; d < n; ++d) (is_b[d] ? bdof : idof).push_back(d);
  if (count > static_cast<int>(idof.size()))
    throw std::invalid_argument("plate modes: more modes than interior dofs");
  const SpMat Si = selection(n, idof), Sb = selection(n, bdof);
  const SpMat Kii = Si.transpose() * K * Si, Mii = Si.transpose() * M * Si;
  const SpMat Kib = Si.transpose() * K * Sb;
  // Fixed-interface normal modes and static constraint modes.
  const MatX Phi_i = lowestModes(Kii, Mii, count).vectors;
  Eigen::SimplicialLDLT<SpMat> ldlt(Kii);
  if (ldlt.info() != Eigen::Success) throw std::runtime_error("plate modes: K_ii singular");
  const MatX X_ib = -ldlt.solve(MatX(Kib));
  const int nb = static_cast<int>(bdof.size());
  MatX Ti(idof.size(), count + nb), Tb = MatX::Zero(nb, count + nb);
  Ti << Phi_i, X_ib;
  Tb.rightCols(nb).setIdentity();
  return Si * Ti + Sb * Tb;
}

// Craig-Bampton modes: K and M projected on the basis, the reduced eigenproblem solved, the 6
// rigid modes dropped and all the others kept (`count` fixed-interface modes plus the
// constraint modes, less 6), as ADAMS keeps its orthonormalized Craig-Bampton set.
VecX craigBamptonModes(const Grid& g, const SpMat& K, const SpMat& M,
                       const std::vector<int>& interface, int count, MatX& X) {
  const MatX T = craigBamptonBasis(K, M, interface, count);
  const MatX KT = K * T, MT = M * T;
  const MatX Kr = T.transpose() * KT, Mr = T.transpose() * MT;
  const int total = static_cast<int>(T.cols());
  const EigenModes red = lowestModes(Kr, Mr, total);
  dropRigid(M, rigidModes(g), red.values, T * red.vectors, total - 6, X);
  return finalizeModes(K, M, X);
}

// The element's 24 x nm block of the mode matrix.
MatX elementModes(const Grid& g, const MatX& X, int i, int j) {
  MatX q(24, X.cols());
  for (int c = 0; c < 4; ++c) q.middleRows(6 * c, 6) = X.middleRows(6 * g.corner(i, j, c), 6);
  return q;
}

// Shape at (u, v) in [0, 1]^2 by the element's shape functions.
ModalPoint pointAt(const Grid& g, const MatX& X, double u, double v) {
  if (!(u >= -1e-12 && u <= 1 + 1e-12 && v >= -1e-12 && v <= 1 + 1e-12))
    throw std::invalid_argument("plate modes: (u, v) outside [0, 1]^2");
  const double su = std::clamp(u, 0.0, 1.0) * g.nu, sv = std::clamp(v, 0.0, 1.0) * g.nv;
  const int i = std::min(static_cast<int>(su), g.nu - 1);
  const int j = std::min(static_cast<int>(sv), g.nv - 1);
  const double xi = 2 * (su - i) - 1, eta = 2 * (sv - j) - 1;
  const Shapes s = shapes(g, xi, eta);
  const MatX q = elementModes(g, X, i, j);
  ModalPoint p;
  p.u0 = g.centre(i, j) + Eigen::Vector3d(g.hx * xi, g.hy * eta, 0);
  p.Phi = s.Nt * q;
  p.Psi = s.Nr * q;
  return p;
}

// The mass points: 4 x 4 Gauss points per element, the quadrature of the FE mass matrix.
std::vector<MassPoint> massPoints(const Grid& g, const ElementMatrices& em, const MatX& X) {
  std::vector<MassPoint> pts;
  pts.reserve(static_cast<size_t>(g.nu) * g.nv * 16);
  for (int j = 0; j < g.nv; ++j)
    for (int i = 0; i < g.nu; ++i) {
      const MatX q = elementModes(g, X, i, j);
      for (int p = 0; p < 4; ++p)
        for (int r = 0; r < 4; ++r) {
          const Shapes s = shapes(g, kGaussX[p], kGaussX[r]);
          const double dA = kGaussW[p] * kGaussW[r] * g.hx * g.hy;
          MassPoint mp;
          mp.u0 = g.centre(i, j) + Eigen::Vector3d(g.hx * kGaussX[p], g.hy * kGaussX[r], 0);
          mp.Phi = s.Nt * q;
          mp.Psi = s.Nr * q;
          mp.m = em.mass_per_area * dA;
          mp.J = em.J_per_area * dA;
          pts.push_back(std::move(mp));
        }
    }
  return pts;
}

// The basis from mass-normalized modes X (dofs x nm) and their eigenvalues omega^2.
ModalBasis makeBasis(const Grid& g, const ElementMatrices& em, MatX X, const VecX& lambda,
                     std::string description) {
  ModalBasis mb;
  mb.Kaa = lambda.asDiagonal();
  mb.frequencies_hz = lambda.cwiseMax(0.0).cwiseSqrt() / (2 * M_PI);
  mb.mass_points = massPoints(g, em, X);
  for (int j = 0; j <= g.nv; ++j)
    for (int i = 0; i <= g.nu; ++i) {
      ModalPoint p;
      p.u0 = g.nodePosition(i, j);
      p.Phi = X.middleRows(6 * g.node(i, j), 3);
      p.Psi = X.middleRows(6 * g.node(i, j) + 3, 3);
      mb.nodes.push_back(std::move(p));
    }
  auto modes = std::make_shared<const MatX>(std::move(X));
  mb.at = [g, modes](double u, double v) { return pointAt(g, *modes, u, v); };
  mb.description = std::move(description);
  return mb;
}

std::string meshText(const Grid& g) {
  const std::string n = std::to_string(g.nu);
  const bool vowel = n[0] == '8' || g.nu == 11 || g.nu == 18;  // "an 8x8", "an 11x4"
  return (vowel ? "an " : "a ") + n + "x" + std::to_string(g.nv) + " Kirchhoff (ACM) FE plate (" +
         std::to_string(g.dofs()) + " dofs)";
}

}  // namespace

void plateFeMatrices(const PlateModalInput& in, SpMat& K, SpMat& M) {
  validateModel(in);
  const Grid g = makeGrid(in);
  const ElementMatrices em = elementMatrices(in, g);
  K = assemble(g, em.K);
  M = assemble(g, em.M);
}

ModalBasis plateModes(const PlateModalInput& in) {
  validateModel(in);
  validateModes(in);
  const Grid g = makeGrid(in);
  const ElementMatrices em = elementMatrices(in, g);
  const SpMat K = assemble(g, em.K), M = assemble(g, em.M);
  MatX X;
  if (in.mode_set == "craig-bampton" && !in.interface_uv.empty()) {
    std::vector<char> rotations;
    const std::vector<int> bnodes = interfaceNodes(in, g, rotations);
    const std::vector<int> interface = interfaceDofs(bnodes, rotations, rigidModes(g));
    const VecX lambda = craigBamptonModes(g, K, M, interface, in.modes, X);
    return makeBasis(g, em, std::move(X), lambda,
                     "Craig-Bampton modes (" + std::to_string(in.modes) + " fixed-interface + " +
                         std::to_string(interface.size()) + " constraint modes at " +
                         std::to_string(bnodes.size()) +
                         " interface nodes, orthonormalized, 6 rigid dropped) of " + meshText(g));
  }
  const VecX lambda = freeModes(in, g, K, M, X);
  std::string text = "free-free modes of " + meshText(g);
  if (in.mode_set == "craig-bampton")
    text += " (craig-bampton requested without interface points)";
  return makeBasis(g, em, std::move(X), lambda, text);
}

}  // namespace flexmbd
