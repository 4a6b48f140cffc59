// A ModalBasis from a modes file's content: candidate modes (the file's shapes, or an eigen
// solve of its matrices), rigid-body modes dropped, the lowest kept, orthonormalized with
// respect to the lumped node masses, then laid out as mass points and nodes.
#include "bodies/modal/modes_file.h"

#include "bodies/modal/solid_craig_bampton.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace flexmbd {

namespace {

constexpr double kTwoPi = 6.283185307179586476925;
// Gram-Schmidt: a mode whose part outside the lower ones has less than this fraction of its
// mass norm is a combination of them.
constexpr double kDependentRatio = 1e-8;

using Eigen::MatrixXd;
using Eigen::VectorXd;

std::string text(double v) {
  std::ostringstream out;
  out.precision(6);
  out << v;
  return out.str();
}

std::string text(const Eigen::Vector3d& p) {
  return "[" + text(p.x()) + ", " + text(p.y()) + ", " + text(p.z()) + "]";
}

[[noreturn]] void fail(const std::string& path, const std::string& message) {
  throw std::invalid_argument("modes file: " + (path.empty() ? "" : path + ": ") + message);
}

Eigen::Matrix3d inertiaOf(const spec::ModesNode& node) {
  if (!node.inertia) return Eigen::Matrix3d::Zero();
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(node.inertia->data());
}

// Modes before normalization: shapes over 6 dofs per node (ux, uy, uz, rx, ry, rz, node-major),
// in increasing order of frequency, rigid-body modes dropped.
struct Candidates {
  std::vector<double> frequency_hz;
  MatrixXd shapes;                 // 6 N x count
  std::vector<std::string> paths;  // of each candidate, for messages
  int rigid = 0;                   // rigid-body modes dropped
  std::string origin;              // for the description
};

// M X for the lumped node masses (6 dofs per node).
MatrixXd lumpedTimes(const spec::ModesData& d, const MatrixXd& X) {
  MatrixXd MX(X.rows(), X.cols());
  for (std::size_t i = 0; i < d.nodes.size(); ++i) {
    const Eigen::Index r = 6 * static_cast<Eigen::Index>(i);
    MX.middleRows(r, 3) = d.nodes[i].mass * X.middleRows(r, 3);
    MX.middleRows(r + 3, 3) = inertiaOf(d.nodes[i]) * X.middleRows(r + 3, 3);
  }
  return MX;
}

void checkRigidCount(int rigid, const std::string& path) {
  if (rigid > 6) {
    fail(path, std::to_string(rigid) +
                   " rigid-body (zero-frequency) modes, at most 6: the model is a mechanism or "
                   "has nodes that are not connected");
  }
}

// The file's modes, sorted by frequency (stable), rigid-body modes dropped.
Candidates fromShapes(const spec::ModesData& d) {
  const std::size_t N = d.nodes.size();
  double highest = 0.0;
  for (const auto& mode : d.modes) {
    if (mode.shape.size() != N) {
      fail(mode.path + ".shape",
           std::to_string(mode.shape.size()) + " entries for " + std::to_string(N) + " nodes");
    }
    highest = std::max(highest, mode.frequency_hz);
  }
  std::vector<std::size_t> order(d.modes.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&d](std::size_t a, std::size_t b) {
    return d.modes[a].frequency_hz < d.modes[b].frequency_hz;
  });
  Candidates c;
  c.origin = "the file's mode shapes and frequencies";
  c.shapes.resize(6 * static_cast<Eigen::Index>(N), 0);
  for (std::size_t k : order) {
    const auto& mode = d.modes[k];
    if (mode.frequency_hz <= kRigidModeFrequencyRatio * highest) {
      ++c.rigid;
      continue;
    }
    c.shapes.conservativeResize(Eigen::NoChange, c.shapes.cols() + 1);
    for (std::size_t i = 0; i < N; ++i) {
      for (std::size_t j = 0; j < 6; ++j)
        c.shapes(static_cast<Eigen::Index>(6 * i + j), c.shapes.cols() - 1) = mode.shape[i][j];
    }
    c.frequency_hz.push_back(mode.frequency_hz);
    c.paths.push_back(mode.path);
  }
  checkRigidCount(c.rigid, "modes");
  return c;
}

