// core/io/frd_io.cpp: CalculiX .frd text (records as ccx 2.20 writes them: " -1" + I10 +
// 3 E12.5 in long format), lumped node masses (references: the element volumes, HRZ
// symmetry), and the modes data built from them, on small inline texts.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <string>
#include <vector>

#include "io/frd_io.h"

namespace flexmbd::io {
namespace {

// A long-format record: " -1", the id in 10 columns, then values in 12 columns each.
std::string record(int id, const std::array<double, 3>& v) {
  char line[80];
  std::snprintf(line, sizeof line, " -1%10d%12.5E%12.5E%12.5E\n", id, v[0], v[1], v[2]);
  return line;
}

// Corner k of the brick [0, a] x [0, b] x [0, c] in the .frd's (and C3D8's) order.
std::array<double, 3> corner(int k, double a, double b, double c) {
  static const int s[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                              {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  return {a * s[k][0], b * s[k][1], c * s[k][2]};
}

// One he8 brick a x b x c (nodes 1-8, node 9 unused), one mode at 12.5 Hz moving node k by
// (k, 0, -k) / 10.
std::string brickFrd(double a = 2, double b = 1, double c = 0.5) {
  std::string t = "    1C\n    1UUSER\n    2C                             9                                     1\n";
  for (int k = 0; k < 8; ++k) t += record(k + 1, corner(k, a, b, c));
  t += record(9, {5, 5, 5});
  t += " -3\n    3C                             1                                     1\n";
  t += " -1         1    1    0    1\n -2         1         2         3         4         5"
       "         6         7         8\n -3\n";
  t += "    1PSTEP                         1           1           1\n"
       "    1PMODE                         1\n"
       "  100CL  101 12.50000000           9                     2    1MODAL      1\n"
       " -4  DISP        4    1\n -5  D1          1    2    1    0\n";
  for (int k = 1; k <= 9; ++k) t += record(k, {k / 10.0, 0, -k / 10.0});
  t += " -3\n 9999\n";
  return t;
}

bool hasIssue(const std::vector<spec::Issue>& issues, const std::string& path,
              const std::string& part) {
  for (const auto& i : issues)
    if (i.path == path && i.message.find(part) != std::string::npos) return true;
  return false;
}

TEST(FrdIo, ReadsNodesElementsAndModes) {
  FrdMesh mesh;
  const auto issues = parseFrd(brickFrd(), mesh);
  ASSERT_TRUE(issues.empty()) << issues[0].path << ": " << issues[0].message;
  ASSERT_EQ(mesh.node_ids.size(), 9u);
  EXPECT_DOUBLE_EQ(mesh.positions[6][0], 2.0);
  EXPECT_DOUBLE_EQ(mesh.positions[6][2], 0.5);
  ASSERT_EQ(mesh.elements.size(), 1u);
  EXPECT_EQ(mesh.elements[0].type, 1);
  EXPECT_EQ(mesh.elements[0].nodes.size(), 8u);
  EXPECT_EQ(mesh.elements[0].line, 15);
  ASSERT_EQ(mesh.modes.size(), 1u);
  EXPECT_DOUBLE_EQ(mesh.modes[0].frequency_hz, 12.5);
  EXPECT_DOUBLE_EQ(mesh.modes[0].displacement[3][0], 0.4);
  EXPECT_DOUBLE_EQ(mesh.modes[0].displacement[3][2], -0.4);
}

TEST(FrdIo, BadInputIsReportedWithItsLine) {
  FrdMesh mesh;
  std::string t = brickFrd();
  // Line 6: node 3's y coordinate.
  std::string bad = t;
  bad.replace(bad.find(record(3, corner(2, 2, 1, 0.5))) + 25, 3, "x.y");
  EXPECT_TRUE(hasIssue(parseFrd(bad, mesh), "line 6", "a coordinate")) << bad;
  // An element naming an unknown node (line 16).
  bad = t;
  bad.replace(bad.find("         8\n -3"), 10, "        42");
  EXPECT_TRUE(hasIssue(parseFrd(bad, mesh), "line 16", "node 42 is not in the node block"));
  // A mode without node 9's displacement (its 100CL record is line 20).
  bad = t;
  bad.erase(bad.rfind(record(9, {0.9, 0, -0.9})), record(9, {0.9, 0, -0.9}).size());
  EXPECT_TRUE(hasIssue(parseFrd(bad, mesh), "line 20", "no displacement at node 9"));
  // Binary records; no nodes; no modes.
  bad = t;
  bad.replace(bad.find("1\n -1         1 "), 1, "2");
  EXPECT_TRUE(hasIssue(parseFrd(bad, mesh), "line 3", "binary"));
  EXPECT_TRUE(hasIssue(parseFrd("hello\n", mesh), "", "no node block"));
  EXPECT_TRUE(hasIssue(parseFrd(t.substr(0, t.find("    1PSTEP")), mesh), "", "no mode shapes"));
}

TEST(FrdIo, He8MassesAreAnEighthOfTheElement) {
  FrdMesh mesh;
  ASSERT_TRUE(parseFrd(brickFrd(2, 1, 0.5), mesh).empty());
  std::vector<double> m;
  ASSERT_TRUE(lumpedNodeMasses(mesh, 1000, m).empty());
  // Volume 1 m^3, 1000 kg, equal eighths by symmetry; the unused node 9 gets none.
  for (int k = 0; k < 8; ++k) EXPECT_NEAR(m[k], 125.0, 1e-9) << k;
  EXPECT_EQ(m[8], 0.0);
  EXPECT_FALSE(lumpedNodeMasses(mesh, 0, m).empty());
}

TEST(FrdIo, He20MassesKeepTheTotalAndTheCentreOfMass) {
  // A 20-node brick 2 x 1 x 0.5 with its edge midpoints, in the .frd's order (corners, bottom
  // midsides, vertical edges, top midsides), skewed in x by 0.3 z: the volume stays 1 m^3.
  const double mid[12][3] = {{1, 0, 0},   {2, 0.5, 0},   {1, 1, 0},   {0, 0.5, 0},
                             {0, 0, .25}, {2, 0, .25},   {2, 1, .25}, {0, 1, .25},
                             {1, 0, 0.5}, {2, 0.5, 0.5}, {1, 1, 0.5}, {0, 0.5, 0.5}};
  FrdMesh mesh;
  for (int k = 0; k < 20; ++k) {
    std::array<double, 3> p = k < 8 ? corner(k, 2, 1, 0.5)
                                    : std::array<double, 3>{mid[k - 8][0], mid[k - 8][1], mid[k - 8][2]};
    p[0] += 0.3 * p[2];
    mesh.node_ids.push_back(k + 1);
    mesh.positions.push_back(p);
  }
  FrdMesh::Element e;
  e.type = 4;
  for (int k = 0; k < 20; ++k) e.nodes.push_back(k);
  mesh.elements.push_back(e);
  std::vector<double> m;
  ASSERT_TRUE(lumpedNodeMasses(mesh, 1000, m).empty());
  double total = 0, x = 0, z = 0;
  for (int k = 0; k < 20; ++k) {
    EXPECT_GT(m[k], 0.0) << k;
    total += m[k], x += m[k] * mesh.positions[k][0], z += m[k] * mesh.positions[k][2];
  }
  EXPECT_NEAR(total, 1000.0, 1e-9);
  EXPECT_NEAR(x / total, 1.0 + 0.3 * 0.25, 1e-12);  // the centroid of the sheared brick
  EXPECT_NEAR(z / total, 0.25, 1e-12);
  // Symmetry: the corners get equal shares, and so do the midside nodes.
  for (int k = 1; k < 8; ++k) EXPECT_NEAR(m[k], m[0], 1e-9);
  EXPECT_NE(m[0], m[8]);
  // Turned inside out (mirrored in z, the node order kept): an issue, not a negative mass.
  for (auto& p : mesh.positions) p[2] = -p[2];
  EXPECT_TRUE(hasIssue(lumpedNodeMasses(mesh, 1000, m), "line 0", "inside out"));
}

TEST(FrdIo, TetMassesAreTheHrzSharesOfTheConsistentMass) {
  // The unit tetrahedron (volume 1/6) at 6000 kg/m^3: 1000 kg. A straight tet10's consistent
  // mass diagonal is m/70 at the corners and 8m/105 at the midsides, so HRZ gives them 1/36 and
  // 4/27 of the mass; a tet4 gets equal quarters. The .frd order of C3D10 is ccx's (checked
  // with ccx 2.20): corners, then the edges 1-2, 2-3, 3-1, 1-4, 2-4, 3-4.
  FrdMesh mesh;
  const std::array<double, 3> p[10] = {{0, 0, 0},     {1, 0, 0},   {0, 1, 0},    {0, 0, 1},
                                       {0.5, 0, 0},   {0.5, 0.5, 0}, {0, 0.5, 0}, {0, 0, 0.5},
                                       {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  for (int k = 0; k < 10; ++k) mesh.node_ids.push_back(k + 1), mesh.positions.push_back(p[k]);
  FrdMesh::Element e;
  e.type = 6;
  for (int k = 0; k < 10; ++k) e.nodes.push_back(k);
  mesh.elements.push_back(e);
  std::vector<double> m;
  ASSERT_TRUE(lumpedNodeMasses(mesh, 6000, m).empty());
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(m[k], 1000.0 / 36, 1e-9) << k;
  for (int k = 4; k < 10; ++k) EXPECT_NEAR(m[k], 4000.0 / 27, 1e-9) << k;
  mesh.elements[0].type = 3;
  mesh.elements[0].nodes.resize(4);
  ASSERT_TRUE(lumpedNodeMasses(mesh, 6000, m).empty());
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(m[k], 250.0, 1e-9) << k;
  // A wedge (type 2) cannot be lumped: the issue says what can.
  mesh.elements[0].type = 2;
  EXPECT_TRUE(hasIssue(lumpedNodeMasses(mesh, 6000, m), "line 0", "tet10"));
}

TEST(FrdIo, ModesDataFromTheFrdAlone) {
  spec::ModesData d;
  const auto issues = modesDataFromFrd(brickFrd(2, 1, 0.5), "brick.frd", 1000, {}, d);
  ASSERT_TRUE(issues.empty()) << issues[0].path << ": " << issues[0].message;
  ASSERT_EQ(d.nodes.size(), 8u);  // node 9 is used by no element
  EXPECT_EQ(d.nodes[7].path, "node 8");
  EXPECT_NEAR(d.nodes[7].mass, 125.0, 1e-9);
  EXPECT_TRUE(d.solid);
  ASSERT_EQ(d.modes.size(), 1u);
  EXPECT_EQ(d.modes[0].path, "mode 1 (line 20)");
  EXPECT_DOUBLE_EQ(d.modes[0].shape[1][2], -0.2);
  EXPECT_FALSE(d.hasMatrices());
  EXPECT_NE(d.description.find("lumped from the elements"), std::string::npos) << d.description;
}

TEST(FrdIo, CalculixMatricesAreMappedToNodeMajorDofs) {
  // The .dof lists the equations in its own order (here node 8 first, then 1 to 7).
  CalculixMatrixFiles f;
  f.dof_name = "b.dof", f.sti_name = "b.sti", f.mas_name = "b.mas";
  std::string sti, mas;
  for (int n : {8, 1, 2, 3, 4, 5, 6, 7})
    for (int k = 1; k <= 3; ++k) f.dof += std::to_string(n) + "." + std::to_string(k) + "\n";
  // Diagonal mass: 10 kg on node 8 (equations 1-3), 2 kg elsewhere; one stiffness entry
  // coupling node 8's x (equation 1) with node 1's z (equation 6).
  for (int e = 1; e <= 24; ++e) f.mas += std::to_string(e) + " " + std::to_string(e) + " " + (e <= 3 ? "10" : "2") + "\n";
  f.sti = "1 6 -5.5\n1 1 7\n";
  spec::ModesData d;
  const auto issues = modesDataFromFrd(brickFrd(), "b.frd", 0, f, d);
  ASSERT_TRUE(issues.empty()) << issues[0].path << ": " << issues[0].message;
  ASSERT_TRUE(d.solid_stiffness && d.solid_mass);
  EXPECT_EQ(d.solid_stiffness->size, 24);
  // Node-major: node 8's x is dof 21, node 1's z dof 2.
  EXPECT_EQ(d.solid_stiffness->rows[0], 2);
  EXPECT_EQ(d.solid_stiffness->columns[0], 21);
  EXPECT_EQ(d.solid_stiffness->rows[1], 21);
  // Masses: the diagonal scaled to the total (a diagonal M: unchanged).
  EXPECT_NEAR(d.nodes[7].mass, 10.0, 1e-12);
  EXPECT_NEAR(d.nodes[0].mass, 2.0, 1e-12);
  // Problems carry the file and line.
  f.sti = "1 1 7\n2 1 3\n";
  EXPECT_TRUE(hasIssue(modesDataFromFrd(brickFrd(), "b.frd", 0, f, d), "b.sti: line 2", "below"));
  f.sti = "1 1 7\n";
  std::string twice = f.dof;
  twice.replace(4, 3, "8.1");  // line 2 names node 8's x again
  f.dof.swap(twice);
  EXPECT_TRUE(hasIssue(modesDataFromFrd(brickFrd(), "b.frd", 0, f, d), "b.dof: line 2", "listed twice"));
  f.dof.swap(twice);
  f.dof.replace(0, 3, "9.1");
  EXPECT_TRUE(hasIssue(modesDataFromFrd(brickFrd(), "b.frd", 0, f, d), "b.dof: line 1", "node 9"));
  f.mas.clear();
  EXPECT_TRUE(hasIssue(modesDataFromFrd(brickFrd(), "b.frd", 0, f, d), "", "need all of"));
}

}  // namespace
}  // namespace flexmbd::io
