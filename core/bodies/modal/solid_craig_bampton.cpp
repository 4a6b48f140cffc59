// Craig-Bampton on a solid mesh: rigid interface sections by a change of variables
// (u = S x, x = free node translations and 6 dofs per section), then the usual partition into
// interior and interface dofs of x, fixed-interface modes, constraint modes, reduction.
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

// u = S x: x = the translations of the nodes outside every section (first `free` entries, in
// node order), then (t, theta) of every section.
struct RigidSections {
  SpMat S;
  int free = 0;
  std::vector<int> section_nodes;  // per section, its node count
};

// The nodes of each section, checked: at least 3 not on a line, no node in two sections.
std::vector<std::vector<int>> sectionNodes(const spec::ModesData& d,
                                           const std::vector<SolidInterface>& interfaces,
                                           double tolerance) {
  std::vector<std::vector<int>> sections(interfaces.size());
  std::vector<int> owner(d.nodes.size(), -1);
  for (std::size_t s = 0; s < interfaces.size(); ++s) {
    const Eigen::Vector3d& p = interfaces[s].point;
    Eigen::Matrix3d spread = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < d.nodes.size(); ++i) {
      const Eigen::Vector3d r = positionOf(d.nodes[i]) - p;
      if (std::abs(r.x()) > tolerance) continue;
      if (owner[i] >= 0 && owner[i] != static_cast<int>(s))
        fail("the sections at x = " + std::to_string(p.x()) + " m and another share " + d.nodes[i].path);
      owner[i] = static_cast<int>(s);
      sections[s].push_back(static_cast<int>(i));
      spread += r * r.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> e(spread);
    if (sections[s].size() < 3 || !(e.eigenvalues()(1) > 1e-6 * e.eigenvalues()(2)))
      fail("the section at x = " + std::to_string(p.x()) + " m has " +
           std::to_string(sections[s].size()) + " nodes, fewer than 3 not on a line");
  }
  return sections;
}

RigidSections rigidSections(const spec::ModesData& d, const std::vector<SolidInterface>& interfaces,
                            double tolerance) {
  const auto sections = sectionNodes(d, interfaces, tolerance);
  std::vector<int> column(d.nodes.size(), -1);  // first x column of a free node
  RigidSections r;
  std::vector<char> in_section(d.nodes.size(), 0);
  for (const auto& s : sections)
    for (int i : s) in_section[i] = 1;
  for (std::size_t i = 0; i < d.nodes.size(); ++i)
    if (!in_section[i]) column[i] = r.free, r.free += 3;
  std::vector<Triplet> t;
  for (std::size_t i = 0; i < d.nodes.size(); ++i)
    for (int k = 0; k < 3 && column[i] >= 0; ++k) t.emplace_back(3 * i + k, column[i] + k, 1.0);
  for (std::size_t s = 0; s < sections.size(); ++s) {
    const int c = r.free + 6 * static_cast<int>(s);  // t_x, t_y, t_z, theta_x, theta_y, theta_z
    for (int i : sections[s]) {
      const Eigen::Vector3d q = positionOf(d.nodes[i]) - interfaces[s].point;
      const int u = 3 * i;
      // u = t + theta x q.
      t.insert(t.end(), {{u, c, 1.0}, {u, c + 4, q.z()}, {u, c + 5, -q.y()},
                         {u + 1, c + 1, 1.0}, {u + 1, c + 5, q.x()}, {u + 1, c + 3, -q.z()},
                         {u + 2, c + 2, 1.0}, {u + 2, c + 3, q.y()}, {u + 2, c + 4, -q.x()}});
    }
    r.section_nodes.push_back(static_cast<int>(sections[s].size()));
  }
  r.S.resize(3 * static_cast<Eigen::Index>(d.nodes.size()), r.free + 6 * static_cast<int>(sections.size()));
  r.S.setFromTriplets(t.begin(), t.end());
  return r;
}

// The interface dofs among x (craig_bampton.h on the sections' 6 dofs, whose rigid-body
// modes are those of the points).
std::vector<char> interfaceOf(const RigidSections& r, const std::vector<SolidInterface>& interfaces) {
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
  for (int dof : interfaceDofs(nodes, rotations, R)) boundary[r.free + dof] = 1;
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
  // Rigid sections: K and M over x.
  const RigidSections r = rigidSections(d, interfaces, tolerance);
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
      << " (" << interfaces.size() << " rigid interface sections at x =";
  for (std::size_t s = 0; s < interfaces.size(); ++s)
    how << (s ? ", " : " ") << interfaces[s].point.x() << " m (" << r.section_nodes[s] << " nodes)";
  how << ": " << nfi << " fixed-interface + " << nb
      << " constraint modes, orthonormalized, rigid-body modes dropped)";
  out.how = how.str();
  return out;
}

}  // namespace flexmbd