MatrixXd denseOf(const spec::DofMatrix& m, int n) {
  if (m.size != n || m.values.size() != static_cast<std::size_t>(n) * static_cast<std::size_t>(n))
    fail(m.path, "is not " + std::to_string(n) + " x " + std::to_string(n));
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      m.values.data(), n, n);
}

// The mass matrix over the file's dofs: the file's, else the lumped node masses.
MatrixXd massMatrix(const spec::ModesData& d, int n, int per_node) {
  if (d.mass_matrix) return denseOf(*d.mass_matrix, n);
  MatrixXd M = MatrixXd::Zero(n, n);
  for (std::size_t i = 0; i < d.nodes.size(); ++i) {
    const Eigen::Index r = per_node * static_cast<Eigen::Index>(i);
    M.block(r, r, 3, 3).diagonal().setConstant(d.nodes[i].mass);
    if (per_node == 6) M.block(r + 3, r + 3, 3, 3) = inertiaOf(d.nodes[i]);
  }
  return M;
}

// Rows (and columns) of `A` at `rows` x `cols`.
MatrixXd pick(const MatrixXd& A, const std::vector<Eigen::Index>& rows,
              const std::vector<Eigen::Index>& cols) {
  MatrixXd B(rows.size(), cols.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t j = 0; j < cols.size(); ++j) B(i, j) = A(rows[i], cols[j]);
  }
  return B;
}

// Generalized eigenproblem K x = lambda M x over the dofs with mass (index list `a`), the dofs
// without mass (`z`) condensed statically: x_z = -K_zz^-1 K_za x_a. Returns the eigenvalues
// (ascending) and the eigenvectors over all dofs.
std::pair<VectorXd, MatrixXd> solveCondensed(const MatrixXd& K, const MatrixXd& M,
                                             const std::vector<Eigen::Index>& a,
                                             const std::vector<Eigen::Index>& z,
                                             const std::string& kpath, const std::string& mpath) {
  MatrixXd Kaa = pick(K, a, a);
  MatrixXd recover = MatrixXd::Zero(z.size(), a.size());
  if (!z.empty()) {
    const Eigen::LLT<MatrixXd> Kzz(pick(K, z, z));
    if (Kzz.info() != Eigen::Success) {
      fail(kpath, "the " + std::to_string(z.size()) +
                      " dofs without mass are not restrained by the stiffness (its block over "
                      "them is not positive definite): give them mass or remove them");
    }
    recover = -Kzz.solve(pick(K, z, a));
    Kaa += pick(K, a, z) * recover;
  }
  const MatrixXd Maa = pick(M, a, a);
  if (Eigen::LLT<MatrixXd>(Maa).info() != Eigen::Success)
    fail(mpath, "is not positive definite on the dofs that have mass");
  const Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> solver(0.5 * (Kaa + Kaa.transpose()),
                                                                  Maa);
  if (solver.info() != Eigen::Success) fail(kpath, "the eigen solve did not converge");
  MatrixXd X(K.rows(), a.size());
  const MatrixXd Xz = recover * solver.eigenvectors();
  for (std::size_t i = 0; i < a.size(); ++i) X.row(a[i]) = solver.eigenvectors().row(i);
  for (std::size_t i = 0; i < z.size(); ++i) X.row(z[i]) = Xz.row(i);
  return {solver.eigenvalues(), X};
}

// Dof count per node of the file's matrices (3 or 6).
int dofsPerNode(const spec::ModesData& d) {
  const int N = static_cast<int>(d.nodes.size());
  const int n = d.stiffness->size;
  if (n != 3 * N && n != 6 * N) {
    fail(d.stiffness->path, "has " + std::to_string(n) + " rows, not 3 or 6 per node (" +
                                std::to_string(N) + " nodes)");
  }
  return n / N;
}

