// Modes files (docs/modes-file.md): nodes with lumped masses, and mode shapes with frequencies
// or stiffness/mass matrices, read with the model parser's reader (io/model_io_reader.h) so
// that every problem carries its JSON path.
#include "io/modes_file_io.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "io/matrix_market_io.h"
#include "io/model_io_tables.h"

namespace flexmbd::io {

namespace {

using detail::indexPath;
using detail::Issues;
using detail::Json;
using detail::kOptional;
using detail::kRequired;
using detail::ObjectReader;

// Relative slack of the symmetry checks (inertias, matrices): a file written with 7
// significant digits passes. The stored values are symmetrized.
constexpr double kSymmetrySlack = 1e-6;
// Largest matrix size (dofs): dense storage and a dense eigen solve.
constexpr int kMaxDofs = 3000;
// Relative slack of the positive semidefinite check of an inertia (of its largest entry).
constexpr double kDefiniteSlack = 1e-9;

using RowMajor3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

// The (i, j) of the largest |a_ij - a_ji| of a square row-major matrix, when it exceeds
// kSymmetrySlack times the largest |a_ij|.
std::optional<std::pair<int, int>> asymmetry(const std::vector<double>& a, int n) {
  const auto at = [&a, n](int i, int j) { return a[static_cast<std::size_t>(i * n + j)]; };
  double scale = 0.0, worst = 0.0;
  std::pair<int, int> where{0, 0};
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      scale = std::max(scale, std::abs(at(i, j)));
      const double d = std::abs(at(i, j) - at(j, i));
      if (j > i && d > worst) {
        worst = d;
        where = {i, j};
      }
    }
  }
  if (worst <= kSymmetrySlack * scale) return std::nullopt;
  return where;
}

void symmetrize(std::vector<double>& a, int n) {
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      auto& lo = a[static_cast<std::size_t>(j * n + i)];
      auto& up = a[static_cast<std::size_t>(i * n + j)];
      lo = up = 0.5 * (lo + up);
    }
  }
}

// Inertia about a node: [Jxx, Jyy, Jzz], 9 numbers row-major, or 3 rows of 3 numbers;
// symmetric positive semidefinite. Returned as the symmetrized row-major tensor.
std::optional<std::array<double, 9>> readInertia(const Json& v, const std::string& path,
                                                 Issues& issues) {
  const bool rows = v.is_array() && v.size() == 3 &&
                    std::all_of(v.begin(), v.end(), [](const Json& e) { return e.is_array(); });
  std::vector<double> values;
  if (rows) {
    bool ok = true;
    for (std::size_t i = 0; i < 3; ++i) {
      const auto row =
          detail::readNumbers(v[i], indexPath(path, i), {3}, detail::anyNumber(), issues);
      ok = ok && row.has_value();
      if (row) values.insert(values.end(), row->begin(), row->end());
    }
    if (!ok) return std::nullopt;
  } else {
    auto flat = detail::readNumbers(v, path, {3, 9}, detail::anyNumber(), issues);
    if (!flat) return std::nullopt;
    values = *flat;
  }
  // Principal moments become the diagonal of the tensor.
  std::array<double, 9> I{};
  if (values.size() == 3) {
    for (int i = 0; i < 3; ++i)
      I[static_cast<std::size_t>(4 * i)] = values[static_cast<std::size_t>(i)];
  } else {
    std::copy(values.begin(), values.end(), I.begin());
  }
  std::vector<double> tensor(I.begin(), I.end());
  if (asymmetry(tensor, 3)) {
    issues.push_back({path, "must be symmetric"});
    return std::nullopt;
  }
  symmetrize(tensor, 3);
  std::copy(tensor.begin(), tensor.end(), I.begin());
  const RowMajor3 J = Eigen::Map<const RowMajor3>(I.data());
  const double smallest =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(J, Eigen::EigenvaluesOnly).eigenvalues()(0);
  if (smallest < -kDefiniteSlack * J.cwiseAbs().maxCoeff()) {
    issues.push_back({path, values.size() == 3 ? "principal moments must be >= 0"
                                               : "must be positive semidefinite"});
    return std::nullopt;
  }
  return I;
}

// One node: position, mass, optional inertia. Nothing when the item is not an object.
std::optional<spec::ModesNode> readNode(const Json& j, const std::string& path, Issues& issues) {
  ObjectReader r(j, path, issues);
  if (!r.valid()) return std::nullopt;
  spec::ModesNode node;
  node.path = path;
  if (auto p = r.vec3("position", kRequired, false)) node.position = *p;
  if (auto m = r.number("mass", detail::nonNegative(), kRequired)) node.mass = *m;
  if (const Json* v = r.take("inertia", kOptional))
    node.inertia = readInertia(*v, r.pathOf("inertia"), issues);
  r.finish();
  return node;
}

