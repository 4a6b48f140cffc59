#include "constraints/constraint.h"

#include <cmath>

namespace flexmbd {

namespace {
int rowCount(RowKind k) { return k == RowKind::Point ? 3 : 1; }
}  // namespace

Constraint::Constraint(std::string name, std::string type, Body* a, int marker_a, Body* b,
                       int marker_b, std::vector<ConstraintRow> rows)
    : name_(std::move(name)), type_(std::move(type)), a_(a), b_(b), ma_(marker_a),
      mb_(marker_b), rows_(std::move(rows)) {
  for (const auto& r : rows_) rows_count_ += rowCount(r.kind);
  // Quantities each row kind reads: index (0 | 4) + Quantity.
  auto need = [&](bool on_a, Quantity q) { needed_[(on_a ? 0 : 4) + static_cast<int>(q)] = true; };
  for (const auto& r : rows_) {
    const bool positions = r.kind == RowKind::Point || r.kind == RowKind::Dot2;
    if (positions) need(true, Quantity::Position), need(false, Quantity::Position);
    if (r.kind == RowKind::Dot1) need(true, r.axis_a), need(false, r.axis_b);
    if (r.kind == RowKind::Dot2) need(false, r.axis_b);
    if (r.kind == RowKind::Angle)
      need(true, Quantity::AxisX), need(false, Quantity::AxisX), need(false, Quantity::AxisY);
  }
}

ConstraintWorkspace Constraint::makeWorkspace() const {
  ConstraintWorkspace ws;
  const int n = pairSize();
  for (auto& k : ws.kin) {
    k.J = MatX::Zero(3, n);
    k.Jv = MatX::Zero(3, n);
  }
  ws.v_ab = VecX::Zero(n);
  ws.Jd = ws.Jw = MatX::Zero(3, n);
  for (const auto& r : rows_) ws.drive.push_back(r.drive);
  return ws;
}

// Values and Jacobians of both markers' positions and axes, over [q_a, q_b].
void Constraint::evalKinematics(const PairState& s, ConstraintWorkspace& ws) const {
  const int na = static_cast<int>(depsA().size()), nb = static_cast<int>(depsB().size());
  gather(s.va, depsA(), ws.v_ab.head(na));
  gather(s.vb, depsB(), ws.v_ab.tail(nb));
  for (int side = 0; side < 2; ++side) {
    const bool on_a = side == 0;
    const Body& body = on_a ? *a_ : *b_;
    const int col = on_a ? 0 : na, n = on_a ? na : nb;
    for (int k = 0; k < 4; ++k) {
      if (!needed_[side * 4 + k]) continue;
      Kin& q = kin(ws, on_a, static_cast<Quantity>(k));
      body.kinematics(static_cast<Quantity>(k), on_a ? ma_ : mb_, on_a ? s.qa : s.qb,
                      on_a ? s.va : s.vb, q.x, q.J.middleCols(col, n), q.Jv.middleCols(col, n));
    }
  }
}

void Constraint::evaluate(double t, const PairState& s, ConstraintTerms& out,
                          ConstraintWorkspace& ws) const {
  evalKinematics(s, ws);
  const VecX& v = ws.v_ab;
  const Kin& pa = kin(ws, true, Quantity::Position);
  const Kin& pb = kin(ws, false, Quantity::Position);
  const Vec3 d = pa.x - pb.x;
  ws.Jd = pa.J - pb.J;
  const MatX& Jd = ws.Jd;
  const Vec3 dd = Jd * v;
  const Vec3 ddq = pa.Jv * v - pb.Jv * v;  // d_ddot minus Jd a
  int i = 0;
  for (size_t ri = 0; ri < rows_.size(); ++ri) {
    const ConstraintRow& r = rows_[ri];
    std::optional<Expression>& drive = ws.drive[ri];
    switch (r.kind) {
      case RowKind::Point:
        out.phi.segment<3>(i) = d;
        out.J.middleRows(i, 3) = Jd;
        out.phi_t.segment<3>(i).setZero();
        out.gamma.segment<3>(i) = -ddq;
        break;
      case RowKind::Dot1: {
        const Kin& u = kin(ws, true, r.axis_a);
        const Kin& w = kin(ws, false, r.axis_b);
        out.phi[i] = u.x.dot(w.x);
        out.J.row(i).noalias() = w.x.transpose() * u.J;
        out.J.row(i).noalias() += u.x.transpose() * w.J;
        out.phi_t[i] = 0.0;
        out.gamma[i] = -(w.x.dot(u.Jv * v) + u.x.dot(w.Jv * v) + 2 * (u.J * v).dot(w.J * v));
        break;
      }
      case RowKind::Dot2: {
        const Kin& w = kin(ws, false, r.axis_b);
        const double st = drive ? (*drive)(t) : 0.0;
        out.phi[i] = w.x.dot(d) - r.offset - st;
        out.J.row(i).noalias() = d.transpose() * w.J;
        out.J.row(i).noalias() += w.x.transpose() * Jd;
        out.phi_t[i] = drive ? -drive->dt(t) : 0.0;
        out.gamma[i] = -(d.dot(w.Jv * v) + w.x.dot(ddq) + 2 * (w.J * v).dot(dd)) +
                       (drive ? drive->dt2(t) : 0.0);
        break;
      }
      case RowKind::Angle: {
        // Phi = x_a . (c y_b - s x_b) = sin(theta_actual - theta(t)).
        const double th = (*drive)(t), thd = drive->dt(t), thdd = drive->dt2(t);
        const double c = std::cos(th), sn = std::sin(th);
        const Kin& xa = kin(ws, true, Quantity::AxisX);
        const Kin& xb = kin(ws, false, Quantity::AxisX);
        const Kin& yb = kin(ws, false, Quantity::AxisY);
        const Vec3 w = drivenAxis(c, sn, ws);
        const MatX& Jw = ws.Jw;
        const Vec3 w_t = -(sn * yb.x + c * xb.x) * thd;
        const Vec3 w_tt = -(c * yb.x - sn * xb.x) * thd * thd - (sn * yb.x + c * xb.x) * thdd;
        const Vec3 xad = xa.J * v;
        out.phi[i] = xa.x.dot(w);
        out.J.row(i).noalias() = w.transpose() * xa.J;
        out.J.row(i).noalias() += xa.x.transpose() * Jw;
        out.phi_t[i] = xa.x.dot(w_t);
        const Vec3 wqd = c * (yb.Jv * v) - sn * (xb.Jv * v);
        const double quad = w.dot(xa.Jv * v) + xa.x.dot(wqd) + 2 * xad.dot(Jw * v);
        const double mixed = w_t.dot(xad) - xa.x.dot(sn * (yb.J * v) + c * (xb.J * v)) * thd;
        out.gamma[i] = -quad - 2 * mixed - xa.x.dot(w_tt);
        break;
      }
    }
    i += rowCount(r.kind);
  }
}

// w = cos(theta) y_b - sin(theta) x_b, the axis of b that x_a must stay perpendicular to;
// its Jacobian goes to ws.Jw.
Vec3 Constraint::drivenAxis(double c, double sn, ConstraintWorkspace& ws) const {
  const Kin& xb = kin(ws, false, Quantity::AxisX);
  const Kin& yb = kin(ws, false, Quantity::AxisY);
  ws.Jw = c * yb.J - sn * xb.J;
  return c * yb.x - sn * xb.x;
}

void Constraint::addBodyHessian(bool on_a, Quantity q, const PairState& s, const Vec3& f,
                                RefMat H) const {
  const int na = static_cast<int>(depsA().size()), nb = static_cast<int>(depsB().size());
  if (on_a)
    a_->addKinematicsHessian(q, ma_, s.qa, f, H.topLeftCorner(na, na));
  else
    b_->addKinematicsHessian(q, mb_, s.qb, f, H.bottomRightCorner(nb, nb));
}

void Constraint::addHessian(double t, const PairState& s, const CRefVec& lambda, RefMat H,
                            ConstraintWorkspace& ws) const {
  evalKinematics(s, ws);
  const Kin& pa = kin(ws, true, Quantity::Position);
  const Kin& pb = kin(ws, false, Quantity::Position);
  const Vec3 d = pa.x - pb.x;
  int i = 0;
  for (size_t ri = 0; ri < rows_.size(); ++ri) {
    const ConstraintRow& r = rows_[ri];
    switch (r.kind) {
      case RowKind::Point: {
        const Vec3 l = lambda.segment<3>(i);
        addBodyHessian(true, Quantity::Position, s, l, H);
        addBodyHessian(false, Quantity::Position, s, -l, H);
        break;
      }
      case RowKind::Dot1: {
        const double l = lambda[i];
        const Kin& u = kin(ws, true, r.axis_a);
        const Kin& w = kin(ws, false, r.axis_b);
        H.noalias() += l * u.J.transpose() * w.J;
        H.noalias() += l * w.J.transpose() * u.J;
        addBodyHessian(true, r.axis_a, s, l * w.x, H);
        addBodyHessian(false, r.axis_b, s, l * u.x, H);
        break;
      }
      case RowKind::Dot2: {
        const double l = lambda[i];
        const Kin& w = kin(ws, false, r.axis_b);
        ws.Jd = pa.J - pb.J;
        H.noalias() += l * w.J.transpose() * ws.Jd;
        H.noalias() += l * ws.Jd.transpose() * w.J;
        addBodyHessian(false, r.axis_b, s, l * d, H);
        addBodyHessian(true, Quantity::Position, s, l * w.x, H);
        addBodyHessian(false, Quantity::Position, s, -l * w.x, H);
        break;
      }
      case RowKind::Angle: {
        const double l = lambda[i];
        const double th = (*ws.drive[ri])(t);
        const double c = std::cos(th), sn = std::sin(th);
        const Kin& xa = kin(ws, true, Quantity::AxisX);
        const Vec3 w = drivenAxis(c, sn, ws);
        H.noalias() += l * xa.J.transpose() * ws.Jw;
        H.noalias() += l * ws.Jw.transpose() * xa.J;
        addBodyHessian(true, Quantity::AxisX, s, l * w, H);
        addBodyHessian(false, Quantity::AxisY, s, l * c * xa.x, H);
        addBodyHessian(false, Quantity::AxisX, s, -l * sn * xa.x, H);
        break;
      }
    }
    i += rowCount(r.kind);
  }
}

}  // namespace flexmbd