// Shapes over the file's dofs (3 or 6 per node) widened to 6 per node.
MatrixXd widen(const MatrixXd& X, int per_node) {
  if (per_node == 6) return X;
  MatrixXd W = MatrixXd::Zero(2 * X.rows(), X.cols());
  for (Eigen::Index i = 0; i < X.rows() / 3; ++i) W.middleRows(6 * i, 3) = X.middleRows(3 * i, 3);
  return W;
}

// Shapes over 6 dofs per node narrowed to the file's dofs.
MatrixXd narrow(const MatrixXd& W, int per_node) {
  if (per_node == 6) return W;
  MatrixXd X(W.rows() / 2, W.cols());
  for (Eigen::Index i = 0; i < X.rows() / 3; ++i) X.middleRows(3 * i, 3) = W.middleRows(6 * i, 3);
  return X;
}

// Index of the first component of `x` within round-off of the largest magnitude (so that the
// sign chosen does not depend on round-off between equal components).
Eigen::Index largestComponent(const VectorXd& x) {
  const double top = x.cwiseAbs().maxCoeff();
  Eigen::Index i = 0;
  while (std::abs(x(i)) < (1.0 - 1e-6) * top) ++i;
  return i;
}

// The eigenmodes of the file's matrices, rigid-body modes dropped, each with its largest
// component positive.
Candidates fromMatrices(const spec::ModesData& d) {
  const int per_node = dofsPerNode(d);
  const int n = d.stiffness->size;
  const MatrixXd K = denseOf(*d.stiffness, n);
  const MatrixXd M = massMatrix(d, n, per_node);
  const std::string mpath = d.mass_matrix ? d.mass_matrix->path : "nodes (lumped masses)";
  // Dofs whose row of M is zero carry no mass: condensed.
  std::vector<Eigen::Index> a, z;
  for (Eigen::Index i = 0; i < n; ++i) (M.row(i).cwiseAbs().maxCoeff() > 0.0 ? a : z).push_back(i);
  if (a.empty()) fail(mpath, "no dof has mass");
  const auto [lambda, X] = solveCondensed(K, M, a, z, d.stiffness->path, mpath);
  // Rigid-body modes: eigenvalues at most ratio^2 of the largest; below minus that, K is
  // not positive semidefinite.
  const double largest = lambda.cwiseAbs().maxCoeff();
  const double zero = kRigidModeFrequencyRatio * kRigidModeFrequencyRatio * largest;
  Candidates c;
  c.origin = "the file's stiffness and " +
             std::string(d.mass_matrix ? "mass matrix" : "lumped node masses") + " (" +
             std::to_string(n) + " dofs" +
             (z.empty() ? "" : ", " + std::to_string(z.size()) + " without mass condensed") + ")";
  c.shapes.resize(6 * static_cast<Eigen::Index>(d.nodes.size()), 0);
  for (Eigen::Index k = 0; k < lambda.size(); ++k) {
    if (lambda(k) < -zero) {
      fail(d.stiffness->path, "is not positive semidefinite (eigenvalue " + text(lambda(k)) +
                                  ", largest " + text(largest) + ")");
    }
    if (lambda(k) <= zero) {
      ++c.rigid;
      continue;
    }
    VectorXd x = widen(X.col(k), per_node);
    if (x(largestComponent(x)) < 0.0) x = -x;
    c.shapes.conservativeResize(Eigen::NoChange, c.shapes.cols() + 1);
    c.shapes.col(c.shapes.cols() - 1) = x;
    c.frequency_hz.push_back(std::sqrt(lambda(k)) / kTwoPi);
    c.paths.push_back(d.stiffness->path + " (mode " + std::to_string(c.paths.size() + 1) + ")");
  }
  checkRigidCount(c.rigid, d.stiffness->path);
  return c;
}

// Mass-weighted Gram-Schmidt (modified, two passes) of the columns of X in order, with respect
// to the lumped node masses. Returns the largest coupling of the input and the pair it is at.
struct Coupling {
  double value = 0.0;
  int i = 0, j = 0;
};

