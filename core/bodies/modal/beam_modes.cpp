#include "bodies/modal/beam_modes.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/SparseCholesky>

#include "bodies/ancf/hermite.h"
#include "bodies/modal/craig_bampton.h"
#include "bodies/modal/eigen_modes.h"
#include "math/gauss_legendre.h"
#include "util/stop.h"

namespace flexmbd {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using SpMat = Eigen::SparseMatrix<double>;
using Mat6x12 = Eigen::Matrix<double, 6, 12>;
using Mat4x12 = Eigen::Matrix<double, 4, 12>;
using Mat12 = Eigen::Matrix<double, 12, 12>;

constexpr double kPi = 3.14159265358979323846;
constexpr double kMergeTol = 1e-9;  // nodes closer than this (in s = x / L + 1/2) are one node
constexpr double kSlack = 1e-12;    // tolerance on s outside [0, 1]

// 4-point Gauss-Legendre rule on xi in [0, 1] (exact for polynomials of degree 7).
constexpr double unitPoint(int i) { return 0.5 * (gauss::kPoints[4][i] + 1); }
constexpr double kGaussXi[4] = {unitPoint(0), unitPoint(1), unitPoint(2), unitPoint(3)};
constexpr double kGaussW[4] = {0.5 * gauss::kWeights[4][0], 0.5 * gauss::kWeights[4][1],
                               0.5 * gauss::kWeights[4][2], 0.5 * gauss::kWeights[4][3]};

// Axis displacement (rows 0-2) and section rotation (rows 3-5) at xi of an element of length
// Le, from its 12 dofs [node a (ux uy uz tx ty tz), node b]: v, w cubic Hermite with
// v' = theta_z, w' = -theta_y; ux, theta_x linear.
Mat6x12 shapeMatrix(double xi, double Le) {
  double h[4], d[4];
  hermite::values(xi, Le, h);
  hermite::firstDerivatives(xi, Le, d);
  Mat6x12 N = Mat6x12::Zero();
  N(0, 0) = 1 - xi, N(0, 6) = xi;
  N(1, 1) = h[0], N(1, 5) = h[1], N(1, 7) = h[2], N(1, 11) = h[3];
  N(2, 2) = h[0], N(2, 4) = -h[1], N(2, 8) = h[2], N(2, 10) = -h[3];
  N(3, 3) = 1 - xi, N(3, 9) = xi;
  N(4, 2) = -d[0], N(4, 4) = d[1], N(4, 8) = -d[2], N(4, 10) = d[3];
  N(5, 1) = d[0], N(5, 5) = d[1], N(5, 7) = d[2], N(5, 11) = d[3];
  return N;
}

// Generalized strains at xi: axial strain u', twist theta_x', curvatures w'' and v''.
Mat4x12 strainMatrix(double xi, double Le) {
  double c[4];
  hermite::secondDerivatives(xi, Le, c);
  Mat4x12 B = Mat4x12::Zero();
  B(0, 0) = -1 / Le, B(0, 6) = 1 / Le;
  B(1, 3) = -1 / Le, B(1, 9) = 1 / Le;
  B(2, 2) = c[0], B(2, 4) = -c[1], B(2, 8) = c[2], B(2, 10) = -c[3];
  B(3, 1) = c[0], B(3, 5) = c[1], B(3, 7) = c[2], B(3, 11) = c[3];
  return B;
}

// Rotary inertia of the section per length (kg m), body axes.
Eigen::Matrix3d sectionInertia(const BeamModalInput& in) {
  return Eigen::Vector3d(in.rhoIy + in.rhoIz, in.rhoIy, in.rhoIz).asDiagonal();
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("beamModes: " + what);
}

void validate(const BeamModalInput& in) {
  require(in.length > 0 && std::isfinite(in.length), "length must be positive");
  require(in.rhoA > 0 && std::isfinite(in.rhoA), "rhoA must be positive");
  require(in.rhoIy >= 0 && in.rhoIz >= 0 && in.rhoIy + in.rhoIz > 0 &&
              std::isfinite(in.rhoIy + in.rhoIz),
          "rhoIy and rhoIz must be non-negative with a positive sum (torsional inertia)");
  for (double k : {in.EA, in.EIy, in.EIz, in.GJ})
    require(k > 0 && std::isfinite(k), "EA, EIy, EIz and GJ must be positive");
  require(in.fe_elements >= 1 && in.fe_elements <= 1000000,
          "fe_elements must be in [1, 1000000], got " + std::to_string(in.fe_elements));
  require(in.mode_set == "free" || in.mode_set == "craig-bampton",
          "mode_set must be \"free\" or \"craig-bampton\", got \"" + in.mode_set + "\"");
  for (double s : in.interface_s)
    require(s >= -kSlack && s <= 1 + kSlack,
            "interface station s = " + std::to_string(s) + " is outside [0, 1]");
  require(in.interface_rotations.empty() ||
              in.interface_rotations.size() == in.interface_s.size(),
          "interface_rotations must be empty or have one flag per interface station");
}

// Node stations: fe_elements equal elements, plus a node at every interface station.
std::vector<double> nodeStations(const BeamModalInput& in) {
  std::vector<double> s;
  for (int i = 0; i <= in.fe_elements; ++i) s.push_back(static_cast<double>(i) / in.fe_elements);
  for (double si : in.interface_s) s.push_back(std::clamp(si, 0.0, 1.0));
  std::sort(s.begin(), s.end());
  std::vector<double> merged;
  for (double si : s)
    if (merged.empty() || si - merged.back() >= kMergeTol) merged.push_back(si);
  // Keep the ends exact.
  merged.back() = 1.0;
  return merged;
}

// The node of each interface station (sorted, unique), and whether a station there needs its
// rotations.
void interfaceNodes(const BeamModalInput& in, BeamFeModel& fe) {
  std::vector<std::pair<int, bool>> at;
  for (size_t i = 0; i < in.interface_s.size(); ++i) {
    const double c = std::clamp(in.interface_s[i], 0.0, 1.0);
    auto it = std::lower_bound(fe.s.begin(), fe.s.end(), c - kMergeTol);
    const bool rot = in.interface_rotations.empty() || in.interface_rotations[i];
    at.emplace_back(static_cast<int>(it - fe.s.begin()), rot);
  }
  std::sort(at.begin(), at.end());
  fe.interface_nodes.clear();
  fe.interface_rotations.clear();
  for (const auto& [node, rot] : at) {
    if (!fe.interface_nodes.empty() && fe.interface_nodes.back() == node) {
      fe.interface_rotations.back() |= rot;
      continue;
    }
    fe.interface_nodes.push_back(node);
    fe.interface_rotations.push_back(rot);
  }
}

// Element stiffness and consistent mass by the 4-point rule.
void elementMatrices(const BeamModalInput& in, double Le, Mat12& Ke, Mat12& Me) {
  const Eigen::Vector4d D(in.EA, in.GJ, in.EIy, in.EIz);
  const Eigen::Matrix3d J = sectionInertia(in);
  Ke.setZero();
  Me.setZero();
  for (int g = 0; g < 4; ++g) {
    const double w = kGaussW[g] * Le;
    const Mat4x12 B = strainMatrix(kGaussXi[g], Le);
    const Mat6x12 N = shapeMatrix(kGaussXi[g], Le);
    Ke.noalias() += w * B.transpose() * D.asDiagonal() * B;
    Me.noalias() += w * in.rhoA * N.topRows<3>().transpose() * N.topRows<3>();
    Me.noalias() += w * N.bottomRows<3>().transpose() * J * N.bottomRows<3>();
  }
}

// Analytic estimate of the first free-free elastic eigenvalue (1/s^2), for the shift.
double firstEigenvalueEstimate(const BeamModalInput& in) {
  const double L = in.length, bL = 4.730041 / L;
  const double bending = std::pow(bL, 4) * std::min(in.EIy, in.EIz) / in.rhoA;
  const double axial = std::pow(kPi / L, 2) * in.EA / in.rhoA;
  const double torsion = std::pow(kPi / L, 2) * in.GJ / (in.rhoIy + in.rhoIz);
  return std::min({bending, axial, torsion});
}

EigenSolveOptions solveOptions(const BeamModalInput& in) {
  EigenSolveOptions o;
  o.shift = -1e-3 * firstEigenvalueEstimate(in);
  return o;
}

// Checks that the 6 lowest eigenvalues are rigid-body modes: near zero next to the 7th.
// Round-off in K puts them at ~3e-4 of it on a 1 mm mesh of a 20 mm section, and at 4e-3 on
// 1 mm elements of the seed's 2 m x 100 mm x 10 mm beam (axial EA / L_e = 2e11 N/m): hence
// 5e-2. The kept modes are then made exactly orthogonal to the rigid ones, which checks
// that their rigid content was small (orthogonalizeToRigid).
void checkRigidModes(const VectorXd& values, const char* where) {
  const double first = values.size() > 6 ? values[6] : 0.0;
  const double worst = values.head(6).cwiseAbs().maxCoeff();
  if (!(first > 0) || worst > 5e-2 * first) {
    std::ostringstream m;
    m << "beamModes: " << where << ": the 6 lowest eigenvalues are not rigid-body modes "
      << "(|lambda| up to " << worst << " next to the first elastic " << first << ")";
    throw std::runtime_error(m.str());
  }
}

struct Modes {
  VectorXd values;  // omega^2 (1/s^2)
  MatrixXd shapes;  // FE dofs x nm, M-normalized
  bool sparse = false;
  std::string how;  // for the description
};

// The 6 rigid-body modes (exact null space of K): translations, then small rotations about
// the body axes through the origin (u = alpha x (x, 0, 0), theta = alpha).
MatrixXd rigidModes(const BeamFeModel& fe) {
  const int nn = static_cast<int>(fe.x.size());
  MatrixXd R = MatrixXd::Zero(6 * nn, 6);
  for (int k = 0; k < nn; ++k) {
    for (int j = 0; j < 6; ++j) R(6 * k + j, j) = 1;
    R(6 * k + 2, 4) = -fe.x[k];
    R(6 * k + 1, 5) = fe.x[k];
  }
  return R;
}

// Elastic modes exactly M-orthogonal to the rigid-body modes (the mean-axis conditions): the
// round-off rigid part removed (checked small), then Rayleigh-Ritz on what is left.
void orthogonalizeToRigid(const BeamFeModel& fe, Modes& md) {
  const MatrixXd R = rigidModes(fe);
  const MatrixXd MR = fe.M * R;
  const MatrixXd G = R.transpose() * MR;
  const Eigen::LDLT<MatrixXd> ldlt(G);
  const MatrixXd C = ldlt.solve(MR.transpose() * md.shapes);
  if ((C.transpose() * G * C).diagonal().maxCoeff() > 1e-6)
    throw std::runtime_error("beamModes: the elastic modes are not orthogonal to the rigid modes");
  const EigenModes rr = rayleighRitz(fe.K, fe.M, md.shapes - R * C);
  md.values = rr.values;
  md.shapes = rr.vectors;
}

Modes freeModes(const BeamFeModel& fe, const BeamModalInput& in) {
  const EigenModes e = lowestModes(fe.K, fe.M, in.modes + 6, solveOptions(in));
  checkRigidModes(e.values, "free-free");
  Modes r;
  r.values = e.values.tail(in.modes);
  r.shapes = e.vectors.rightCols(in.modes);
  orthogonalizeToRigid(fe, r);
  r.sparse = e.sparse;
  r.how = "free-free modes";
  return r;
}

// Interior / interface partition of the FE dofs: each dof's index within its set.
struct Partition {
  std::vector<int> local;
  std::vector<char> boundary;
  int ni = 0, nb = 0;
};

// The interface: translations of the interface nodes, rotations where needed (craig_bampton.h).
Partition partition(const BeamFeModel& fe) {
  const int n = static_cast<int>(fe.K.rows());
  Partition p;
  p.boundary.assign(n, 0);
  for (int d : interfaceDofs(fe.interface_nodes, fe.interface_rotations, rigidModes(fe)))
    p.boundary[d] = 1;
  p.local.resize(n);
  for (int d = 0; d < n; ++d) p.local[d] = p.boundary[d] ? p.nb++ : p.ni++;
  return p;
}

// The interior-interior and interior-interface blocks of A.
void split(const SpMat& A, const Partition& p, SpMat& Aii, SpMat& Aib) {
  std::vector<Eigen::Triplet<double>> ii, ib;
  for (int c = 0; c < A.outerSize(); ++c)
    for (SpMat::InnerIterator it(A, c); it; ++it) {
      const int r = static_cast<int>(it.row());
      if (p.boundary[r]) continue;
      (p.boundary[c] ? ib : ii).emplace_back(p.local[r], p.local[c], it.value());
    }
  Aii.resize(p.ni, p.ni);
  Aib.resize(p.ni, p.nb);
  Aii.setFromTriplets(ii.begin(), ii.end());
  Aib.setFromTriplets(ib.begin(), ib.end());
}

// The Craig-Bampton basis (FE dofs x (nfi + interface dofs)): nfi fixed-interface normal
// modes, then one static constraint mode per interface dof (interior = -K_ii^-1 K_ib).
MatrixXd craigBamptonBasis(const BeamFeModel& fe, const Partition& p, int nfi,
                           const EigenSolveOptions& o, bool& sparse) {
  MatrixXd Ti = MatrixXd::Zero(p.ni, nfi + p.nb);
  if (p.ni > 0) {
    SpMat Kii, Kib, Mii, Mib;
    split(fe.K, p, Kii, Kib);
    split(fe.M, p, Mii, Mib);
    if (nfi > 0) {
      const EigenModes e = lowestModes(Kii, Mii, nfi, o);
      Ti.leftCols(nfi) = e.vectors;
      sparse = e.sparse;
    }
    Eigen::SimplicialLDLT<SpMat> ldlt(Kii);
    if (ldlt.info() != Eigen::Success)
      throw std::runtime_error("beamModes: the interface does not fix the beam (K_ii singular)");
    Ti.rightCols(p.nb) = -(ldlt.solve(MatrixXd(Kib)));
  }
  const int n = static_cast<int>(p.local.size());
  MatrixXd T = MatrixXd::Zero(n, nfi + p.nb);
  for (int d = 0; d < n; ++d) {
    if (p.boundary[d])
      T(d, nfi + p.local[d]) = 1;
    else
      T.row(d) = Ti.row(p.local[d]);
  }
  return T;
}

std::string stationList(const BeamFeModel& fe) {
  std::ostringstream os;
  for (size_t i = 0; i < fe.interface_nodes.size(); ++i)
    os << (i ? ", " : "") << fe.s[fe.interface_nodes[i]];
  return os.str();
}

// Craig-Bampton basis, orthonormalized by the reduced eigenproblem; rigid-body modes dropped
// and all the others kept (`modes` fixed-interface modes plus the constraint modes, less 6),
// as ADAMS keeps its orthonormalized set: the constraint modes carry the exact static
// response to interface loads, which truncating to the lowest modes would lose.
Modes craigBamptonModes(const BeamFeModel& fe, const BeamModalInput& in) {
  const Partition p = partition(fe);
  const int nfi = std::min(in.modes, p.ni);
  Modes r;
  const MatrixXd T = craigBamptonBasis(fe, p, nfi, solveOptions(in), r.sparse);
  const MatrixXd KT = fe.K * T, MT = fe.M * T;
  const MatrixXd Kr = T.transpose() * KT, Mr = T.transpose() * MT;
  const int total = static_cast<int>(T.cols()), kept = total - 6;
  const EigenModes e = lowestModes(Kr, Mr, total, solveOptions(in));
  checkRigidModes(e.values, "craig-bampton");
  r.values = e.values.tail(kept);
  r.shapes = T * e.vectors.rightCols(kept);
  orthogonalizeToRigid(fe, r);
  std::ostringstream how;
  how << "Craig-Bampton modes (interface at s = " << stationList(fe) << ": " << nfi
      << " fixed-interface + " << p.nb
      << " constraint modes, orthonormalized, rigid-body modes dropped)";
  r.how = how.str();
  return r;
}

// Shapes at xi of element e.
ModalPoint pointAt(const BeamFeModel& fe, const MatrixXd& V, int e, double xi) {
  const double Le = fe.x[e + 1] - fe.x[e];
  const Mat6x12 N = shapeMatrix(xi, Le);
  const auto Ve = V.middleRows(6 * e, 12);
  ModalPoint p;
  p.u0 = Eigen::Vector3d(fe.x[e] + xi * Le, 0, 0);
  p.Phi = N.topRows<3>() * Ve;
  p.Psi = N.bottomRows<3>() * Ve;
  return p;
}

// The mass points: the Gauss points of every element, as in the FE mass matrix.
std::vector<MassPoint> massPoints(const BeamFeModel& fe, const BeamModalInput& in,
                                  const MatrixXd& V) {
  std::vector<MassPoint> pts;
  const int ne = static_cast<int>(fe.x.size()) - 1;
  pts.reserve(4 * ne);
  const Eigen::Matrix3d J = sectionInertia(in);
  for (int e = 0; e < ne; ++e) {
    if (e % 1024 == 0) checkStop();
    const double Le = fe.x[e + 1] - fe.x[e];
    for (int g = 0; g < 4; ++g) {
      MassPoint mp;
      static_cast<ModalPoint&>(mp) = pointAt(fe, V, e, kGaussXi[g]);
      mp.m = in.rhoA * kGaussW[g] * Le;
      mp.J = kGaussW[g] * Le * J;
      pts.push_back(std::move(mp));
    }
  }
  return pts;
}

// at(s, v): the element's own shape functions at station s (v unused).
std::function<ModalPoint(double, double)> shapeField(const BeamFeModel& fe, const MatrixXd& V) {
  auto data = std::make_shared<const std::pair<BeamFeModel, MatrixXd>>(
      BeamFeModel{fe.s, fe.x, {}, {}, SpMat(), SpMat()}, V);
  return [data](double s, double) {
    if (!(s >= -kSlack && s <= 1 + kSlack))
      throw std::invalid_argument("beam mode shapes: s = " + std::to_string(s) +
                                  " is outside [0, 1]");
    const std::vector<double>& st = data->first.s;
    const double c = std::clamp(s, 0.0, 1.0);
    const int ne = static_cast<int>(st.size()) - 1;
    int e = static_cast<int>(std::upper_bound(st.begin(), st.end(), c) - st.begin()) - 1;
    e = std::clamp(e, 0, ne - 1);
    const double xi = std::clamp((c - st[e]) / (st[e + 1] - st[e]), 0.0, 1.0);
    return pointAt(data->first, data->second, e, xi);
  };
}

ModalBasis makeBasis(const BeamFeModel& fe, const BeamModalInput& in, const Modes& md) {
  ModalBasis b;
  b.frequencies_hz = md.values.cwiseMax(0.0).cwiseSqrt() / (2 * kPi);
  b.Kaa = md.values.asDiagonal();
  b.mass_points = massPoints(fe, in, md.shapes);
  for (size_t k = 0; k < fe.x.size(); ++k) {
    ModalPoint p;
    p.u0 = Eigen::Vector3d(fe.x[k], 0, 0);
    p.Phi = md.shapes.middleRows(6 * k, 3);
    p.Psi = md.shapes.middleRows(6 * k + 3, 3);
    b.nodes.push_back(std::move(p));
  }
  b.at = shapeField(fe, md.shapes);
  std::ostringstream d;
  d << md.how << " of a " << fe.x.size() - 1 << "-element Euler-Bernoulli FE beam ("
    << fe.K.rows() << " dofs, " << (md.sparse ? "sparse shift-invert Lanczos" : "dense eigensolver")
    << ")";
  if (in.mode_set == "craig-bampton" && fe.interface_nodes.empty())
    d << "; craig-bampton requested without interface stations: free-free set used";
  b.description = d.str();
  return b;
}

}  // namespace

