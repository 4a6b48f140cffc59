// A joint between two bodies a and b (either may be the ground), as a list of scalar
// equations Phi(q, t) = 0 built from the classic primitives (Haug 1989, ch. 9):
//   point   p_a - p_b = 0 (3 rows)
//   dot1    u_a . w_b = 0 (two body-fixed axes stay perpendicular)
//   dot2    w_b . (p_a - p_b) = c0 + s(t) (a point stays in a plane / moves as prescribed)
//   angle   sin(theta - theta(t)) = 0 about a joint axis (prescribed rotation)
// Each row gives Phi, Phi_q, Phi_t, gamma (Eq. (9) right-hand side) and d(Phi_q^T lambda)/dq.
// A Constraint is frozen after compile; its evaluations write a ConstraintWorkspace (one per
// joint per Data, from makeWorkspace()), so several Data can evaluate it at once.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bodies/formulation.h"
#include "math/expression.h"

namespace flexmbd {

// Coordinates and velocities of the two bodies of a constraint or force element (each body's
// whole q and v), and the system's whole q and v for elements with more sides (a gear).
struct PairState {
  CRefVec qa, qb, va, vb;
  const VecX* q = nullptr;  // the system's q (n), for sides past a and b
  const VecX* v = nullptr;  // the system's v (n)
};

// A marker on a body that an element (joint or force) depends on; marker < 0: no coordinates.
struct Side {
  Body* body = nullptr;
  int marker = -1;
};

// Terms of a constraint at one (t, q, v); J is rows x pairSize(): the columns are the marker
// coordinates of a, then those of b.
struct ConstraintTerms {
  VecX phi, phi_t, gamma;
  MatX J;
};

enum class RowKind { Point, Dot1, Dot2, Angle, Distance, Screw, Coupler };

// A vector of a composite row's dot products: a side's marker quantity, or (minus >= 0) the
// position of `side` minus the position of side `minus`.
struct Operand {
  int side = 0;
  Quantity q = Quantity::Position;
  int minus = -1;
};
// A scalar u . w of two operands: what the distance, screw and coupler rows are functions of.
struct DotScalar {
  Operand u, w;
};
constexpr int kMaxScalars = 6;  // per composite row (a three-joint coupler of rotations)

// What one evaluation of a constraint writes: the markers' kinematics over the pair's
// coordinates and the drives' own evaluators (an Expression is not shared between threads).
struct ConstraintWorkspace {
  struct Kin {  // a marker quantity over the pair's coordinates
    Vec3 x;
    MatX J, Jv;  // 3 x pairSize, zero outside columns [col, col + n) (its side's)
    // J v and Jv v, the velocity and the acceleration's quadratic part (by evaluate)
    Vec3 xd = Vec3::Zero(), xq = Vec3::Zero();
    int col = 0, n = 0;
  };
  std::vector<Kin> kin;                     // side x Quantity (a, b, then further sides)
  VecX v_ab;                                // pairSize: the markers' velocities, a's first
  MatX Jd, Jw;                              // 3 x pairSize: d(p_a - p_b)/dq, d(w)/dq
  std::vector<std::optional<Expression>> drive;  // per row of the joint's list: its drive
  struct Op {  // an operand's value and Jacobians (3 x pairSize), as a Kin
    Vec3 x;
    MatX J, Jv;
    Vec3 xd = Vec3::Zero(), xq = Vec3::Zero();
    int col = 0, n = 0;
  } op[2];
  MatX sJ;                       // kMaxScalars x pairSize: the composite row's scalars' J
  double sval[kMaxScalars] = {}, srate[kMaxScalars] = {}, squad[kMaxScalars] = {};
  // Per row, per coupler term: the angle at the last evaluation (rad, accumulated over turns;
  // consecutive evaluations are taken to differ by less than pi).
  std::vector<double> unwrapped;
};

// One term of a coupler row: joint i's rotation (sides 2i, 2i+1: the angle of side 2i's x
// axis about side 2i+1's z axis, accumulated over turns) or translation (along 2i+1's z).
struct CouplerTerm {
  bool rotation = true;
  double coefficient = 1.0;
  double offset = 0.0;  // translation at t = 0 (m)
};

struct ConstraintRow {
  RowKind kind = RowKind::Point;
  Quantity axis_a = Quantity::AxisX;  // dot1: axis on a
  Quantity axis_b = Quantity::AxisZ;  // dot1, dot2: axis on b
  double offset = 0.0;                // dot2: c0; distance: length L; screw: c0
  double lead = 0.0;                  // screw: advance along b's z per radian (m)
  std::optional<Expression> drive;    // dot2 s(t), angle theta(t)
  std::vector<CouplerTerm> terms;     // coupler: sum_i c_i x_i = 0
};

class Constraint final {
 public:
  Constraint(std::string name, std::string type, Body* a, int marker_a, Body* b, int marker_b,
             std::vector<ConstraintRow> rows);
  // A constraint over several sides (a gear: the two sides of each joint it relates).
  Constraint(std::string name, std::string type, std::vector<Side> sides,
             std::vector<ConstraintRow> rows);