Coupling orthonormalize(const spec::ModesData& d, MatrixXd& X,
                        const std::vector<std::string>& paths) {
  const MatrixXd G = X.transpose() * lumpedTimes(d, X);
  Coupling coupling;
  for (int k = 0; k < X.cols(); ++k) {
    if (!(G(k, k) > 0.0))
      fail(paths[k], "has no modal mass: it moves only nodes or dofs without mass");
    for (int j = 0; j < k; ++j) {
      const double c = std::abs(G(j, k)) / std::sqrt(G(j, j) * G(k, k));
      if (c > coupling.value) coupling = {c, j, k};
    }
  }
  // MQ: M times the columns already orthonormalized (q_j^T M x = (M q_j)^T x).
  MatrixXd MQ(X.rows(), X.cols());
  for (int k = 0; k < X.cols(); ++k) {
    for (int pass = 0; pass < 2; ++pass) {
      for (int j = 0; j < k; ++j) X.col(k) -= MQ.col(j).dot(X.col(k)) * X.col(j);
    }
    MQ.col(k) = lumpedTimes(d, X.col(k));
    const double norm2 = X.col(k).dot(MQ.col(k));
    if (!(norm2 > kDependentRatio * kDependentRatio * G(k, k)))
      fail(paths[k], "is (nearly) a combination of lower modes");
    X.col(k) /= std::sqrt(norm2);
    MQ.col(k) /= std::sqrt(norm2);
  }
  return coupling;
}

std::string describe(const spec::ModesData& d, const Candidates& c, int modes,
                     const Coupling& coupling) {
  std::string s = "modes file: " + std::to_string(modes) + " lowest of " +
                  std::to_string(c.frequency_hz.size()) + " elastic modes of " + c.origin + ", " +
                  std::to_string(d.nodes.size()) + " nodes";
  if (c.rigid > 0) s += "; " + std::to_string(c.rigid) + " rigid-body modes dropped";
  if (coupling.value > kModeCouplingTolerance) {
    s += "; the shapes were not orthogonal with respect to the node masses (coupling " +
         text(coupling.value) + " between " + c.paths[coupling.i] + " and " + c.paths[coupling.j] +
         "): orthonormalized in order of frequency";
  }
  s += "; unit modal mass with respect to the node masses";
  if (d.solid) {
    s += "; a solid mesh (no rotational dofs): a point's rotation is the least-squares rigid "
         "rotation of the nodes of its cross-section";
  }
  if (!d.description.empty()) s += "; " + d.description;
  return s;
}

// Rotates the shapes X within their span so that Kaa becomes diagonal (Rayleigh-Ritz with
// the node masses, X having unit modal mass with respect to them); sets Kaa and
// frequencies_hz and returns what the description adds (`mass` names the other program's
// mass the previous frequencies were for).
std::string ritzRotate(const MatrixXd& Kaa, const std::string& mass, MatrixXd& X,
                       ModalBasis& basis) {
  const Eigen::SelfAdjointEigenSolver<MatrixXd> ritz(0.5 * (Kaa + Kaa.transpose()));
  X = X * ritz.eigenvectors();
  for (Eigen::Index k = 0; k < X.cols(); ++k) {
    if (X(largestComponent(X.col(k)), k) < 0.0) X.col(k) = -X.col(k);
  }
  basis.Kaa = ritz.eigenvalues().cwiseMax(0.0).asDiagonal();
  const double file_hz = basis.frequencies_hz(0);
  basis.frequencies_hz = ritz.eigenvalues().cwiseMax(0.0).cwiseSqrt() / kTwoPi;
  return "; shapes and frequencies by Rayleigh-Ritz with the node masses over the span of "
         "the kept modes (lowest " +
         text(basis.frequencies_hz(0)) + " Hz; " + text(file_hz) + " Hz with " + mass + ")";
}

