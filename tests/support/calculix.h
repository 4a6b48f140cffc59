// Test helper: a straight beam meshed for CalculiX (ccx) with 20-node bricks (C3D20R), run
// as a frequency job, so that tests can import what a real FE program writes. The mesh is in
// a modal beam's body frame (docs/modes-file.md): origin at the midpoint, x along the beam,
// y across the width b, z across the height h.
#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

namespace flexmbd::test {

struct CalculixBeam {
  double length = 1.0, width = 0.02, height = 0.02;  // m: x, y, z
  int nx = 40, ny = 2, nz = 2;                       // C3D20R elements along x, y, z
  double E = 210e9, nu = 0.3, density = 7850;        // Pa, -, kg/m^3
  int modes = 16;                                    // eigenmodes asked of ccx (6 are rigid)
  bool matrices = false;  // a second step writes K and M (SOLVER=MATRIXSTORAGE)
};

// True when ccx can run here. When it cannot, a test is skipped unless FLEXMBD_CCX_REQUIRED
// is set (CI sets it): then it fails.
inline bool ccxAvailable() {
  return std::system("command -v ccx > /dev/null 2>&1") == 0;
}

#define FLEXMBD_REQUIRE_CCX()                                                          \
  do {                                                                                 \
    if (!::flexmbd::test::ccxAvailable()) {                                            \
      if (std::getenv("FLEXMBD_CCX_REQUIRED")) FAIL() << "ccx (CalculiX) is not installed"; \
      GTEST_SKIP() << "ccx (CalculiX) is not installed";                               \
    }                                                                                  \
  } while (0)

// The .inp of the beam: nodes on the (2 nx + 1) x (2 ny + 1) x (2 nz + 1) grid of the brick
// corners and edge midpoints, elements in CalculiX's C3D20 node order, a free-free *FREQUENCY
// step writing the displacements, and with `matrices` a second step storing K and M.
inline std::string calculixBeamInput(const CalculixBeam& b) {
  const int X = 2 * b.nx + 1, Y = 2 * b.ny + 1, Z = 2 * b.nz + 1;
  const auto id = [&](int i, int j, int k) { return 1 + i + X * (j + Y * k); };
  std::ostringstream o;
  o.precision(12);
  o << "*NODE\n";
  for (int k = 0; k < Z; ++k)
    for (int j = 0; j < Y; ++j)
      for (int i = 0; i < X; ++i) {
        if (i % 2 + j % 2 + k % 2 > 1) continue;  // not a corner or an edge midpoint
        o << id(i, j, k) << ", " << b.length * (i / (X - 1.0) - 0.5) << ", "
          << b.width * (j / (Y - 1.0) - 0.5) << ", " << b.height * (k / (Z - 1.0) - 0.5) << "\n";
      }
  // C3D20: corners of the bottom then top face, midsides of the bottom, of the top, then the
  // vertical edges (offsets in half elements).
  static const int c[20][3] = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}, {0, 0, 2}, {2, 0, 2},
                               {2, 2, 2}, {0, 2, 2}, {1, 0, 0}, {2, 1, 0}, {1, 2, 0}, {0, 1, 0},
                               {1, 0, 2}, {2, 1, 2}, {1, 2, 2}, {0, 1, 2}, {0, 0, 1}, {2, 0, 1},
                               {2, 2, 1}, {0, 2, 1}};
  o << "*ELEMENT, TYPE=C3D20R, ELSET=EALL\n";
  int e = 1;
  for (int k = 0; k < b.nz; ++k)
    for (int j = 0; j < b.ny; ++j)
      for (int i = 0; i < b.nx; ++i) {
        o << e++;
        for (int n = 0; n < 20; ++n) {
          o << (n == 15 ? ",\n" : ", ") << id(2 * i + c[n][0], 2 * j + c[n][1], 2 * k + c[n][2]);
        }
        o << "\n";
      }
  o << "*MATERIAL, NAME=STEEL\n*ELASTIC\n" << b.E << ", " << b.nu << "\n*DENSITY\n"
    << b.density << "\n*SOLID SECTION, ELSET=EALL, MATERIAL=STEEL\n";
  o << "*STEP\n*FREQUENCY\n" << b.modes << "\n*NODE FILE\nU\n*END STEP\n";
  if (b.matrices) o << "*STEP\n*FREQUENCY, SOLVER=MATRIXSTORAGE\n1\n*END STEP\n";
  return o.str();
}

// Writes dir/job.inp and runs ccx there (quietly); true when job.frd was written.
inline bool runCalculix(const std::string& dir, const std::string& job, const CalculixBeam& b) {
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/" + job + ".inp") << calculixBeamInput(b);
  const std::string command = "cd '" + dir + "' && OMP_NUM_THREADS=1 ccx -i " + job +
                              " > " + job + ".log 2>&1";
  return std::system(command.c_str()) == 0 && std::filesystem::exists(dir + "/" + job + ".frd");
}

// Removes a test's CalculiX directory when the test passed (kept for a look otherwise).
struct CalculixCleanup {
  std::string dir;
  ~CalculixCleanup() {
    if (!::testing::Test::HasFailure()) std::filesystem::remove_all(dir);
  }
};

// A fresh directory for one test's CalculiX job.
inline std::string calculixDirectory(const std::string& name) {
  const std::string dir = (std::filesystem::temp_directory_path() /
                           ("flexmbd-ccx-" + name + "-" + std::to_string(::getpid())))
                              .string();
  std::filesystem::remove_all(dir);
  return dir;
}

}  // namespace flexmbd::test