  const std::string& name() const { return name_; }
  const std::string& type() const { return type_; }
  const Body& bodyA() const { return *sides_[0].body; }
  const Body& bodyB() const { return *sides_[1].body; }
  int markerA() const { return sides_[0].marker; }
  int markerB() const { return sides_[1].marker; }
  int rows() const { return rows_count_; }
  // The sides (a, b, and for a gear more): the columns of J are their marker coordinates in
  // this order.
  int sideCount() const { return static_cast<int>(sides_.size()); }
  const Body& sideBody(int i) const { return *sides_[i].body; }
  const std::vector<int>& sideDeps(int i) const {
    return sides_[i].body->markerCoordinates(sides_[i].marker);
  }
  // Local coordinates of a and b the equations depend on (the markers'), and their count.
  const std::vector<int>& depsA() const { return sideDeps(0); }
  const std::vector<int>& depsB() const { return sideDeps(1); }
  int pairSize() const { return pair_size_; }

  // Scratch for evaluate / addHessian, sized for this joint (allocates: at Data creation).
  ConstraintWorkspace makeWorkspace() const;
  // Fills out (sized by the caller: rows, rows x pairSize).
  void evaluate(double t, const PairState& s, ConstraintTerms& out, ConstraintWorkspace& ws) const;
  // Adds d(Phi_q^T lambda)/dq (pairSize x pairSize) to H.
  void addHessian(double t, const PairState& s, const CRefVec& lambda, RefMat H,
                  ConstraintWorkspace& ws) const;

 private:
  using Kin = ConstraintWorkspace::Kin;
  // with_rates: also each quantity's J v and Jv v (evaluate needs them, addHessian not).
  void evalKinematics(const PairState& s, ConstraintWorkspace& ws, bool with_rates) const;
  static Kin& kin(ConstraintWorkspace& ws, bool on_a, Quantity q) {
    return ws.kin[(on_a ? 0 : 4) + static_cast<int>(q)];
  }
  static Kin& kin(ConstraintWorkspace& ws, int side, Quantity q) {
    return ws.kin[4 * side + static_cast<int>(q)];
  }
  void setUp();
  static std::vector<DotScalar> compositeScalars(const ConstraintRow& r);
  const ConstraintWorkspace::Op& operand(const Operand& o, int slot,
                                         ConstraintWorkspace& ws) const;
  void evalScalars(size_t row, ConstraintWorkspace& ws) const;
  // phi, its first and second derivatives in the row's scalars (f_i, f_ij: row-major k x k).
  void composite(size_t row, const ConstraintRow& r, ConstraintWorkspace& ws, double& phi,
                 double* f1, double* f2, bool update) const;
  CRefVec sideQ(const PairState& s, int i) const;
  CRefVec sideV(const PairState& s, int i) const;
  Vec3 drivenAxis(double c, double sn, ConstraintWorkspace& ws) const;
  void addBodyHessian(bool on_a, Quantity q, const PairState& s, const Vec3& f, RefMat H) const;
  void addSideHessian(int side, Quantity q, const PairState& s, const Vec3& f, RefMat H) const;
  void evaluateComposite(size_t row, int i, ConstraintTerms& out, ConstraintWorkspace& ws) const;
  void addCompositeHessian(size_t row, const PairState& s, double lambda, RefMat H,
                           ConstraintWorkspace& ws) const;

  std::string name_, type_;
  std::vector<Side> sides_;
  std::vector<int> side_col_;  // first column of each side in J
  int pair_size_ = 0;
  std::vector<ConstraintRow> rows_;
  int rows_count_ = 0;
  std::vector<bool> needed_;  // which quantities the rows use (side x Quantity)
  std::vector<std::vector<DotScalar>> row_scalars_;  // per row: a composite row's scalars
};

}  // namespace flexmbd