// Kaa = X^T K X over the file's dofs. With the file's own mass matrix, the kept shapes are
// then rotated within their span to make Kaa diagonal (Rayleigh-Ritz with the node masses), so
// that frequencies_hz are those of the body. Returns what the description adds.
std::string modalStiffness(const spec::ModesData& d, MatrixXd& X, ModalBasis& basis) {
  const int per_node = dofsPerNode(d);
  const MatrixXd Xf = narrow(X, per_node);
  const MatrixXd Kaa = Xf.transpose() * denseOf(*d.stiffness, d.stiffness->size) * Xf;
  basis.Kaa = 0.5 * (Kaa + Kaa.transpose());
  if (!d.mass_matrix || X.cols() == 0) return "";
  return ritzRotate(Kaa, d.mass_matrix->path, X, basis);
}

// Mass points and nodes from the final shapes (6 dofs per node).
void layOut(const spec::ModesData& d, const MatrixXd& X, ModalBasis& basis) {
  const Eigen::Index nm = X.cols();
  for (std::size_t i = 0; i < d.nodes.size(); ++i) {
    const auto& node = d.nodes[i];
    MassPoint point;
    point.u0 = Eigen::Vector3d(node.position[0], node.position[1], node.position[2]);
    point.Phi = X.block(6 * static_cast<Eigen::Index>(i), 0, 3, nm);
    point.Psi = X.block(6 * static_cast<Eigen::Index>(i) + 3, 0, 3, nm);
    point.m = node.mass;
    point.J = inertiaOf(node);
    basis.nodes.push_back(point);
    basis.mass_points.push_back(std::move(point));
  }
}

// The rotation (rad per modal coordinate, 3 x nm) of the cross-section of a solid beam mesh
// through `p`: the least-squares rigid rotation of the nodes whose x is that of p (within
// `tolerance`), equally weighted, about their centroid, as CalculiX's *DISTRIBUTING COUPLING
// would give: theta minimizing sum |Phi_i a - t - theta x r_i|^2, i.e.
// sum (|r_i|^2 I - r_i r_i^T) theta = sum r_i x (Phi_i a).
MatrixXd sectionRotation(const std::vector<ModalPoint>& nodes, const Eigen::Vector3d& p,
                         double tolerance, const std::string& where) {
  std::vector<const ModalPoint*> section;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& n : nodes) {
    if (std::abs(n.u0.x() - p.x()) <= tolerance) {
      section.push_back(&n);
      centroid += n.u0;
    }
  }
  centroid /= static_cast<double>(section.size());
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  MatrixXd B = MatrixXd::Zero(3, nodes.front().Phi.cols());
  for (const ModalPoint* n : section) {
    const Eigen::Vector3d r = n->u0 - centroid;
    A += r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose();
    Eigen::Matrix3d cross;
    cross << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
    B += cross * n->Phi;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> e(A);
  if (!(e.eigenvalues()(0) > 1e-6 * e.eigenvalues()(2))) {
    fail("", "the section at " + where + " has " + std::to_string(section.size()) +
                 " nodes on a line or fewer: its rotation is not defined (a solid mesh's "
                 "section needs nodes spread over it)");
  }
  return A.ldlt().solve(B);
}

// The nearest node to materialPoint(s, v), within the tolerance; on a solid mesh with the
// rotation of its cross-section (sectionRotation).
struct NodeLookup {
  std::vector<ModalPoint> nodes;
  std::vector<std::string> paths;
  std::function<Eigen::Vector3d(double, double)> materialPoint;
  double tolerance = 0.0;  // m
  bool solid = false;

