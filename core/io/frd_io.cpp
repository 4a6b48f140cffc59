// CalculiX .frd text: fixed-width records (" -1" node or element or value, " -2" element
// nodes, " -3" end of block, "    2C" nodes, "    3C" elements, "  100C" results), read line
// by line; then the mesh and modes as a modes file, with lumped node masses.
#include "io/frd_io.h"

#include <Eigen/Dense>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>

#include "io/matrix_market_io.h"
#include "math/gauss_legendre.h"

namespace flexmbd::io {

namespace {

constexpr std::size_t kMaxIssues = 20;

std::string lineName(int line) { return "line " + std::to_string(line); }

// The text of a .frd, line by line, with the parse problems.
struct FrdReader {
  explicit FrdReader(const std::string& text) : in(text) {}
  bool next() {
    if (!std::getline(in, line)) return false;
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    return true;
  }
  bool starts(const char* tag) const { return line.rfind(tag, 0) == 0; }
  void problem(const std::string& message) {
    if (issues.size() < kMaxIssues) issues.push_back({lineName(number), message});
  }
  // The number in columns [from, from + width) (trimmed); false after an issue.
  bool field(std::size_t from, std::size_t width, double& v, const char* what) {
    const std::string s = from < line.size() ? line.substr(from, width) : "";
    char* end = nullptr;
    v = std::strtod(s.c_str(), &end);
    const bool ok = end != s.c_str() && s.find_first_not_of(" ", end - s.c_str()) ==
                                            std::string::npos && std::isfinite(v);
    if (!ok) problem(std::string("expected ") + what + " in columns " + std::to_string(from + 1) +
                     "-" + std::to_string(from + width) + ", got \"" + s + "\"");
    return ok;
  }
  bool integer(std::size_t from, std::size_t width, int& v, const char* what) {
    double d = 0.0;
    if (!field(from, width, d, what)) return false;
    if (!(std::abs(d) <= 2e9) || d != std::floor(d)) {
      problem(std::string(what) + " must be an integer of at most 2e9");
      return false;
    }
    v = static_cast<int>(d);
    return true;
  }
  // The last integer of a block header: 0 short records, 1 long, 2 binary.
  int recordFormat() {
    std::istringstream words(line);
    std::string w, last;
    while (words >> w) last = w;
    return std::atoi(last.c_str());
  }