// "nodes": a nonempty array of nodes with a total mass > 0. Returns the number of items, or
// -1 when "nodes" is missing, empty or not an array (shapes and matrices are not sized then).
int readNodes(ObjectReader& r, spec::ModesData& out) {
  const Json* items = r.take("nodes", kRequired);
  if (!items) return -1;
  if (!items->is_array()) {
    r.error("nodes", "must be an array");
    return -1;
  }
  if (items->empty()) {
    r.error("nodes", "must not be empty");
    return -1;
  }
  double total = 0.0;
  for (std::size_t i = 0; i < items->size(); ++i) {
    if (auto node = readNode((*items)[i], indexPath(r.pathOf("nodes"), i), r.issues())) {
      total += node->mass;
      out.nodes.push_back(std::move(*node));
    }
  }
  if (!r.failed("nodes") && !(total > 0.0)) r.error("nodes", "total mass must be > 0");
  return static_cast<int>(items->size());
}

// One mode: frequency and one shape entry per node (`nodes` < 0: count unknown).
std::optional<spec::ModeShapeData> readMode(const Json& j, const std::string& path, int nodes,
                                            Issues& issues) {
  ObjectReader r(j, path, issues);
  if (!r.valid()) return std::nullopt;
  spec::ModeShapeData mode;
  mode.path = path;
  if (auto f = r.number("frequency_hz", detail::nonNegative(), kRequired)) mode.frequency_hz = *f;
  const Json* shape = r.take("shape", kRequired);
  if (shape && !shape->is_array()) {
    r.error("shape", "must be an array (one entry per node)");
  } else if (shape) {
    if (nodes >= 0 && shape->size() != static_cast<std::size_t>(nodes)) {
      r.error("shape", "must have one entry per node (" + std::to_string(nodes) + "), not " +
                           std::to_string(shape->size()));
    }
    // Every entry is checked, at its own path.
    bool nonzero = false;
    for (std::size_t i = 0; i < shape->size(); ++i) {
      const auto entry = detail::readNumbers((*shape)[i], indexPath(r.pathOf("shape"), i), {3, 6},
                                             detail::anyNumber(), issues);
      std::array<double, 6> value{};
      if (entry) std::copy(entry->begin(), entry->end(), value.begin());
      nonzero =
          nonzero || std::any_of(value.begin(), value.end(), [](double x) { return x != 0.0; });
      mode.shape.push_back(value);
      mode.has_rotations.push_back(entry && entry->size() == 6);
    }
    if (!r.failed("shape") && !nonzero) r.error("shape", "must not be zero at every node");
  }
  r.finish();
  return mode;
}

void readModes(ObjectReader& r, spec::ModesData& out, int nodes) {
  const Json* items = r.take("modes", kOptional);
  if (!items) return;
  if (!items->is_array()) {
    r.error("modes", "must be an array");
    return;
  }
  if (items->empty()) r.error("modes", "must not be empty");
  for (std::size_t i = 0; i < items->size(); ++i) {
    auto mode = readMode((*items)[i], indexPath(r.pathOf("modes"), i), nodes, r.issues());
    if (mode) out.modes.push_back(std::move(*mode));
  }
}

// "must have 3 or 6 rows per node (15 or 30 for 5 nodes), not 12"; "" when n fits (any n up
// to kMaxDofs when the node count is unknown, nodes < 0: that problem is reported already).
std::string sizeProblem(int n, int nodes) {
  if (n > kMaxDofs) {
    return "must have at most " + std::to_string(kMaxDofs) +
           " rows (matrices are stored and solved dense); give modes instead";
  }
  if (nodes < 0 || n == 3 * nodes || n == 6 * nodes) return "";
  return "must have 3 or 6 rows per node (" + std::to_string(3 * nodes) + " or " +
         std::to_string(6 * nodes) + " for " + std::to_string(nodes) + " nodes), not " +
         std::to_string(n);
}