  ModalPoint operator()(double s, double v) const {
    // (s, v) is not range-checked: beams pass any v, and a point outside the body is far
    // from every node.
    const std::string where = "s = " + text(s) + ", v = " + text(v);
    const Eigen::Vector3d p = materialPoint(s, v);
    std::size_t best = 0;
    double distance = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const double di = (nodes[i].u0 - p).norm();
      if (di < distance) {
        distance = di;
        best = i;
      }
    }
    if (!(distance <= tolerance)) {
      fail("", "no node at " + where + " (body-frame point " + text(p) + " m): the nearest, " +
                   paths[best] + " at " + text(nodes[best].u0) + " m, is " + text(distance) +
                   " m away (tolerance " + text(tolerance) + " m)");
    }
    ModalPoint point = nodes[best];
    if (solid && point.Phi.cols() > 0) point.Psi = sectionRotation(nodes, point.u0, tolerance, where);
    return point;
  }
};

std::shared_ptr<const NodeLookup> lookup(const spec::ModesData& d, const ModalBasis& basis,
                                         std::function<Eigen::Vector3d(double, double)> f) {
  auto table = std::make_shared<NodeLookup>();
  table->nodes = basis.nodes;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const auto& node : basis.nodes) {
    lo = lo.cwiseMin(node.u0);
    hi = hi.cwiseMax(node.u0);
  }
  for (const auto& node : d.nodes) table->paths.push_back(node.path);
  table->materialPoint = std::move(f);
  table->tolerance = kNodeMatchTolerance * (hi - lo).norm();
  table->solid = d.solid;
  return table;
}