  std::istringstream in;
  std::string line;
  int number = 0;
  std::vector<spec::Issue> issues;
};

// Width of an id in a block of this format, 0 (after an issue) for binary or unknown ones.
std::size_t idWidth(FrdReader& r) {
  const int format = r.recordFormat();
  if (format == 0) return 5;
  if (format == 1) return 10;
  r.problem("binary .frd records are not read: write the .frd as ASCII (the default)");
  return 0;
}

// "    2C": " -1" records of id and 3 coordinates, up to " -3".
void readNodes(FrdReader& r, FrdMesh& out, std::map<int, int>& index) {
  const std::size_t w = idWidth(r);
  if (w == 0) return;
  while (r.next() && !r.starts(" -3")) {
    if (!r.starts(" -1")) continue;
    int id = 0;
    std::array<double, 3> p{};
    if (!r.integer(3, w, id, "a node number")) continue;
    bool ok = true;
    for (std::size_t k = 0; k < 3; ++k) ok = r.field(3 + w + 12 * k, 12, p[k], "a coordinate") && ok;
    if (!ok) continue;
    if (!index.emplace(id, static_cast<int>(out.node_ids.size())).second) {
      r.problem("node " + std::to_string(id) + " is given twice");
      continue;
    }
    out.node_ids.push_back(id);
    out.positions.push_back(p);
  }
}

// "    3C": " -1" id, type, group, material; " -2" node numbers; up to " -3".
void readElements(FrdReader& r, FrdMesh& out, const std::map<int, int>& index) {
  const std::size_t w = idWidth(r);
  if (w == 0) return;
  while (r.next() && !r.starts(" -3")) {
    if (r.starts(" -1")) {
      FrdMesh::Element e;
      e.line = r.number;
      if (r.integer(3, w, e.id, "an element number") && r.integer(3 + w, 5, e.type, "a type"))
        out.elements.push_back(e);
    } else if (r.starts(" -2") && !out.elements.empty()) {
      for (std::size_t from = 3; from + w <= r.line.size(); from += w) {
        int id = 0;
        if (!r.integer(from, w, id, "a node number")) break;
        const auto it = index.find(id);
        if (it == index.end()) {
          r.problem("element " + std::to_string(out.elements.back().id) + ": node " +
                    std::to_string(id) + " is not in the node block");
          break;
        }
        out.elements.back().nodes.push_back(it->second);
      }
    }
  }
}

// "  100C" of a mode: the DISP values of every node, up to " -3".
void readDisplacements(FrdReader& r, FrdMesh& out, const std::map<int, int>& index, int mode) {
  FrdMesh::Mode m;
  m.number = mode;
  m.line = r.number;
  const std::size_t w = idWidth(r);
  if (w == 0 || !r.field(12, 12, m.frequency_hz, "the frequency")) return;
  bool disp = false;
  std::vector<char> seen(out.node_ids.size(), 0);
  m.displacement.assign(out.node_ids.size(), {0.0, 0.0, 0.0});
  while (r.next() && !r.starts(" -3")) {
    if (r.starts(" -4")) disp = r.line.size() >= 9 && r.line.substr(5, 4) == "DISP";
    if (!disp || !r.starts(" -1")) continue;
    int id = 0;
    if (!r.integer(3, w, id, "a node number")) continue;
    const auto it = index.find(id);
    if (it == index.end()) {
      r.problem("node " + std::to_string(id) + " is not in the node block");
      continue;
    }
    for (std::size_t k = 0; k < 3; ++k)
      r.field(3 + w + 12 * k, 12, m.displacement[it->second][k], "a displacement");
    seen[it->second] = 1;
  }
  if (!disp) return;  // another result of the mode (stresses, ...)
  for (std::size_t i = 0; i < seen.size(); ++i) {
    if (!seen[i]) {
      r.issues.push_back({lineName(m.line), "mode " + std::to_string(mode) +
                                                ": no displacement at node " +
                                                std::to_string(out.node_ids[i])});
      return;
    }
  }
  out.modes.push_back(std::move(m));
}

}  // namespace

std::vector<spec::Issue> parseFrd(const std::string& text, FrdMesh& out) {
  out = FrdMesh{};
  FrdReader r(text);
  std::map<int, int> index;  // node number -> index
  int mode = 0;              // of the last 1PMODE, 0 when none is pending
  while (r.issues.size() < kMaxIssues && r.next()) {
    if (r.starts("    2C")) {
      readNodes(r, out, index);
    } else if (r.starts("    3C")) {
      readElements(r, out, index);
    } else if (r.starts("    1PMODE")) {
      std::istringstream words(r.line.substr(10));
      if (!(words >> mode)) r.problem("expected the mode number");
    } else if (r.starts("  100C")) {
      if (mode > 0) readDisplacements(r, out, index, mode);
      mode = 0;
    }
  }
  if (!r.issues.empty()) return r.issues;
  if (out.node_ids.empty()) return {{"", "no node block (2C): is this a CalculiX .frd file?"}};
  if (out.elements.empty()) return {{"", "no element block (3C)"}};
  if (out.modes.empty()) {
    return {{"", "no mode shapes: the .frd needs a *FREQUENCY step with *NODE FILE and U "
                 "(the displacements of every mode)"}};
  }
  return {};
}

}  // namespace flexmbd::io

