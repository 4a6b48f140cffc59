// Craig-Bampton on a solid mesh: interface sections by a change of variables (u = S x, x =
// node translations and, per section, its least-squares rotation in place of 3 of them; the
// sections stay deformable), then the usual partition into interior and interface dofs of x,
// fixed-interface modes, constraint modes, reduction.
#include "bodies/modal/solid_craig_bampton.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "bodies/modal/craig_bampton.h"
#include "bodies/modal/eigen_modes.h"

namespace flexmbd {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using SpMat = Eigen::SparseMatrix<double>;
using Triplet = Eigen::Triplet<double>;

constexpr double kTwoPi = 6.283185307179586476925;
// The 6 lowest eigenvalues of the reduced problem are rigid-body modes when the sixth is at
// most this fraction of the seventh (round-off of the constraint modes' stiffness, which can
// be 1e8 times the first elastic eigenvalue, leaves them at ~1e-8 of it).
constexpr double kRigidRatio = 1e-3;

[[noreturn]] void fail(const std::string& message) {
  throw std::invalid_argument("modes file: craig-bampton: " + message);
}

Eigen::Vector3d positionOf(const spec::ModesNode& n) {
  return Eigen::Vector3d(n.position[0], n.position[1], n.position[2]);
}

// Both triangles of a matrix stored as one.
SpMat full(const spec::SparseDofMatrix& A) {
  std::vector<Triplet> t;
  t.reserve(2 * A.values.size());
  for (std::size_t k = 0; k < A.values.size(); ++k) {
    t.emplace_back(A.rows[k], A.columns[k], A.values[k]);
    if (A.rows[k] != A.columns[k]) t.emplace_back(A.columns[k], A.rows[k], A.values[k]);
  }
  SpMat S(A.size, A.size);
  S.setFromTriplets(t.begin(), t.end());
  return S;
}

// u = S x, a change of coordinates (no constraint, S is square and invertible): x = the node
// translations but 3 per section, in node order, then the rotation theta of every section
// (its least-squares rigid rotation, the 3 dofs it replaces follow from it and the others).
struct SectionCoordinates {
  SpMat S;
  std::vector<int> translation;    // per section: the column of its node's ux (uy, uz follow)
  std::vector<int> rotation;       // per section: the column of theta_x (y, z follow)
  std::vector<int> section_nodes;  // per section, its node count
};

// The nodes of each section (those whose x is the point's), checked: at least 3 not on a
// line, no node in two sections; `node` gets the node at the point.
std::vector<std::vector<int>> sectionNodes(const spec::ModesData& d,
                                           const std::vector<SolidInterface>& interfaces,
                                           double tolerance, std::vector<int>& node) {
  std::vector<std::vector<int>> sections(interfaces.size());
  std::vector<int> owner(d.nodes.size(), -1);
  for (std::size_t s = 0; s < interfaces.size(); ++s) {
    const Eigen::Vector3d& p = interfaces[s].point;
    const std::string where = "the section at x = " + std::to_string(p.x()) + " m";
    Eigen::Matrix3d spread = Eigen::Matrix3d::Zero();
    node.push_back(-1);
    for (std::size_t i = 0; i < d.nodes.size(); ++i) {
      const Eigen::Vector3d r = positionOf(d.nodes[i]) - p;
      if (std::abs(r.x()) > tolerance) continue;
      if (owner[i] >= 0) fail(where + " and another share " + d.nodes[i].path);
      owner[i] = static_cast<int>(s);
      sections[s].push_back(static_cast<int>(i));
      spread += r * r.transpose();
      if (r.norm() <= tolerance) node.back() = static_cast<int>(i);
    }
    if (node.back() < 0) fail(where + " has no node at the attachment point on the axis");
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> e(spread);
    if (sections[s].size() < 3 || !(e.eigenvalues()(1) > 1e-6 * e.eigenvalues()(2)))
      fail(where + " has " + std::to_string(sections[s].size()) +
           " nodes, fewer than 3 not on a line");
  }
  return sections;
}

// theta = B u_section: the least-squares rigid rotation of the section's nodes about their
// centroid (modes_file.cpp's sectionRotation), 3 x 3 n.
MatrixXd rotationOperator(const spec::ModesData& d, const std::vector<int>& nodes) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int i : nodes) c += positionOf(d.nodes[i]);
  c /= static_cast<double>(nodes.size());
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  MatrixXd B(3, 3 * nodes.size());
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    const Eigen::Vector3d r = positionOf(d.nodes[nodes[k]]) - c;
    A += r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose();
    Eigen::Matrix3d cross;
    cross << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
    B.middleCols<3>(3 * k) = cross;
  }
  return A.inverse() * B;
}

