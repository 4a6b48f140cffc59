// Test helper: a small solid-like mesh without rotational dofs, as modes data: a space truss
// along x (origin at its midpoint), sections of 5 nodes (one on the axis, 4 corners at
// (+-a, +-a)), bars in every section and between neighbouring ones, 1 kg at each node. Its
// stiffness and (diagonal) mass matrices are those of modes_data.h's solid meshes.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "model/modes_data.h"

namespace flexmbd::test {

struct TrussBeam {
  double length = 1.2, a = 0.05, k = 1e6;  // m, m, N/m per bar
  int bays = 6;
};

// Node of section i, c = 0 on the axis, 1-4 the corners counter-clockwise from (-a, -a).
inline int trussNode(int i, int c) { return 5 * i + c; }

inline spec::ModesData trussBeam(const TrussBeam& t, Eigen::MatrixXd* K_dense = nullptr) {
  spec::ModesData d;
  const double cy[5] = {0, -1, 1, 1, -1}, cz[5] = {0, -1, -1, 1, 1};
  for (int i = 0; i <= t.bays; ++i)
    for (int c = 0; c < 5; ++c) {
      spec::ModesNode n;
      n.path = "node " + std::to_string(trussNode(i, c) + 1);
      n.position = {t.length * (double(i) / t.bays - 0.5), t.a * cy[c], t.a * cz[c]};
      n.mass = 1.0;
      d.nodes.push_back(n);
    }
  // Bars: spokes and ring in each section; between sections, the 5 straight ones, each corner
  // to the next corners on either side, and the axis node to the next corners.
  std::vector<std::array<int, 2>> bars;
  for (int i = 0; i <= t.bays; ++i)
    for (int c = 1; c <= 4; ++c) {
      bars.push_back({trussNode(i, 0), trussNode(i, c)});
      bars.push_back({trussNode(i, c), trussNode(i, c % 4 + 1)});
      if (i == t.bays) continue;
      bars.push_back({trussNode(i, c), trussNode(i + 1, c)});
      bars.push_back({trussNode(i, c), trussNode(i + 1, c % 4 + 1)});
      bars.push_back({trussNode(i, c), trussNode(i + 1, (c + 2) % 4 + 1)});
      bars.push_back({trussNode(i, 0), trussNode(i + 1, c)});
    }
  for (int i = 0; i < t.bays; ++i) bars.push_back({trussNode(i, 0), trussNode(i + 1, 0)});
  const int n = 3 * static_cast<int>(d.nodes.size());
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n);
  for (const auto& b : bars) {
    const auto& p = d.nodes[b[0]].position;
    const auto& q = d.nodes[b[1]].position;
    const Eigen::Vector3d e = Eigen::Vector3d(q[0] - p[0], q[1] - p[1], q[2] - p[2]).normalized();
    const Eigen::Matrix3d ke = t.k * e * e.transpose();
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c)
        K.block<3, 3>(3 * b[r], 3 * b[c]) += (r == c ? 1.0 : -1.0) * ke;
  }
  spec::SparseDofMatrix Ks, Ms;
  Ks.path = "truss.sti", Ms.path = "truss.mas";
  Ks.size = Ms.size = n;
  for (int r = 0; r < n; ++r) {
    for (int c = r; c < n; ++c)
      if (K(r, c) != 0.0) Ks.rows.push_back(r), Ks.columns.push_back(c), Ks.values.push_back(K(r, c));
    Ms.rows.push_back(r), Ms.columns.push_back(r), Ms.values.push_back(1.0);
  }
  d.solid = true;
  d.solid_stiffness = Ks;
  d.solid_mass = Ms;
  if (K_dense) *K_dense = K;
  return d;
}

}  // namespace flexmbd::test