// The size of the body: the diagonal of the nodes' bounding box (m).
double bodySize(const spec::ModesData& d) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const auto& node : d.nodes) {
    const Eigen::Vector3d p(node.position[0], node.position[1], node.position[2]);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

// Craig-Bampton candidates of a solid mesh's matrices (solid_craig_bampton.h), at the
// distinct stations of the attachments.
Candidates fromSolidCraigBampton(const spec::ModesData& d, int modes,
                                 const std::function<Eigen::Vector3d(double, double)>& point,
                                 const ModesFileOptions& o) {
  if (!point) fail("", "craig-bampton needs the body's geometry");
  const double tolerance = kNodeMatchTolerance * bodySize(d);
  std::vector<SolidInterface> interfaces;
  for (std::size_t i = 0; i < o.interface_s.size(); ++i) {
    const Eigen::Vector3d p = point(o.interface_s[i], -1);
    const bool rotations = i >= o.interface_rotations.size() || o.interface_rotations[i];
    bool merged = false;
    for (auto& f : interfaces) {
      if ((f.point - p).norm() <= tolerance) f.rotations = f.rotations || rotations, merged = true;
    }
    if (!merged) interfaces.push_back({p, rotations});
  }
  const SolidModes m = solidCraigBampton(d, interfaces, modes, tolerance);
  Candidates c;
  c.origin = m.how;
  c.rigid = 6;
  c.shapes = widen(m.shapes, 3);
  for (Eigen::Index k = 0; k < m.frequencies_hz.size(); ++k) {
    c.frequency_hz.push_back(m.frequencies_hz(k));
    c.paths.push_back("craig-bampton mode " + std::to_string(k + 1));
  }
  return c;
}

// Kaa = X^T K X over a solid mesh's translations, then Rayleigh-Ritz.
std::string solidModalStiffness(const spec::ModesData& d, MatrixXd& X, ModalBasis& basis) {
  const spec::SparseDofMatrix& A = *d.solid_stiffness;
  const MatrixXd Xt = narrow(X, 3);
  MatrixXd KX = MatrixXd::Zero(Xt.rows(), Xt.cols());
  for (std::size_t k = 0; k < A.values.size(); ++k) {
    KX.row(A.rows[k]) += A.values[k] * Xt.row(A.columns[k]);
    if (A.rows[k] != A.columns[k]) KX.row(A.columns[k]) += A.values[k] * Xt.row(A.rows[k]);
  }
  return ritzRotate(Xt.transpose() * KX, d.solid_mass->path, X, basis);
}

// Shapes of unit modal mass for the other program's mass (Phi^T K Phi = diag(w^2)), X = Phi G
// after orthonormalization: Kaa = G^T diag(w^2) G, then Rayleigh-Ritz.
std::string normalizedModalStiffness(const spec::ModesData& d, const MatrixXd& Phi,
                                     MatrixXd& X, ModalBasis& basis) {
  const MatrixXd MPhi = lumpedTimes(d, Phi);
  const MatrixXd G = (Phi.transpose() * MPhi).ldlt().solve(MPhi.transpose() * X);
  const VectorXd w2 = (kTwoPi * basis.frequencies_hz).array().square();
  return ritzRotate(G.transpose() * w2.asDiagonal() * G, "the file's mass matrix", X, basis);
}

// The basis without `at`.
ModalBasis buildBasis(const spec::ModesData& d, int modes,
                      const std::function<Eigen::Vector3d(double, double)>& point,
                      const ModesFileOptions& o) {
  if (modes < 0) fail("", "the number of modes must be >= 0, not " + std::to_string(modes));
  if (d.nodes.empty()) fail("nodes", "no nodes");
  if (o.mode_set != "free" && o.mode_set != "craig-bampton")
    fail("", "mode_set must be \"free\" or \"craig-bampton\", not \"" + o.mode_set + "\"");
  // Candidate modes, in increasing order of frequency.
  const bool cb = o.mode_set == "craig-bampton" && d.solid;
  Candidates c = cb ? fromSolidCraigBampton(d, modes, point, o)
                    : d.hasMatrices() ? fromMatrices(d) : fromShapes(d);
  if (cb) modes = static_cast<int>(c.frequency_hz.size());  // all of them are kept
  const int available = static_cast<int>(c.frequency_hz.size());
  if (available < modes) {
    fail("", "the file has " + std::to_string(available) + " elastic modes (" +
                 std::to_string(c.rigid) + " rigid-body modes dropped), fewer than the " +
                 std::to_string(modes) + " asked for");
  }
  // The lowest, orthonormalized with respect to the node masses.
  MatrixXd X = c.shapes.leftCols(modes);
  const Coupling coupling = orthonormalize(d, X, c.paths);
  // Their stiffness, and the frequencies the body will have.
  ModalBasis basis;
  basis.frequencies_hz = Eigen::Map<const VectorXd>(c.frequency_hz.data(), modes);
  std::string ritz;
  if (cb || (d.solid_stiffness && modes > 0)) {
    ritz = solidModalStiffness(d, X, basis);
  } else if (d.mass_normalized && modes > 0) {
    ritz = normalizedModalStiffness(d, c.shapes.leftCols(modes), X, basis);
  } else if (d.hasMatrices()) {
    ritz = modalStiffness(d, X, basis);
  } else {
    basis.Kaa = (kTwoPi * basis.frequencies_hz).array().square().matrix().asDiagonal();
  }
  layOut(d, X, basis);
  basis.description = describe(d, c, modes, coupling) + ritz;
  if (o.mode_set == "craig-bampton" && !cb)
    basis.description += "; mode_set craig-bampton is computed for solid meshes with their "
                         "matrices only: this file's free modes are used";
  basis.at = [](double, double) -> ModalPoint {
    throw std::logic_error(
        "modes file: at(s, v) needs the body's geometry (basisFromModesData with a "
        "materialPoint)");
  };
  return basis;
}

}  // namespace

ModalBasis basisFromModesData(const spec::ModesData& d, int modes) {
  return buildBasis(d, modes, nullptr, ModesFileOptions{});
}

ModalBasis basisFromModesData(const spec::ModesData& d, int modes,
                              std::function<Eigen::Vector3d(double s, double v)> materialPoint) {
  return basisFromModesData(d, modes, std::move(materialPoint), ModesFileOptions{});
}

ModalBasis basisFromModesData(const spec::ModesData& d, int modes,
                              std::function<Eigen::Vector3d(double s, double v)> materialPoint,
                              const ModesFileOptions& options) {
  ModalBasis basis = buildBasis(d, modes, materialPoint, options);
  if (materialPoint) {
    auto table = lookup(d, basis, std::move(materialPoint));
    basis.at = [table](double s, double v) { return (*table)(s, v); };
  }
  return basis;
}

}  // namespace flexmbd
