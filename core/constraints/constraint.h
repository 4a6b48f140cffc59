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
// whole q and v).
struct PairState {
  CRefVec qa, qb, va, vb;
};

// Terms of a constraint at one (t, q, v); J is rows x pairSize(): the columns are the marker
// coordinates of a, then those of b.
struct ConstraintTerms {
  VecX phi, phi_t, gamma;
  MatX J;
};

enum class RowKind { Point, Dot1, Dot2, Angle };

// What one evaluation of a constraint writes: the markers' kinematics over the pair's
// coordinates and the drives' own evaluators (an Expression is not shared between threads).
struct ConstraintWorkspace {
  struct Kin {  // a marker quantity over the pair's coordinates
    Vec3 x;
    MatX J, Jv;  // 3 x pairSize
  };
  Kin kin[8];                               // (a | b) x Quantity
  VecX v_ab;                                // pairSize: the markers' velocities, a's first
  MatX Jd, Jw;                              // 3 x pairSize: d(p_a - p_b)/dq, d(w)/dq
  std::vector<std::optional<Expression>> drive;  // per row of the joint's list: its drive
};

struct ConstraintRow {
  RowKind kind = RowKind::Point;
  Quantity axis_a = Quantity::AxisX;  // dot1: axis on a
  Quantity axis_b = Quantity::AxisZ;  // dot1, dot2: axis on b
  double offset = 0.0;                // dot2: c0
  std::optional<Expression> drive;    // dot2 s(t), angle theta(t)
};

class Constraint final {
 public:
  Constraint(std::string name, std::string type, Body* a, int marker_a, Body* b, int marker_b,
             std::vector<ConstraintRow> rows);

  const std::string& name() const { return name_; }
  const std::string& type() const { return type_; }
  const Body& bodyA() const { return *a_; }
  const Body& bodyB() const { return *b_; }
  int markerA() const { return ma_; }
  int markerB() const { return mb_; }
  int rows() const { return rows_count_; }
  // Local coordinates of a and b the equations depend on (the markers'), and their count.
  const std::vector<int>& depsA() const { return a_->markerCoordinates(ma_); }
  const std::vector<int>& depsB() const { return b_->markerCoordinates(mb_); }
  int pairSize() const { return static_cast<int>(depsA().size() + depsB().size()); }

  // Scratch for evaluate / addHessian, sized for this joint (allocates: at Data creation).
  ConstraintWorkspace makeWorkspace() const;
  // Fills out (sized by the caller: rows, rows x pairSize).
  void evaluate(double t, const PairState& s, ConstraintTerms& out, ConstraintWorkspace& ws) const;
  // Adds d(Phi_q^T lambda)/dq (pairSize x pairSize) to H.
  void addHessian(double t, const PairState& s, const CRefVec& lambda, RefMat H,
                  ConstraintWorkspace& ws) const;

 private:
  using Kin = ConstraintWorkspace::Kin;
  void evalKinematics(const PairState& s, ConstraintWorkspace& ws) const;
  static Kin& kin(ConstraintWorkspace& ws, bool on_a, Quantity q) {
    return ws.kin[(on_a ? 0 : 4) + static_cast<int>(q)];
  }
  Vec3 drivenAxis(double c, double sn, ConstraintWorkspace& ws) const;
  void addBodyHessian(bool on_a, Quantity q, const PairState& s, const Vec3& f, RefMat H) const;

  std::string name_, type_;
  Body* a_;
  Body* b_;
  int ma_, mb_;
  std::vector<ConstraintRow> rows_;
  int rows_count_ = 0;
  bool needed_[8] = {};  // which quantities the rows use (positions, axes of a and b)
};

}  // namespace flexmbd
