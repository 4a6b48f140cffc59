#include "constraints/constraint.h"

#include <algorithm>
#include <cmath>

namespace flexmbd {

namespace {
int rowCount(RowKind k) { return k == RowKind::Point ? 3 : 1; }

// x^T J (1 x pairSize) for a 3 x pairSize J, as a sum of J's rows: no product kernel for
// these small sizes.
auto rowTimes(const Vec3& x, const MatX& J) {
  return x[0] * J.row(0) + x[1] * J.row(1) + x[2] * J.row(2);
}

// A marker quantity's rates xd = J v and xq = Jv v; J and Jv are zero outside its columns.
void rates(ConstraintWorkspace::Kin& x, const VecX& v) {
  x.xd.setZero();
  x.xq.setZero();
  for (int c = x.col; c < x.col + x.n; ++c) {
    x.xd += x.J.block<3, 1>(0, c) * v[c];
    x.xq += x.Jv.block<3, 1>(0, c) * v[c];
  }
}

// H += l (X^T Y + Y^T X) for two 3 x pairSize Jacobians, X zero outside the columns
// [xc, xc + xn) and Y outside [yc, yc + yn): only the blocks they couple are touched, and
// each product x_i . y_j is formed once for both.
void addCross(RefMat H, double l, const MatX& X, int xc, int xn, const MatX& Y, int yc, int yn) {
  for (int j = yc; j < yc + yn; ++j)
    for (int i = xc; i < xc + xn; ++i) {
      const double h = l * X.block<3, 1>(0, i).dot(Y.block<3, 1>(0, j));
      H(i, j) += h;
      H(j, i) += h;
    }
}
template <class U, class W>
void addCross(RefMat H, double l, const U& u, const W& w) {
  addCross(H, l, u.J, u.col, u.n, w.J, w.col, w.n);
}
}  // namespace

Constraint::Constraint(std::string name, std::string type, Body* a, int marker_a, Body* b,
                       int marker_b, std::vector<ConstraintRow> rows)
    : Constraint(std::move(name), std::move(type), {Side{a, marker_a}, Side{b, marker_b}},
                 std::move(rows)) {}

Constraint::Constraint(std::string name, std::string type, std::vector<Side> sides,
                       std::vector<ConstraintRow> rows)
    : name_(std::move(name)), type_(std::move(type)), sides_(std::move(sides)),
      rows_(std::move(rows)) {
  setUp();
}

// Column layout, row count, the scalars of the composite rows and the quantities they read.
void Constraint::setUp() {
  for (int i = 0; i < sideCount(); ++i) {
    side_col_.push_back(pair_size_);
    pair_size_ += static_cast<int>(sideDeps(i).size());
  }
  needed_.assign(4 * sides_.size(), false);
  for (const auto& r : rows_) rows_count_ += rowCount(r.kind);
  auto need = [&](int side, Quantity q) { needed_[4 * side + static_cast<int>(q)] = true; };
  for (const auto& r : rows_) {
    const bool positions = r.kind == RowKind::Point || r.kind == RowKind::Dot2;
    if (positions) need(0, Quantity::Position), need(1, Quantity::Position);
    if (r.kind == RowKind::Dot1) need(0, r.axis_a), need(1, r.axis_b);
    if (r.kind == RowKind::Dot2) need(1, r.axis_b);
    if (r.kind == RowKind::Angle)
      need(0, Quantity::AxisX), need(1, Quantity::AxisX), need(1, Quantity::AxisY);
    row_scalars_.push_back(compositeScalars(r));
    for (const auto& sc : row_scalars_.back())
      for (const Operand* o : {&sc.u, &sc.w}) {
        need(o->side, o->q);
        if (o->minus >= 0) need(o->minus, Quantity::Position);
      }
  }
}

ConstraintWorkspace Constraint::makeWorkspace() const {
  ConstraintWorkspace ws;
  const int n = pairSize();
  ws.kin.resize(4 * sides_.size());
  for (auto& k : ws.kin) {
    k.J = MatX::Zero(3, n);
    k.Jv = MatX::Zero(3, n);
  }
  ws.v_ab = VecX::Zero(n);
  ws.Jd = ws.Jw = MatX::Zero(3, n);
  for (auto& o : ws.op) o.J = o.Jv = MatX::Zero(3, n);
  ws.sJ = MatX::Zero(kMaxScalars, n);
  ws.unwrapped.assign(rows_.size() * 3, 0.0);
  for (const auto& r : rows_) ws.drive.push_back(r.drive);
  return ws;
}

CRefVec Constraint::sideQ(const PairState& s, int i) const {
  if (i == 0) return s.qa;
  if (i == 1) return s.qb;
  return s.q->segment(sides_[i].body->offset(), sides_[i].body->size());
}
CRefVec Constraint::sideV(const PairState& s, int i) const {
  if (i == 0) return s.va;
  if (i == 1) return s.vb;
  return s.v->segment(sides_[i].body->offset(), sides_[i].body->size());
}

// Values and Jacobians of every side's marker positions and axes, over the sides' columns.
void Constraint::evalKinematics(const PairState& s, ConstraintWorkspace& ws,
                                bool with_rates) const {
  for (int side = 0; side < sideCount(); ++side) {
    const Body& body = *sides_[side].body;
    const int col = side_col_[side], n = static_cast<int>(sideDeps(side).size());
    const CRefVec q = sideQ(s, side), v = sideV(s, side);
    gather(v, sideDeps(side), ws.v_ab.segment(col, n));
    for (int k = 0; k < 4; ++k) {
      if (!needed_[side * 4 + k]) continue;
      Kin& x = kin(ws, side, static_cast<Quantity>(k));
      body.kinematics(static_cast<Quantity>(k), sides_[side].marker, q, v, x.x,
                      x.J.middleCols(col, n), x.Jv.middleCols(col, n));
      x.col = col, x.n = n;
      if (with_rates) rates(x, ws.v_ab);
    }
  }
}

void Constraint::evaluate(double t, const PairState& s, ConstraintTerms& out,
                          ConstraintWorkspace& ws) const {
  evalKinematics(s, ws, true);
  const Kin& pa = kin(ws, true, Quantity::Position);
  const Kin& pb = kin(ws, false, Quantity::Position);
  const Vec3 d = pa.x - pb.x;
  ws.Jd = pa.J - pb.J;
  const MatX& Jd = ws.Jd;
  const Vec3 dd = pa.xd - pb.xd;
  const Vec3 ddq = pa.xq - pb.xq;  // d_ddot minus Jd a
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
        out.J.row(i) = rowTimes(w.x, u.J) + rowTimes(u.x, w.J);
        out.phi_t[i] = 0.0;
        out.gamma[i] = -(w.x.dot(u.xq) + u.x.dot(w.xq) + 2 * u.xd.dot(w.xd));
        break;
      }
      case RowKind::Dot2: {
        const Kin& w = kin(ws, false, r.axis_b);
        const double st = drive ? (*drive)(t) : 0.0;
        out.phi[i] = w.x.dot(d) - r.offset - st;
        out.J.row(i) = rowTimes(d, w.J) + rowTimes(w.x, Jd);
        out.phi_t[i] = drive ? -drive->dt(t) : 0.0;
        out.gamma[i] = -(d.dot(w.xq) + w.x.dot(ddq) + 2 * w.xd.dot(dd)) +
                       (drive ? drive->dt2(t) : 0.0);
        break;
      }
      case RowKind::Distance:
      case RowKind::Screw:
      case RowKind::Coupler:
        evaluateComposite(ri, i, out, ws);
        break;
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
        const Vec3& xad = xa.xd;
        out.phi[i] = xa.x.dot(w);
        out.J.row(i) = rowTimes(w, xa.J) + rowTimes(xa.x, Jw);
        out.phi_t[i] = xa.x.dot(w_t);
        const Vec3 wqd = c * yb.xq - sn * xb.xq;
        const double quad = w.dot(xa.xq) + xa.x.dot(wqd) + 2 * xad.dot(c * yb.xd - sn * xb.xd);
        const double mixed = w_t.dot(xad) - xa.x.dot(sn * yb.xd + c * xb.xd) * thd;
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

void Constraint::addSideHessian(int side, Quantity q, const PairState& s, const Vec3& f,
                                RefMat H) const {
  const int c = side_col_[side], n = static_cast<int>(sideDeps(side).size());
  sides_[side].body->addKinematicsHessian(q, sides_[side].marker, sideQ(s, side), f,
                                          H.block(c, c, n, n));
}

void Constraint::addBodyHessian(bool on_a, Quantity q, const PairState& s, const Vec3& f,
                                RefMat H) const {
  addSideHessian(on_a ? 0 : 1, q, s, f, H);
}

// Composite rows (distance, screw, coupler): Phi = f(sigma_1..k) of dot products
// sigma = u . w of marker quantities. With sigma_ddot = J_sigma a + quad_sigma:
//   J = sum f_i J_i,  gamma = -(sum f_i quad_i + sum f_ij sigma_dot_i sigma_dot_j),
//   d(J^T lambda)/dq = lambda (sum f_i d(J_i^T)/dq + sum f_ij J_i^T J_j).

std::vector<DotScalar> Constraint::compositeScalars(const ConstraintRow& r) {
  using Q = Quantity;
  const Operand d{0, Q::Position, 1};
  switch (r.kind) {
    case RowKind::Distance:  // d . d
      return {{d, d}};
    case RowKind::Screw:  // x_a . x_b, x_a . y_b, z_b . d
      return {{{0, Q::AxisX}, {1, Q::AxisX}}, {{0, Q::AxisX}, {1, Q::AxisY}}, {{1, Q::AxisZ}, d}};
    case RowKind::Coupler: {
      std::vector<DotScalar> out;
      for (size_t k = 0; k < r.terms.size(); ++k) {
        const int a = static_cast<int>(2 * k), b = a + 1;
        if (r.terms[k].rotation) {
          out.push_back({{a, Q::AxisX}, {b, Q::AxisX}});
          out.push_back({{a, Q::AxisX}, {b, Q::AxisY}});
        } else {
          out.push_back({{b, Q::AxisZ}, {a, Q::Position, b}});
        }
      }
      return out;
    }
    default:
      return {};
  }
}

// An operand's value and Jacobians: a kinematics entry, or a difference of two positions
// (written to ws.op[slot]).
const ConstraintWorkspace::Op& Constraint::operand(const Operand& o, int slot,
                                                   ConstraintWorkspace& ws) const {
  ConstraintWorkspace::Op& out = ws.op[slot];
  const Kin& x = kin(ws, o.side, o.q);
  if (o.minus < 0) {
    out.x = x.x;
    out.J = x.J;
    out.Jv = x.Jv;
    out.xd = x.xd, out.xq = x.xq;
    out.col = x.col, out.n = x.n;
  } else {
    const Kin& m = kin(ws, o.minus, Quantity::Position);
    out.x = x.x - m.x;
    out.J = x.J - m.J;
    out.Jv = x.Jv - m.Jv;
    out.xd = x.xd - m.xd, out.xq = x.xq - m.xq;
    out.col = std::min(x.col, m.col);
    out.n = std::max(x.col + x.n, m.col + m.n) - out.col;
  }
  return out;
}

// Values, Jacobians (rows of ws.sJ), rates and quadratic terms of a row's scalars.
void Constraint::evalScalars(size_t row, ConstraintWorkspace& ws) const {
  const VecX& v = ws.v_ab;
  const auto& sc = row_scalars_[row];
  for (size_t k = 0; k < sc.size(); ++k) {
    const ConstraintWorkspace::Op& u = operand(sc[k].u, 0, ws);
    const ConstraintWorkspace::Op& w = operand(sc[k].w, 1, ws);
    ws.sval[k] = u.x.dot(w.x);
    ws.sJ.row(k) = rowTimes(w.x, u.J) + rowTimes(u.x, w.J);
    ws.srate[k] = ws.sJ.row(k).dot(v);
    ws.squad[k] = w.x.dot(u.xq) + u.x.dot(w.xq) + 2 * u.xd.dot(w.xd);
  }
}

void Constraint::composite(size_t row, const ConstraintRow& r, ConstraintWorkspace& ws,
                           double& phi, double* f1, double* f2, bool update) const {
  const int k = static_cast<int>(row_scalars_[row].size());
  std::fill(f1, f1 + k, 0.0);
  std::fill(f2, f2 + k * k, 0.0);
  const double* sv = ws.sval;
  switch (r.kind) {
    case RowKind::Distance: {  // (d . d - L^2) / (2 L): the length error to first order
      const double L = r.offset;
      phi = (sv[0] - L * L) / (2 * L);
      f1[0] = 1 / (2 * L);
      break;
    }
    case RowKind::Screw: {  // sin(theta_a - (z_b . d - c0) / lead)
      const double th = (sv[2] - r.offset) / r.lead, c = std::cos(th), sn = std::sin(th);
      const double l = r.lead;
      phi = c * sv[1] - sn * sv[0];
      f1[0] = -sn;
      f1[1] = c;
      f1[2] = -(sn * sv[1] + c * sv[0]) / l;
      f2[0 * 3 + 2] = f2[2 * 3 + 0] = -c / l;
      f2[1 * 3 + 2] = f2[2 * 3 + 1] = -sn / l;
      f2[2 * 3 + 2] = (sn * sv[0] - c * sv[1]) / (l * l);
      break;
    }
    case RowKind::Coupler: {  // sum_i c_i x_i
      phi = 0.0;
      int j = 0;
      for (size_t t = 0; t < r.terms.size(); ++t) {
        const CouplerTerm& term = r.terms[t];
        if (!term.rotation) {  // translation z_b . d - offset
          phi += term.coefficient * (sv[j] - term.offset);
          f1[j] = term.coefficient;
          ++j;
          continue;
        }
        // Rotation atan2(s, c), unwrapped against the last evaluation.
        const double c = sv[j], sn = sv[j + 1], r2 = c * c + sn * sn;
        double& last = ws.unwrapped[3 * row + t];
        double th = std::atan2(sn, c);
        th += 2 * M_PI * std::round((last - th) / (2 * M_PI));
        if (update) last = th;
        const double cf = term.coefficient;
        phi += cf * th;
        f1[j] = -cf * sn / r2;
        f1[j + 1] = cf * c / r2;
        const double r4 = r2 * r2;
        f2[j * k + j] = cf * 2 * c * sn / r4;
        f2[(j + 1) * k + j + 1] = -cf * 2 * c * sn / r4;
        f2[j * k + j + 1] = f2[(j + 1) * k + j] = cf * (sn * sn - c * c) / r4;
        j += 2;
      }
      break;
    }
    default:
      phi = 0.0;
  }
}

void Constraint::evaluateComposite(size_t row, int i, ConstraintTerms& out,
                                   ConstraintWorkspace& ws) const {
  const ConstraintRow& r = rows_[row];
  const int k = static_cast<int>(row_scalars_[row].size());
  evalScalars(row, ws);
  double phi, f1[kMaxScalars], f2[kMaxScalars * kMaxScalars];
  composite(row, r, ws, phi, f1, f2, true);
  out.phi[i] = phi;
  out.phi_t[i] = 0.0;
  out.J.row(i).setZero();
  double g = 0.0;
  for (int a = 0; a < k; ++a) {
    out.J.row(i) += f1[a] * ws.sJ.row(a);
    g += f1[a] * ws.squad[a];
    for (int b = 0; b < k; ++b) g += f2[a * k + b] * ws.srate[a] * ws.srate[b];
  }
  out.gamma[i] = -g;
}

void Constraint::addCompositeHessian(size_t row, const PairState& s, double lambda, RefMat H,
                                     ConstraintWorkspace& ws) const {
  const ConstraintRow& r = rows_[row];
  const auto& sc = row_scalars_[row];
  const int k = static_cast<int>(sc.size());
  evalScalars(row, ws);
  double phi, f1[kMaxScalars], f2[kMaxScalars * kMaxScalars];
  composite(row, r, ws, phi, f1, f2, false);
  auto sideHessian = [&](const Operand& o, const Vec3& f) {
    if (o.minus < 0) {
      addSideHessian(o.side, o.q, s, f, H);
    } else {
      addSideHessian(o.side, Quantity::Position, s, f, H);
      addSideHessian(o.minus, Quantity::Position, s, -f, H);
    }
  };
  for (int a = 0; a < k; ++a) {
    const double l = lambda * f1[a];
    for (int b = 0; b < k; ++b)
      if (f2[a * k + b] != 0.0)
        H.noalias() += (lambda * f2[a * k + b]) * ws.sJ.row(a).transpose() * ws.sJ.row(b);
    if (l == 0.0) continue;
    // d(J_sigma^T)/dq for sigma = u . w: J_u^T J_w + J_w^T J_u + the bodies' curvature.
    const ConstraintWorkspace::Op& u = operand(sc[a].u, 0, ws);
    const ConstraintWorkspace::Op& w = operand(sc[a].w, 1, ws);
    addCross(H, l, u, w);
    sideHessian(sc[a].u, l * w.x);
    sideHessian(sc[a].w, l * u.x);
  }
}

void Constraint::addHessian(double t, const PairState& s, const CRefVec& lambda, RefMat H,
                            ConstraintWorkspace& ws) const {
  evalKinematics(s, ws, false);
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
        addCross(H, l, u, w);
        addBodyHessian(true, r.axis_a, s, l * w.x, H);
        addBodyHessian(false, r.axis_b, s, l * u.x, H);
        break;
      }
      case RowKind::Dot2: {
        const double l = lambda[i];
        const Kin& w = kin(ws, false, r.axis_b);
        // Jd = pa.J - pb.J, the two on their own sides' columns.
        addCross(H, l, w, pa);
        addCross(H, -l, w, pb);
        addBodyHessian(false, r.axis_b, s, l * d, H);
        addBodyHessian(true, Quantity::Position, s, l * w.x, H);
        addBodyHessian(false, Quantity::Position, s, -l * w.x, H);
        break;
      }
      case RowKind::Distance:
      case RowKind::Screw:
      case RowKind::Coupler:
        addCompositeHessian(ri, s, lambda[i], H, ws);
        break;
      case RowKind::Angle: {
        const double l = lambda[i];
        const double th = (*ws.drive[ri])(t);
        const double c = std::cos(th), sn = std::sin(th);
        const Kin& xa = kin(ws, true, Quantity::AxisX);
        const Vec3 w = drivenAxis(c, sn, ws);
        const Kin& xb = kin(ws, false, Quantity::AxisX);
        addCross(H, l, xa.J, xa.col, xa.n, ws.Jw, xb.col, xb.n);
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