// A dense matrix: an array of n rows of n numbers.
std::optional<spec::DofMatrix> readDense(const Json& v, const std::string& path, int nodes,
                                         Issues& issues) {
  const int n = static_cast<int>(v.size());
  const std::string problem = n == 0 ? "must not be empty" : sizeProblem(n, nodes);
  if (!problem.empty()) {
    issues.push_back({path, problem});
    return std::nullopt;
  }
  spec::DofMatrix m;
  m.path = path;
  m.size = n;
  bool ok = true;
  for (int i = 0; i < n; ++i) {
    const auto row = detail::readNumbers(
        v[static_cast<std::size_t>(i)], indexPath(path, static_cast<std::size_t>(i)),
        {static_cast<std::size_t>(n)}, detail::anyNumber(), issues);
    ok = ok && row.has_value();
    if (row) m.values.insert(m.values.end(), row->begin(), row->end());
  }
  if (!ok) return std::nullopt;
  if (auto ij = asymmetry(m.values, n)) {
    const auto [i, j] = *ij;
    const std::string at =
        indexPath(indexPath(path, static_cast<std::size_t>(i)), static_cast<std::size_t>(j));
    const std::string mirror =
        indexPath(indexPath(path, static_cast<std::size_t>(j)), static_cast<std::size_t>(i));
    issues.push_back({at, "differs from " + mirror + " (" + formatNumber(m(i, j)) + " vs " +
                              formatNumber(m(j, i)) + "): the matrix must be symmetric"});
    return std::nullopt;
  }
  symmetrize(m.values, n);
  return m;
}

// One triplet [i, j, value] of an n x n matrix, added into `m`; false on a problem.
bool addTriplet(const Json& e, const std::string& path, spec::DofMatrix& m, bool& lower,
                bool& upper, Issues& issues) {
  if (!e.is_array() || e.size() != 3) {
    issues.push_back({path, "must be an array [row, column, value]"});
    return false;
  }
  const detail::Limits index{0.0, static_cast<double>(m.size - 1), false, false, ""};
  const auto i = detail::readInteger(e[0], indexPath(path, 0), index, issues);
  const auto j = detail::readInteger(e[1], indexPath(path, 1), index, issues);
  const auto value = detail::readNumber(e[2], indexPath(path, 2), detail::anyNumber(), issues);
  if (!i || !j || !value) return false;
  // Entries at the same place add up, as in an assembly.
  m.values[static_cast<std::size_t>(*i * m.size + *j)] += *value;
  lower = lower || *i > *j;
  upper = upper || *i < *j;
  return true;
}

// Triplets: {"size": n, "entries": [[i, j, value], ...]}, 0-based; one triangle (mirrored)
// or both (then symmetric).
std::optional<spec::DofMatrix> readTriplets(const Json& v, const std::string& path, int nodes,
                                            Issues& issues) {
  ObjectReader r(v, path, issues);
  spec::DofMatrix m;
  m.path = path;
  m.triplets = true;
  const auto size = r.integer("size", detail::atLeast(1), kRequired);
  if (size && !sizeProblem(*size, nodes).empty()) r.error("size", sizeProblem(*size, nodes));
  const Json* entries = r.take("entries", kRequired);
  if (entries && !entries->is_array())
    r.error("entries", "must be an array of [row, column, value]");
  r.finish();
  if (!size || !sizeProblem(*size, nodes).empty() || !entries || !entries->is_array()) {
    return std::nullopt;
  }
  m.size = *size;
  m.values.assign(static_cast<std::size_t>(m.size) * static_cast<std::size_t>(m.size), 0.0);
  bool ok = true, lower = false, upper = false;
  for (std::size_t k = 0; k < entries->size(); ++k) {
    ok =
        addTriplet((*entries)[k], indexPath(r.pathOf("entries"), k), m, lower, upper, issues) && ok;
  }
  if (!ok) return std::nullopt;
  // One triangle given: mirrored. Both: they must agree.
  if (lower != upper) {
    for (int i = 0; i < m.size; ++i) {
      for (int j = 0; j < i; ++j) {
        auto& a = m.values[static_cast<std::size_t>(i * m.size + j)];
        auto& b = m.values[static_cast<std::size_t>(j * m.size + i)];
        a = b = a + b;
      }
    }
  } else if (auto ij = asymmetry(m.values, m.size)) {
    const auto [i, j] = *ij;
    r.error("entries", "the matrix must be symmetric: (" + std::to_string(i) + ", " +
                           std::to_string(j) + ") is " + formatNumber(m(i, j)) + " but (" +
                           std::to_string(j) + ", " + std::to_string(i) + ") is " +
                           formatNumber(m(j, i)) + " (give one triangle or both)");
    return std::nullopt;
  }
  symmetrize(m.values, m.size);
  return m;
}

using FileReader = std::function<std::string(const std::string&)>;