namespace flexmbd::io {

namespace {

// Natural coordinates of the nodes of a brick in the .frd's order: 8 corners, the 4 midsides
// of the bottom face, (he20 only) the 4 of the edges between the faces, then the 4 of the top
// face (CalculiX's C3D20 lists the top face's before the vertical edges).
const std::array<std::array<double, 3>, 20> kBrick = {{
    {-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1}, {-1, -1, 1}, {1, -1, 1}, {1, 1, 1},
    {-1, 1, 1},   {0, -1, -1}, {1, 0, -1}, {0, 1, -1},  {-1, 0, -1}, {-1, -1, 0}, {1, -1, 0},
    {1, 1, 0},    {-1, 1, 0},  {0, -1, 1}, {1, 0, 1},   {0, 1, 1},   {-1, 0, 1},
}};

// Shape function of brick node `a` (count 8 or 20) at xi, with its gradient.
double brickShape(int a, int count, const Eigen::Vector3d& xi, Eigen::Vector3d& grad) {
  const Eigen::Vector3d c(kBrick[a][0], kBrick[a][1], kBrick[a][2]);
  const Eigen::Vector3d f = Eigen::Vector3d::Ones() + c.cwiseProduct(xi);  // 1 + xi_k c_k
  if (count == 8 || a < 8) {
    // Trilinear, and for he20 corners times (sum xi_k c_k - 2).
    const double s = count == 8 ? 1.0 : c.dot(xi) - 2.0;
    for (int k = 0; k < 3; ++k) {
      const double rest = f((k + 1) % 3) * f((k + 2) % 3);
      grad(k) = count == 8 ? c(k) * rest / 8 : c(k) * rest * (s + f(k)) / 8;
    }
    return f.prod() * s / 8;
  }
  // Midside: the coordinate where c is 0 enters as (1 - xi^2).
  int z = 0;
  while (c(z) != 0.0) ++z;
  const int p = (z + 1) % 3, q = (z + 2) % 3;
  const double bubble = 1 - xi(z) * xi(z);
  grad(z) = -2 * xi(z) * f(p) * f(q) / 4;
  grad(p) = bubble * c(p) * f(q) / 4;
  grad(q) = bubble * f(p) * c(q) / 4;
  return bubble * f(p) * f(q) / 4;
}

// Shape function of tetrahedron node `a` (count 4 or 10: corners, then the midsides of the
// edges 1-2, 2-3, 3-1, 1-4, 2-4, 3-4, as C3D10 and the .frd list them) at xi, with its
// gradient; volume coordinates L = (1 - xi - eta - zeta, xi, eta, zeta).
double tetShape(int a, int count, const Eigen::Vector3d& xi, Eigen::Vector3d& grad) {
  const double L[4] = {1 - xi.sum(), xi(0), xi(1), xi(2)};
  const Eigen::Vector3d dL[4] = {-Eigen::Vector3d::Ones(), Eigen::Vector3d::UnitX(),
                                 Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()};
  if (count == 4) {
    grad = dL[a];
    return L[a];
  }
  if (a < 4) {
    grad = (4 * L[a] - 1) * dL[a];
    return L[a] * (2 * L[a] - 1);
  }
  static const int edge[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
  const int i = edge[a - 4][0], j = edge[a - 4][1];
  grad = 4 * (L[i] * dL[j] + L[j] * dL[i]);
  return 4 * L[i] * L[j];
}

struct QuadraturePoint {
  Eigen::Vector3d xi;
  double weight;
};

// 3 x 3 x 3 Gauss points on [-1, 1]^3 (exact for the he20 mass integrand of a straight brick).
std::vector<QuadraturePoint> brickRule() {
  double x[5], w[5];
  gauss::onSymmetric(3, x, w);
  std::vector<QuadraturePoint> rule;
  for (int i = 0; i < 27; ++i)
    rule.push_back({{x[i % 3], x[(i / 3) % 3], x[i / 9]}, w[i % 3] * w[(i / 3) % 3] * w[i / 9]});
  return rule;
}

// 4 x 4 x 4 Gauss points of the unit cube collapsed onto the unit tetrahedron (xi = u,
// eta = v (1 - u), zeta = w (1 - u)(1 - v), Jacobian (1 - u)^2 (1 - v)): exact for
// polynomials of degree 4 (the tet10 mass integrand), the weights summing to 1/6.
std::vector<QuadraturePoint> tetRule() {
  double x[5], w[5];
  gauss::onUnit(4, x, w);
  std::vector<QuadraturePoint> rule;
  for (int i = 0; i < 64; ++i) {
    const double u = x[i % 4], v = x[(i / 4) % 4], t = x[i / 16];
    rule.push_back({{u, v * (1 - u), t * (1 - u) * (1 - v)},
                    w[i % 4] * w[(i / 4) % 4] * w[i / 16] * (1 - u) * (1 - u) * (1 - v)});
  }
  return rule;
}

using ShapeFunction = double (*)(int, int, const Eigen::Vector3d&, Eigen::Vector3d&);

// Element volume and the HRZ weights (diagonal of the consistent mass per unit density) by
// the quadrature `rule`; false when the map is not positive at a quadrature point.
bool elementIntegrals(const FrdMesh& mesh, const FrdMesh::Element& e, ShapeFunction shape,
                      const std::vector<QuadraturePoint>& rule, double& volume,
                      std::vector<double>& weights) {
  const int count = static_cast<int>(e.nodes.size());
  volume = 0.0;
  weights.assign(count, 0.0);
  std::vector<double> N(count);
  for (const QuadraturePoint& q : rule) {
    Eigen::Matrix3d J = Eigen::Matrix3d::Zero();  // dx / dxi
    for (int a = 0; a < count; ++a) {
      Eigen::Vector3d grad;
      N[a] = shape(a, count, q.xi, grad);
      const auto& x = mesh.positions[e.nodes[a]];
      J += Eigen::Vector3d(x[0], x[1], x[2]) * grad.transpose();
    }
    const double dV = J.determinant() * q.weight;
    if (!(dV > 0.0)) return false;
    volume += dV;
    for (int a = 0; a < count; ++a) weights[a] += N[a] * N[a] * dV;
  }
  return true;
}

}  // namespace

std::vector<spec::Issue> lumpedNodeMasses(const FrdMesh& mesh, double density,
                                          std::vector<double>& masses) {
  std::vector<spec::Issue> issues;
  masses.assign(mesh.node_ids.size(), 0.0);
  if (!(density > 0.0)) return {{"", "the body's density must be > 0 to lump the mesh's mass"}};
  std::vector<double> w;
  for (const FrdMesh::Element& e : mesh.elements) {
    const std::size_t n = e.nodes.size();
    const bool brick = (e.type == 1 && n == 8) || (e.type == 4 && n == 20);
    const bool tet = (e.type == 3 && n == 4) || (e.type == 6 && n == 10);
    if (!brick && !tet) {
      issues.push_back({lineName(e.line), "element " + std::to_string(e.id) + ": type " +
                                              std::to_string(e.type) + " with " +
                                              std::to_string(n) +
                                              " nodes cannot be lumped (he8, he20, tet4 and "
                                              "tet10 can: C3D8, C3D20, C3D4, C3D10 and their "
                                              "variants); or give the mass matrix "
                                              "(*FREQUENCY, SOLVER=MATRIXSTORAGE)"});
    } else {
      double volume = 0.0;
      static const std::vector<QuadraturePoint> brick_rule = brickRule(), tet_rule = tetRule();
      if (!elementIntegrals(mesh, e, brick ? brickShape : tetShape, brick ? brick_rule : tet_rule,
                            volume, w)) {
        issues.push_back({lineName(e.line), "element " + std::to_string(e.id) +
                                                " is inside out or degenerate (its Jacobian is not "
                                                "positive)"});
        continue;
      }
      double sum = 0.0;
      for (double x : w) sum += x;
      for (std::size_t a = 0; a < w.size(); ++a)
        masses[e.nodes[a]] += density * volume * w[a] / sum;
    }
    if (issues.size() >= kMaxIssues) break;
  }
  return issues;
}

}  // namespace flexmbd::io

namespace flexmbd::io {

namespace {

// The node and direction of every equation of a CalculiX .dof file ("17.2": node 17, y), as
// node-major dofs 3 i + k over the used nodes (`used`: node index -> used index, -1 if none).
std::vector<spec::Issue> readDofMap(const CalculixMatrixFiles& f, const FrdMesh& mesh,
                                    const std::vector<int>& used, std::vector<int>& dof_of) {
  std::map<int, int> index;
  for (std::size_t i = 0; i < mesh.node_ids.size(); ++i) index[mesh.node_ids[i]] = static_cast<int>(i);
  std::vector<spec::Issue> issues;
  std::istringstream in(f.dof);
  std::string line;
  int number = 0, count = 0;
  for (int u : used) count += u >= 0;
  std::vector<char> seen(3 * static_cast<std::size_t>(count), 0);
  while (std::getline(in, line) && issues.size() < kMaxIssues) {
    ++number;
    const std::string where = f.dof_name + ": " + lineName(number);
    int node = 0, direction = 0;
    char dot = 0, extra = 0;
    std::istringstream words(line);
    if (!(words >> node >> dot >> direction) || dot != '.' || (words >> extra)) {
      issues.push_back({where, "expected \"node.direction\", got \"" + line + "\""});
      continue;
    }
    const auto it = index.find(node);
    if (it == index.end() || used[it->second] < 0 || direction < 1 || direction > 3) {
      issues.push_back({where, "node " + std::to_string(node) + " direction " +
                                   std::to_string(direction) +
                                   " is not a translation of a node of the .frd's elements"});
      continue;
    }
    const int dof = 3 * used[it->second] + direction - 1;
    if (seen[dof]) {
      issues.push_back({where, "node " + std::to_string(node) + " direction " +
                                   std::to_string(direction) + " is listed twice"});
      continue;
    }
    dof_of.push_back(dof);
    seen[dof] = 1;
  }
  for (std::size_t d = 0; d < seen.size() && issues.empty(); ++d) {
    if (!seen[d]) issues.push_back({f.dof_name, "has no equation for a dof of the mesh (the "
                                                "matrices must be of the free, unconstrained "
                                                "mesh: no *BOUNDARY)"});
  }
  return issues;
}

// A .sti or .mas as a SparseDofMatrix in node-major order.
std::vector<spec::Issue> readSolidMatrix(const std::string& text, const std::string& name,
                                         const std::vector<int>& dof_of,
                                         spec::SparseDofMatrix& out) {
  CoordinateMatrix m;
  std::vector<spec::Issue> issues = parseCalculixMatrix(text, static_cast<int>(dof_of.size()), m);
  for (auto& i : issues) i.path = name + (i.path.empty() ? "" : ": " + i.path);
  if (!issues.empty()) return issues;
  out.path = name;
  out.size = static_cast<int>(dof_of.size());
  for (std::size_t k = 0; k < m.value.size(); ++k) {
    const int a = dof_of[m.row[k]], b = dof_of[m.column[k]];
    out.rows.push_back(std::min(a, b));
    out.columns.push_back(std::max(a, b));
    out.values.push_back(m.value[k]);
  }
  return issues;
}

// Node masses from a consistent mass matrix: its x-diagonal scaled to the total mass
// (1^T M_xx 1), as HRZ lumping does element by element.
std::vector<double> massesFromMatrix(const spec::SparseDofMatrix& M) {
  std::vector<double> masses(M.size / 3, 0.0);
  double diagonal = 0.0, total = 0.0;
  for (std::size_t k = 0; k < M.values.size(); ++k) {
    if (M.rows[k] % 3 != 0 || M.columns[k] % 3 != 0) continue;
    total += (M.rows[k] == M.columns[k] ? 1.0 : 2.0) * M.values[k];
    if (M.rows[k] == M.columns[k]) {
      masses[M.rows[k] / 3] += M.values[k];
      diagonal += M.values[k];
    }
  }
  for (double& m : masses) m *= diagonal > 0.0 ? total / diagonal : 0.0;
  return masses;
}

// The modes of the .frd as ModeShapeData over the used nodes.
void addModes(const FrdMesh& mesh, const std::vector<int>& used, spec::ModesData& out) {
  for (const FrdMesh::Mode& m : mesh.modes) {
    spec::ModeShapeData d;
    d.path = "mode " + std::to_string(m.number) + " (" + lineName(m.line) + ")";
    d.frequency_hz = std::max(0.0, m.frequency_hz);
    for (std::size_t i = 0; i < used.size(); ++i) {
      if (used[i] < 0) continue;
      d.shape.push_back({m.displacement[i][0], m.displacement[i][1], m.displacement[i][2], 0, 0, 0});
      d.has_rotations.push_back(false);
    }
    out.modes.push_back(std::move(d));
  }
}

}  // namespace

std::vector<spec::Issue> modesDataFromFrd(const std::string& frd_text, const std::string& file,
                                          double density, const CalculixMatrixFiles& matrices,
                                          spec::ModesData& out) {
  out = spec::ModesData{};
  const bool have_matrices = !matrices.dof.empty() || !matrices.sti.empty() || !matrices.mas.empty();
  if (have_matrices && (matrices.dof.empty() || matrices.sti.empty() || matrices.mas.empty()))
    return {{"", "a CalculiX job's matrices need all of " + matrices.dof_name + ", " +
                     matrices.sti_name + " and " + matrices.mas_name}};
  FrdMesh mesh;
  std::vector<spec::Issue> issues = parseFrd(frd_text, mesh);
  if (!issues.empty()) return issues;
  // The nodes that elements use, in file order.
  std::vector<int> used(mesh.node_ids.size(), -1);
  for (const auto& e : mesh.elements)
    for (int n : e.nodes) used[n] = 0;
  int count = 0;
  for (int& u : used)
    if (u == 0) u = count++;
  std::vector<double> masses;
  std::string mass_origin;
  if (have_matrices) {
    std::vector<int> dof_of;
    issues = readDofMap(matrices, mesh, used, dof_of);
    spec::SparseDofMatrix K, M;
    if (issues.empty()) issues = readSolidMatrix(matrices.sti, matrices.sti_name, dof_of, K);
    if (issues.empty()) issues = readSolidMatrix(matrices.mas, matrices.mas_name, dof_of, M);
    if (!issues.empty()) return issues;
    std::vector<double> m = massesFromMatrix(M);
    masses.resize(mesh.node_ids.size());
    for (std::size_t i = 0; i < used.size(); ++i)
      if (used[i] >= 0) masses[i] = m[used[i]];
    out.solid_stiffness = std::move(K);
    out.solid_mass = std::move(M);
    mass_origin = "node masses from the diagonal of " + matrices.mas_name +
                  " scaled to its total mass; stiffness and mass matrices from " +
                  matrices.sti_name + " and " + matrices.mas_name;
  } else {
    issues = lumpedNodeMasses(mesh, density, masses);
    if (!issues.empty()) return issues;
    std::ostringstream d;
    d << "node masses lumped from the elements (HRZ) with the body's density " << density
      << " kg/m^3";
    mass_origin = d.str();
  }
  for (std::size_t i = 0; i < used.size(); ++i) {
    if (used[i] < 0) continue;
    spec::ModesNode n;
    n.path = "node " + std::to_string(mesh.node_ids[i]);
    n.position = {mesh.positions[i][0], mesh.positions[i][1], mesh.positions[i][2]};
    n.mass = masses[i];
    out.nodes.push_back(std::move(n));
  }
  addModes(mesh, used, out);
  out.solid = true;
  out.mass_normalized = true;  // ccx writes eigenmodes of unit modal mass
  out.description = "CalculiX " + file + ": " + std::to_string(mesh.elements.size()) +
                    " elements, " + std::to_string(mesh.modes.size()) + " modes in the file; " +
                    mass_origin;
  return {};
}

}  // namespace flexmbd::io