// One section's 3 dofs replaced by theta: those of the other nodes (not the one at the point,
// whose translations stay) on which theta depends most independently (pivoted QR).
std::vector<int> replacedDofs(const MatrixXd& B, const std::vector<int>& nodes, int node) {
  std::vector<int> candidates;  // columns of B
  for (std::size_t k = 0; k < nodes.size(); ++k)
    if (nodes[k] != node)
      for (int j = 0; j < 3; ++j) candidates.push_back(3 * static_cast<int>(k) + j);
  MatrixXd Bc(3, candidates.size());
  for (std::size_t k = 0; k < candidates.size(); ++k) Bc.col(k) = B.col(candidates[k]);
  const Eigen::ColPivHouseholderQR<MatrixXd> qr(Bc);
  std::vector<int> replaced;
  for (int j = 0; j < 3; ++j) replaced.push_back(candidates[qr.colsPermutation().indices()(j)]);
  return replaced;
}

SectionCoordinates sectionCoordinates(const spec::ModesData& d,
                                      const std::vector<SolidInterface>& interfaces,
                                      double tolerance) {
  std::vector<int> node;
  const auto sections = sectionNodes(d, interfaces, tolerance, node);
  const int n = 3 * static_cast<int>(d.nodes.size()), ns = static_cast<int>(sections.size());
  // Per section: theta = B u_s; the replaced dofs D (global), and u_D = C_D^-1 (theta - B_I u_I).
  std::vector<MatrixXd> B(ns);
  std::vector<std::vector<int>> replaced(ns);
  std::vector<int> column(n, 0);
  for (int s = 0; s < ns; ++s) {
    B[s] = rotationOperator(d, sections[s]);
    for (int k : replacedDofs(B[s], sections[s], node[s]))
      replaced[s].push_back(k), column[3 * sections[s][k / 3] + k % 3] = -1;
  }
  int next = 0;
  for (int& c : column) c = c < 0 ? -1 : next++;
  SectionCoordinates r;
  std::vector<Triplet> t;
  for (int dof = 0; dof < n; ++dof)
    if (column[dof] >= 0) t.emplace_back(dof, column[dof], 1.0);
  for (int s = 0; s < ns; ++s) {
    const int theta = next + 3 * s;
    MatrixXd CD(3, 3);
    for (int j = 0; j < 3; ++j) CD.col(j) = B[s].col(replaced[s][j]);
    const Eigen::FullPivLU<MatrixXd> lu(CD);
    if (!lu.isInvertible()) fail("a section's rotation does not depend on its nodes' motion");
    const MatrixXd inv = lu.inverse(), coupling = inv * B[s];
    for (int j = 0; j < 3; ++j) {
      const int row = 3 * sections[s][replaced[s][j] / 3] + replaced[s][j] % 3;
      for (int k = 0; k < 3; ++k) t.emplace_back(row, theta + k, inv(j, k));
      for (int k = 0; k < coupling.cols(); ++k) {
        const int dof = 3 * sections[s][k / 3] + k % 3;
        if (column[dof] >= 0 && coupling(j, k) != 0.0) t.emplace_back(row, column[dof], -coupling(j, k));
      }
    }
    r.translation.push_back(column[3 * node[s]]);
    r.rotation.push_back(theta);
    r.section_nodes.push_back(static_cast<int>(sections[s].size()));
  }
  r.S.resize(n, n);
  r.S.setFromTriplets(t.begin(), t.end());
  return r;
}

// The interface dofs among x (craig_bampton.h on the stations' 6 dofs: the node's
// translations and the section's rotation, whose rigid-body modes are those of the points).
std::vector<char> interfaceOf(const SectionCoordinates& r,
                              const std::vector<SolidInterface>& interfaces) {
  const int ns = static_cast<int>(interfaces.size());
  MatrixXd R = MatrixXd::Zero(6 * ns, 6);
  std::vector<int> nodes;
  std::vector<char> rotations;
  for (int s = 0; s < ns; ++s) {
    const Eigen::Vector3d& p = interfaces[s].point;
    for (int j = 0; j < 6; ++j) R(6 * s + j, j) = 1;
    // Turning about e_j moves the point by e_j x p.
    for (int j = 0; j < 3; ++j) R.block<3, 1>(6 * s, 3 + j) = Eigen::Vector3d::Unit(j).cross(p);
    nodes.push_back(s);
    rotations.push_back(interfaces[s].rotations ? 1 : 0);
  }
  std::vector<char> boundary(r.S.cols(), 0);
  for (int dof : interfaceDofs(nodes, rotations, R)) {
    const int s = dof / 6, k = dof % 6;
    boundary[k < 3 ? r.translation[s] + k : r.rotation[s] + k - 3] = 1;
  }
  return boundary;
}