BeamFeModel beamFeModel(const BeamModalInput& in) {
  validate(in);
  BeamFeModel fe;
  fe.s = nodeStations(in);
  interfaceNodes(in, fe);
  const int nn = static_cast<int>(fe.s.size()), n = 6 * nn;
  require(in.modes >= 1 && in.modes <= n - 6,
          "modes = " + std::to_string(in.modes) + " must be in [1, " + std::to_string(n - 6) +
              "]: the FE model has " + std::to_string(n) + " dofs, 6 of them rigid-body modes");
  for (double s : fe.s) fe.x.push_back((s - 0.5) * in.length);
  // Element matrices scattered into the global ones.
  std::vector<Eigen::Triplet<double>> kt, mt;
  kt.reserve(144 * (nn - 1));
  mt.reserve(144 * (nn - 1));
  Mat12 Ke, Me;
  for (int e = 0; e + 1 < nn; ++e) {
    if (e % 1024 == 0) checkStop();
    elementMatrices(in, fe.x[e + 1] - fe.x[e], Ke, Me);
    for (int j = 0; j < 12; ++j)
      for (int i = 0; i < 12; ++i) {
        kt.emplace_back(6 * e + i, 6 * e + j, Ke(i, j));
        mt.emplace_back(6 * e + i, 6 * e + j, Me(i, j));
      }
  }
  fe.K.resize(n, n);
  fe.M.resize(n, n);
  fe.K.setFromTriplets(kt.begin(), kt.end());
  fe.M.setFromTriplets(mt.begin(), mt.end());
  return fe;
}

ModalBasis beamModes(const BeamModalInput& in) {
  const BeamFeModel fe = beamFeModel(in);
  const bool cb = in.mode_set == "craig-bampton" && !fe.interface_nodes.empty();
  const Modes md = cb ? craigBamptonModes(fe, in) : freeModes(fe, in);
  return makeBasis(fe, in, md);
}

}  // namespace flexmbd