// A matrix from a Matrix Market file: square, sized like the dense and triplet forms,
// symmetric (a "general" file's two triangles must agree).
std::optional<spec::DofMatrix> readMatrixMarket(const std::string& name, const std::string& path,
                                                int nodes, const FileReader& read,
                                                Issues& issues) {
  if (!read) {
    issues.push_back({path, "a file name is accepted only in a modes file read from disk"});
    return std::nullopt;
  }
  std::string text;
  try {
    text = read(name);
  } catch (const std::exception& e) {
    issues.push_back({path, e.what()});
    return std::nullopt;
  }
  CoordinateMatrix c;
  const auto inner = parseMatrixMarket(text, c);
  for (const auto& i : inner)
    issues.push_back({path, name + ": " + (i.path.empty() ? "" : i.path + ": ") + i.message});
  if (!inner.empty()) return std::nullopt;
  const std::string size = c.rows != c.columns ? "must be square" : sizeProblem(c.rows, nodes);
  if (!size.empty()) {
    issues.push_back({path, name + ": " + std::to_string(c.rows) + " x " +
                                std::to_string(c.columns) + ": " + size});
    return std::nullopt;
  }
  spec::DofMatrix m;
  m.path = path;
  m.size = c.rows;
  m.triplets = true;
  m.values.assign(static_cast<std::size_t>(m.size) * static_cast<std::size_t>(m.size), 0.0);
  for (std::size_t k = 0; k < c.value.size(); ++k) {
    const auto at = [&m](int i, int j) -> double& {
      return m.values[static_cast<std::size_t>(i) * static_cast<std::size_t>(m.size) +
                      static_cast<std::size_t>(j)];
    };
    at(c.row[k], c.column[k]) += c.value[k];
    if (c.symmetric && c.row[k] != c.column[k]) at(c.column[k], c.row[k]) += c.value[k];
  }
  if (auto ij = asymmetry(m.values, m.size)) {
    issues.push_back({path, name + ": not symmetric: (" + std::to_string(ij->first + 1) + ", " +
                                std::to_string(ij->second + 1) + ") is " +
                                formatNumber(m(ij->first, ij->second)) + " but (" +
                                std::to_string(ij->second + 1) + ", " +
                                std::to_string(ij->first + 1) + ") is " +
                                formatNumber(m(ij->second, ij->first)) + " (indices from 1)"});
    return std::nullopt;
  }
  symmetrize(m.values, m.size);
  return m;
}

std::optional<spec::DofMatrix> readMatrix(ObjectReader& r, const std::string& key, int nodes,
                                          const FileReader& read) {
  const Json* v = r.take(key, kOptional);
  if (!v) return std::nullopt;
  if (v->is_array()) return readDense(*v, r.pathOf(key), nodes, r.issues());
  if (v->is_object()) return readTriplets(*v, r.pathOf(key), nodes, r.issues());
  if (v->is_string())
    return readMatrixMarket(v->get<std::string>(), r.pathOf(key), nodes, read, r.issues());
  r.error(key,
          "must be an array of rows, an object {\"size\": n, \"entries\": [[row, column, "
          "value], ...]}, or the name of a Matrix Market file");
  return std::nullopt;
}

// Where the modes come from: `modes`, or `stiffness` with an optional `mass_matrix`.
void readSource(ObjectReader& r, spec::ModesData& out, int nodes, const FileReader& read) {
  const bool modes = r.has("modes"), stiffness = r.has("stiffness"), mass = r.has("mass_matrix");
  if (modes && stiffness) {
    r.error("stiffness",
            "not allowed with modes: give mode shapes and frequencies (modes), or "
            "matrices (stiffness, mass_matrix), not both");
  } else if (modes && mass) {
    r.error("mass_matrix", "not used with modes (only with stiffness)");
  } else if (!modes && !stiffness) {
    if (mass)
      r.error("stiffness", "is required with mass_matrix");
    else
      r.error("modes",
              "is required (mode shapes and frequencies), or give stiffness "
              "(and mass_matrix) instead");
  }
  readModes(r, out, nodes);
  out.stiffness = readMatrix(r, "stiffness", nodes, read);
  out.mass_matrix = readMatrix(r, "mass_matrix", nodes, read);
  if (out.stiffness && out.mass_matrix && out.stiffness->size != out.mass_matrix->size) {
    r.error("mass_matrix", "must have the size of stiffness (" +
                               std::to_string(out.stiffness->size) + " rows), not " +
                               std::to_string(out.mass_matrix->size));
  }
}

}  // namespace

std::vector<spec::Issue> parseModesFile(const std::string& text, spec::ModesData& out) {
  return parseModesFile(text, out, nullptr);
}

std::vector<spec::Issue> parseModesFile(const std::string& text, spec::ModesData& out,
                                        const FileReader& readReferenced) {
  out = spec::ModesData{};
  Issues issues;
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    issues.push_back({"", "empty modes file"});
    return issues;
  }
  Json doc;
  if (!detail::parseDocument(text, doc, issues)) return issues;
  ObjectReader r(doc, "", issues);
  if (!r.valid()) return issues;
  // Nodes first: the shapes and matrices are sized by them.
  if (auto d = r.string("description", kOptional, true)) out.description = *d;
  const int nodes = readNodes(r, out);
  readSource(r, out, nodes, readReferenced);
  r.finish();
  return issues;
}

}  // namespace flexmbd::io