// The blocks of A over interior x interior and interior x interface.
void split(const SpMat& A, const std::vector<char>& boundary, const std::vector<int>& local,
           int ni, int nb, SpMat& Aii, SpMat& Aib) {
  std::vector<Triplet> ii, ib;
  for (int c = 0; c < A.outerSize(); ++c)
    for (SpMat::InnerIterator it(A, c); it; ++it) {
      const auto row = it.row();
      if (boundary[row]) continue;
      (boundary[c] ? ib : ii).emplace_back(local[row], local[c], it.value());
    }
  Aii.resize(ni, ni);
  Aib.resize(ni, nb);
  Aii.setFromTriplets(ii.begin(), ii.end());
  Aib.setFromTriplets(ib.begin(), ib.end());
}

}  // namespace

SolidModes solidCraigBampton(const spec::ModesData& d, const std::vector<SolidInterface>& interfaces,
                             int fixed_interface, double tolerance) {
  if (!d.solid_stiffness || !d.solid_mass)
    fail("needs the mesh's stiffness and mass matrices (for CalculiX: a step "
         "*FREQUENCY, SOLVER=MATRIXSTORAGE writes job.sti, job.mas and job.dof beside the .frd)");
  if (interfaces.empty()) fail("no interface stations");
  // Section coordinates: K and M over x.
  const SectionCoordinates r = sectionCoordinates(d, interfaces, tolerance);
  const SpMat K = SpMat(r.S.transpose() * full(*d.solid_stiffness) * r.S);
  const SpMat M = SpMat(r.S.transpose() * full(*d.solid_mass) * r.S);
  // Interior and interface dofs of x.
  const std::vector<char> boundary = interfaceOf(r, interfaces);
  std::vector<int> local(boundary.size());
  int ni = 0, nb = 0;
  for (std::size_t k = 0; k < boundary.size(); ++k) local[k] = boundary[k] ? nb++ : ni++;
  SpMat Kii, Kib, Mii, Mib;
  split(K, boundary, local, ni, nb, Kii, Kib);
  split(M, boundary, local, ni, nb, Mii, Mib);
  // Fixed-interface modes and constraint modes (interior = -K_ii^-1 K_ib).
  const int nfi = std::min(fixed_interface, ni);
  MatrixXd Ti = MatrixXd::Zero(ni, nfi + nb);
  Eigen::SimplicialLDLT<SpMat> ldlt(Kii);
  if (ldlt.info() != Eigen::Success) fail("the interface does not hold the mesh (K_ii singular)");
  if (nfi > 0) Ti.leftCols(nfi) = lowestModes(Kii, Mii, nfi).vectors;
  Ti.rightCols(nb) = -ldlt.solve(MatrixXd(Kib));
  MatrixXd T = MatrixXd::Zero(K.rows(), nfi + nb);
  for (std::size_t k = 0; k < boundary.size(); ++k) {
    if (boundary[k])
      T(k, nfi + local[k]) = 1;
    else
      T.row(k) = Ti.row(local[k]);
  }
  // The reduced eigenproblem: rigid-body modes dropped, all the others kept.
  const MatrixXd Kr = T.transpose() * (K * T), Mr = T.transpose() * (M * T);
  const int total = static_cast<int>(T.cols());
  if (total <= 6) fail("the interface has too few dofs for an elastic mode");
  const EigenModes e = lowestModes(Kr, Mr, total);
  if (!(e.values(5) <= kRigidRatio * e.values(6)))
    fail("the 6 lowest eigenvalues of the reduced problem are not rigid-body modes");
  SolidModes out;
  out.frequencies_hz = e.values.tail(total - 6).cwiseMax(0.0).cwiseSqrt() / kTwoPi;
  out.shapes = r.S * (T * e.vectors.rightCols(total - 6));
  std::ostringstream how;
  how << "Craig-Bampton modes of " << d.solid_stiffness->path << " and " << d.solid_mass->path
      << " (interface at the nodes on the axis at x =";
  for (std::size_t s = 0; s < interfaces.size(); ++s)
    how << (s ? ", " : " ") << interfaces[s].point.x();
  how << " m, with the least-squares rotations of their sections of ";
  for (std::size_t s = 0; s < interfaces.size(); ++s) how << (s ? ", " : "") << r.section_nodes[s];
  how << " nodes: " << nfi << " fixed-interface + " << nb
      << " constraint modes, orthonormalized, rigid-body modes dropped)";
  out.how = how.str();
  return out;
}

}  // namespace flexmbd
