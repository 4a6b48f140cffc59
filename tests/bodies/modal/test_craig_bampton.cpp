// The Craig-Bampton interface: the dofs the attachments need, and the rotations the rigid
// motions need. Reference: the rank of the rigid-body modes on the interface (6 when every
// rigid motion moves some interface dof), worked out by hand for points on a line and in a
// plane.
#include <gtest/gtest.h>

#include <vector>

#include "bodies/modal/craig_bampton.h"

namespace flexmbd {
namespace {

using Eigen::MatrixXd;
using Eigen::Vector3d;

// Rigid-body modes of nodes at `points` (6 dofs each): translations e_k, and rotations e_k
// (displacement e_k x p, rotation e_k).
MatrixXd rigidModes(const std::vector<Vector3d>& points) {
  MatrixXd R = MatrixXd::Zero(6 * points.size(), 6);
  for (size_t n = 0; n < points.size(); ++n)
    for (int k = 0; k < 3; ++k) {
      R.block<3, 1>(6 * n, k) = Vector3d::Unit(k);
      R.block<3, 1>(6 * n, 3 + k) = Vector3d::Unit(k).cross(points[n]);
      R(6 * n + 3 + k, 3 + k) = 1;
    }
  return R;
}

TEST(CraigBampton, PointsOnALineGetOneRotationForTheSpinAboutIt) {
  // Nodes 0..4 along x; interface at nodes 1 and 3 (translations only): the turn about x
  // moves neither point, so theta_x of node 1 (the first) joins.
  const std::vector<Vector3d> p = {{-1, 0, 0}, {-0.5, 0, 0}, {0, 0, 0}, {0.5, 0, 0}, {1, 0, 0}};
  const MatrixXd R = rigidModes(p);
  EXPECT_EQ(interfaceDofs({1, 3}, {0, 0}, R), (std::vector<int>{6, 7, 8, 9, 18, 19, 20}));
  // Node 3 needs its rotations: they hold the spin, nothing else joins.
  EXPECT_EQ(interfaceDofs({1, 3}, {0, 1}, R),
            (std::vector<int>{6, 7, 8, 18, 19, 20, 21, 22, 23}));
  // No flags: every node's 6 dofs.
  EXPECT_EQ(interfaceDofs({1, 3}, {}, R).size(), 12u);
  EXPECT_THROW(interfaceDofs({1, 3}, {0}, R), std::invalid_argument);
}

TEST(CraigBampton, ThreePointsOffALineNeedNoRotationAndOnePointNeedsAllThree) {
  // In the plane z = 0: three corners hold every rigid motion by their translations alone;
  // a single point leaves the three turns about it free.
  const std::vector<Vector3d> p = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const MatrixXd R = rigidModes(p);
  EXPECT_EQ(interfaceDofs({0, 1, 2}, {0, 0, 0}, R),
            (std::vector<int>{0, 1, 2, 6, 7, 8, 12, 13, 14}));
  EXPECT_EQ(interfaceDofs({2}, {0}, R), (std::vector<int>{12, 13, 14, 15, 16, 17}));
  // Two corners: the turn about the diagonal through them; one rotation holds it.
  EXPECT_EQ(interfaceDofs({0, 2}, {0, 0}, R).size(), 7u);
}

}  // namespace
}  // namespace flexmbd
