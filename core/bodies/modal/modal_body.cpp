#include "bodies/modal/modal_body.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "bodies/rigid/euler_frame.h"

namespace flexmbd {

using euler::Mat34;
using euler::Vec4;
using euler::skew;

namespace {

constexpr int kR = 0, kP = 3, kA = 7;  // offsets of r, p and a in the body's q

// d(A(p)^T y)/dp (3 x 4): A(p)^T = A(p*) with p* = [e0, -e], and Jp is linear in p.
Mat34 JpT(const Vec4& p, const Vec3& y) {
  const Vec4 pc(p[0], -p[1], -p[2], -p[3]);
  Mat34 m = euler::Jp(pc, y);
  m.rightCols<3>() *= -1;
  return m;
}

// A_dot = d A(p)/dt of A(p) = (2 e0^2 - 1) 1 + 2 (e e^T + e0 skew(e)), for any p (Newton
// iterates are not unit): column k is Jp(p, e_k) p_dot.
Mat3 Adot(const Vec4& p, const Vec4& pd) {
  const double e0 = p[0], d0 = pd[0];
  const Vec3 e = p.tail<3>(), d = pd.tail<3>();
  return 4 * e0 * d0 * Mat3::Identity() +
         2 * (d * e.transpose() + e * d.transpose() + d0 * skew(e) + e0 * skew(d));
}

}  // namespace

ModalBody::ModalBody(std::string name, ModalBodyData data)
    : Body(std::move(name)), data_(std::move(data)), n_(data_.basis.modes()), inv_(data_.basis),
      all_(allCoordinates(7 + n_)) {
  data_.p0.normalize();
  gs_ = n_ > 0 && data_.KG1.rows() == n_ && data_.KG2.rows() == n_;
  D_ = data_.alpha * inv_.Maa + data_.beta * data_.basis.Kaa;
}

ModalWorkspace::ModalWorkspace(int n)
    : s(n), a(n), ad(n), add(n), tmp(n), R(7 + n), trdP(n), trZ(n), trV(n), dfr_a(3, n),
      dfp_a(3, n), dfp_ad(3, n), dRa_w(n, 3), Kaa(n, n), Caa(n, n), dJw(3, n),
      KG1a(VecX::Zero(n)), KG2a(VecX::Zero(n)) {}

std::unique_ptr<Workspace> ModalBody::makeWorkspace() const {
  return std::make_unique<ModalWorkspace>(n_);
}

void ModalBody::coordinateScale(RefVec s) const {
  // Modal coordinate j: 1 / (the largest displacement per unit a_j of the body's material),
  // a lump's displacement being the RMS over its own mass, translation plus the rotation of
  // its rotary inertia: d^2 = |Phi_j|^2 + Psi_j^T J Psi_j / m. With the rotation counted, a
  // torsion mode of a beam (no translation of the centreline: Phi_j is round-off) gets the
  // motion of its sections, not 1 / round-off.
  s.setOnes();
  for (int j = 0; j < n_; ++j) {
    double peak2 = 0.0;
    for (const MassPoint& k : data_.basis.mass_points) {
      double d2 = k.Phi.col(j).squaredNorm();
      if (k.m > 0) d2 += k.Psi.col(j).dot(k.J * k.Psi.col(j)) / k.m;
      peak2 = std::max(peak2, d2);
    }
    for (const ModalPoint& k : data_.basis.nodes)
      peak2 = std::max(peak2, k.Phi.col(j).squaredNorm());
    if (peak2 > 0 && std::isfinite(peak2)) s[kA + j] = 1.0 / std::sqrt(peak2);
  }
}

void ModalBody::initialState(RefVec q, RefVec v) const {
  q.setZero();
  v.setZero();
  frame::initialState(data_.r0, data_.p0, data_.v0, data_.omega0, q, v);
}

int ModalBody::addMarker(const MarkerSpec& spec) {
  const Mat3 A0 = euler::A(data_.p0);
  ModalPoint pt;
  if (spec.node >= 0) {  // an FE node, with its own mode shapes
    if (spec.node >= static_cast<int>(data_.basis.nodes.size()))
      throw std::invalid_argument("modal body '" + name() + "' has no node " +
                                  std::to_string(spec.node));
    pt = data_.basis.nodes[spec.node];
  } else if (spec.s >= 0 || spec.u >= 0) {
    pt = data_.basis.at(spec.s >= 0 ? spec.s : spec.u, spec.v);
  } else {  // a point of the floating frame itself
    pt.u0 = A0.transpose() * (spec.p_W - data_.r0);
    pt.Phi = MatX::Zero(3, n_);
    pt.Psi = MatX::Zero(3, n_);
  }
  if (pt.Phi.cols() != n_ || pt.Psi.cols() != n_)
    throw std::invalid_argument("modal body '" + name() + "': mode shapes at a point have " +
                                std::to_string(pt.Phi.cols()) + " columns, expected " +
                                std::to_string(n_));
  const Mat3 R_B = A0.transpose() * spec.R_W;
  Marker m;
  m.w0[0] = pt.u0;
  m.W[0] = pt.Phi;
  for (int i = 0; i < 3; ++i) {
    m.w0[i + 1] = R_B.col(i);
    m.W[i + 1] = -skew(R_B.col(i)) * pt.Psi;
  }
  m.Psi = pt.Psi;
  markers_.push_back(std::move(m));
  return static_cast<int>(markers_.size()) - 1;
}

void ModalBody::kinematics(Quantity what, int marker, const CRefVec& q, const CRefVec& v,
                           Vec3& x, RefMat J, RefMat Jv) const {
  const Marker& mk = markers_[marker];
  const int k = static_cast<int>(what);
  const Vec4 p = q.segment<4>(kP), pd = v.segment<4>(kP);
  const Mat3 A = euler::A(p);
  Vec3 w = mk.w0[k];
  Vec3 Wad = Vec3::Zero();
  if (n_ > 0) {
    w.noalias() += mk.W[k] * q.tail(n_);
    Wad.noalias() = mk.W[k] * v.tail(n_);
  }
  const bool point = what == Quantity::Position;
  // x = delta r + A w; J v = delta r_dot + Jp(p, w) p_dot + A W a_dot.
  x = A * w;
  if (point) x += q.segment<3>(kR);
  if (point)
    J.leftCols<3>().setIdentity();
  else
    J.leftCols<3>().setZero();
  J.middleCols<4>(kP) = euler::Jp(p, w);
  Jv.leftCols<3>().setZero();
  Jv.middleCols<4>(kP) = euler::Jp(pd, w) + euler::Jp(p, Wad);
  if (n_ > 0) {
    J.rightCols(n_).noalias() = A * mk.W[k];
    Jv.rightCols(n_).noalias() = Adot(p, pd) * mk.W[k];
  }
}

void ModalBody::addKinematicsHessian(Quantity what, int marker, const CRefVec& q, const Vec3& f,
                                     RefMat H) const {
  const Marker& mk = markers_[marker];
  const int k = static_cast<int>(what);
  const Vec4 p = q.segment<4>(kP);
  Vec3 w = mk.w0[k];
  if (n_ > 0) w.noalias() += mk.W[k] * q.tail(n_);
  // J^T f = [delta f; Jp(p, w)^T f; W^T A^T f]: the p-a blocks are d(W^T A^T f)/dp =
  // W^T JpT(p, f) and its transpose (Jp(p, W_j)^T f, one column per mode).
  H.block<4, 4>(kP, kP) += euler::JpHessian(w, f);
  if (n_ == 0) return;
  const Mat34 Jf = JpT(p, f);
  H.block(kA, kP, n_, 4) += mk.W[k].transpose().lazyProduct(Jf);
  H.block(kP, kA, 4, n_) += Jf.transpose().lazyProduct(mk.W[k]);
}

void ModalBody::angularJacobian(int marker, const CRefVec& q, RefMat Jw) const {
  const Vec4 p = q.segment<4>(kP);
  Jw.leftCols<3>().setZero();
  Jw.middleCols<4>(kP) = 2 * euler::E(p);
  if (n_ > 0) Jw.rightCols(n_).noalias() = euler::A(p) * markers_[marker].Psi;
}

void ModalBody::addAngularHessian(int marker, const CRefVec& q, const Vec3& T, RefMat H) const {
  const Vec4 p = q.segment<4>(kP);
  H.block<4, 4>(kP, kP) += 2 * euler::LE(T);
  if (n_ > 0) H.block(kA, kP, n_, 4).noalias() += markers_[marker].Psi.transpose() * JpT(p, T);
}

bool ModalBody::wrenchAt(int marker, const CRefVec& q, const CRefVec& Q, Vec3& F, Vec3& T) const {
  // As for a rigid body, from the frame rows, at the point's current body-axes position.
  Vec3 w = markers_[marker].w0[0];
  if (n_ > 0) w.noalias() += markers_[marker].W[0] * q.tail(n_);
  frame::wrench(q.segment<4>(kP), w, Q, F, T);
  return true;
}

const ModalFrame& ModalBody::frameAt(const CRefVec& q, const CRefVec* v,
                                     ModalWorkspace& ws) const {
  ModalFrame& f = ws.frame;
  const Vec4 p = q.segment<4>(kP);
  if (!f.valid || p != f.p) {
    f.p = p;
    f.A = euler::A(p);
    f.G = euler::G(p);
    f.valid = true;
    f.rates = false;
  }
  if (v && (!f.rates || v->segment<4>(kP) != f.pd)) {
    f.pd = v->segment<4>(kP);
    f.w = 2 * f.G * f.pd;
    f.rates = true;
  }
  return f;
}

void ModalBody::evaluateAt(const CRefVec& q, const CRefVec& v, ModalWorkspace& ws) const {
  frameAt(q, &v, ws);
  ws.a = q.tail(n_);
  ws.ad = v.tail(n_);
  ws.s.positions(inv_, ws.a);
  ws.s.velocities(inv_, ws.ad);
  if (gs_) {
    ws.KG1a.noalias() = data_.KG1 * ws.a;
    ws.KG2a.noalias() = data_.KG2 * ws.a;
  }
}

void ModalBody::residualAtRest(const Vec3& g, RefVec R, const ModalWorkspace& ws) const {
  const Mat3& A = ws.frame.A;
  const Mat34& G = ws.frame.G;
  const Vec3& w = ws.frame.w;
  const Vec3 b = -A.transpose() * g;
  const ModalState& s = ws.s;
  // Frame translation and rotation.
  R.segment<3>(kR) += A * (w.cross(w.cross(s.S)) + 2 * w.cross(s.S1ad)) - inv_.m * g;
  Vec3 H_w = s.W.trace() * w - s.W * w;
  Vec3 Jw_R1ad = s.J * w;
  if (n_ > 0) Jw_R1ad.noalias() += inv_.R1 * ws.ad;
  R.segment<4>(kP) += 2 * G.transpose() * (s.S.cross(b) + w.cross(Jw_R1ad) + 2 * H_w);
  if (n_ == 0) return;
  // Modal coordinates: c + 2 e + S1^T b + K a + D a_dot.
  auto Ra = R.tail(n_);
  const Mat3 N = w * w.transpose() - w.squaredNorm() * Mat3::Identity();
  for (int al = 0; al < 3; ++al)
    for (int be = 0; be < 3; ++be) Ra += N(al, be) * s.V[al][be];
  for (int g3 = 0; g3 < 3; ++g3) Ra -= 2 * w[g3] * s.Xad[g3];
  Ra.noalias() += inv_.S1.transpose() * b;
  Ra.noalias() += data_.basis.Kaa * ws.a;
  Ra.noalias() += D_ * ws.ad;
  // Geometric stiffening by the axial inertial loads (the r_dd part is in addMassTimes).
  if (gs_) Ra += b[0] * ws.KG1a + (w[1] * w[1] + w[2] * w[2]) * ws.KG2a;
}

void ModalBody::addForces(const CRefVec& q, const CRefVec& v, const Vec3& g, RefVec Q,
                          Workspace& w) const {
  auto& ws = static_cast<ModalWorkspace&>(w);
  evaluateAt(q, v, ws);
  ws.R.setZero();
  residualAtRest(g, ws.R, ws);
  Q -= ws.R;
}

void ModalBody::addMassTimes(const CRefVec& q, const CRefVec& acc, RefVec out,
                             Workspace& w) const {
  auto& ws = static_cast<ModalWorkspace&>(w);
  const ModalFrame& f = frameAt(q, nullptr, ws);
  const Mat3& A = f.A;
  const Mat34& G = f.G;
  ws.a = q.tail(n_);
  ws.s.positions(inv_, ws.a);
  const ModalState& s = ws.s;
  const Vec3 rdd = acc.segment<3>(kR);
  const Vec3 al = 2 * G * acc.segment<4>(kP);
  const Vec3 b = A.transpose() * rdd;
  Vec3 fr = al.cross(s.S), fp = s.S.cross(b) + s.J * al;
  if (n_ > 0) {
    ws.add = acc.tail(n_);
    fr.noalias() += inv_.S1 * ws.add;
    fp.noalias() += s.I * ws.add;
  }
  out.segment<3>(kR) += inv_.m * rdd + A * fr;
  out.segment<4>(kP) += 2 * G.transpose() * fp;
  if (n_ == 0) return;
  auto oa = out.tail(n_);
  oa.noalias() += inv_.S1.transpose() * b;
  oa.noalias() += s.I.transpose() * al;
  oa.noalias() += inv_.Maa * ws.add;
  if (gs_) {
    ws.KG1a.noalias() = data_.KG1 * ws.a;
    oa += b[0] * ws.KG1a;
  }
}

void ModalBody::addIterationMatrix(const CRefVec& q, const CRefVec& v, const CRefVec& acc,
                                   const Vec3& g, double cM, double cK, double cC,
                                   std::vector<MatX>& blocks, Workspace& w) const {
  auto& ws = static_cast<ModalWorkspace&>(w);
  MatX& out = blocks[0];
  const Coefficients c{cM, cK, cC};
  evaluateAt(q, v, ws);
  ws.s.rates(inv_, ws.ad);
  if (n_ > 0) ws.add = acc.tail(n_);
  const TangentTerms t = tangentTerms(ws.frame, v, acc, g, ws.s);
  if (cM != 0.0) addMassMatrix(t, cM, out, ws.s);
  addTranslationRows(t, c, out, ws);
  addRotationRows(t, c, out, ws);
  if (n_ == 0) return;
  addModalRows(t, c, out, ws);
  if (gs_) addGeometricStiffening(t.A, t.b, t.w, t.db_p, t.dw_p, t.dw_pd, cM, cK, cC, out, ws);
}

ModalBody::TangentTerms ModalBody::tangentTerms(const ModalFrame& f, const CRefVec& v,
                                                const CRefVec& acc, const Vec3& g,
                                                const ModalState& s) const {
  TangentTerms t;
  t.p = f.p;
  const Vec4 pd = v.segment<4>(kP), pdd = acc.segment<4>(kP);
  t.A = f.A;
  t.G = f.G;
  t.w = f.w;
  t.al = 2 * t.G * pdd;
  const Vec3 y = acc.segment<3>(kR) - g;
  t.b = t.A.transpose() * y;
  t.Sx = skew(s.S);
  t.wx = skew(t.w);
  t.H = s.W.trace() * Mat3::Identity() - s.W;
  // Derivatives of omega, alpha and b with respect to p, and of omega to p_dot.
  t.dw_p = -2 * euler::G(pd);
  t.dal_p = -2 * euler::G(pdd);
  t.dw_pd = 2 * t.G;
  t.db_p = JpT(t.p, y);
  return t;
}

void ModalBody::addMassMatrix(const TangentTerms& t, double cM, MatX& out,
                              const ModalState& s) const {
  const int n = n_;
  const Mat34 Mrp = -2 * t.A * t.Sx * t.G;
  out.block<3, 3>(kR, kR).diagonal().array() += cM * inv_.m;
  out.block<3, 4>(kR, kP) += cM * Mrp;
  out.block<4, 3>(kP, kR) += cM * Mrp.transpose();
  out.block<4, 4>(kP, kP) += cM * 4 * t.G.transpose() * s.J * t.G;
  if (n == 0) return;
  // (Coefficient-based products: Eigen's GEMM path would allocate for scaled operands.)
  out.block(kR, kA, 3, n) += cM * t.A.lazyProduct(inv_.S1);
  out.block(kA, kR, n, 3) += cM * inv_.S1.transpose().lazyProduct(t.A.transpose());
  out.block(kP, kA, 4, n) += (2 * cM) * t.G.transpose().lazyProduct(s.I);
  out.block(kA, kP, n, 4) += (2 * cM) * s.I.transpose().lazyProduct(t.G);
  out.block(kA, kA, n, n) += cM * inv_.Maa;
}

// Frame translation rows: R_r = m r_dd + A f_r - m g.
void ModalBody::addTranslationRows(const TangentTerms& t, const Coefficients& c, MatX& out,
                                   ModalWorkspace& ws) const {
  const int n = n_;
  const ModalState& s = ws.s;
  const Vec3& w = t.w;
  Vec3 fr = t.al.cross(s.S) + w.cross(w.cross(s.S)) + 2 * w.cross(s.S1ad);
  if (n > 0) fr.noalias() += inv_.S1 * ws.add;
  const Mat3 dfr_w = w.dot(s.S) * Mat3::Identity() + w * s.S.transpose() -
                     2 * s.S * w.transpose() - 2 * skew(s.S1ad);
  out.block<3, 4>(kR, kP) +=
      c.K * (euler::Jp(t.p, fr) + t.A * (-t.Sx * t.dal_p + dfr_w * t.dw_p));
  out.block<3, 4>(kR, kP) += c.C * t.A * dfr_w * t.dw_pd;
  if (n == 0) return;
  ws.dfr_a.noalias() = (skew(t.al) + t.wx * t.wx) * inv_.S1;
  out.block(kR, kA, 3, n) += c.K * t.A.lazyProduct(ws.dfr_a);
  out.block(kR, kA, 3, n) += (2 * c.C) * Mat3(t.A * t.wx).lazyProduct(inv_.S1);
}

// Frame rotation rows: R_p = 2 G^T f_p.
void ModalBody::addRotationRows(const TangentTerms& t, const Coefficients& c, MatX& out,
                                ModalWorkspace& ws) const {
  const int n = n_;
  const ModalState& s = ws.s;
  const Vec3 &w = t.w, &al = t.al;
  Vec3 Jw_R1ad = s.J * w;
  if (n > 0) Jw_R1ad.noalias() += inv_.R1 * ws.ad;
  Vec3 fp = s.S.cross(t.b) + s.J * al + w.cross(Jw_R1ad) + 2 * t.H * w;
  if (n > 0) fp.noalias() += s.I * ws.add;
  const Mat3 dfp_w = t.wx * s.J - skew(Jw_R1ad) + 2 * t.H;
  out.block<4, 4>(kP, kP) +=
      c.K * (2 * euler::L(fp) +
             2 * t.G.transpose() * (t.Sx * t.db_p + s.J * t.dal_p + dfp_w * t.dw_p));
  out.block<4, 4>(kP, kP) += c.C * 2 * t.G.transpose() * dfp_w * t.dw_pd;
  if (n == 0) return;
  // d f_p / d a, row by row: d(J y)/da row gm = tr(dP) y_gm - sum_be dP[gm][be] y_be for
  // y = alpha (and omega, below), plus d(I a_dd)/da row gm = (X[gm] a_dd)^T.
  ws.trdP = s.dP[0][0] + s.dP[1][1] + s.dP[2][2];
  ws.dfp_a.noalias() = -skew(t.b) * inv_.S1;
  for (int gm = 0; gm < 3; ++gm) {
    auto row = ws.dfp_a.row(gm);
    row += al[gm] * ws.trdP.transpose();
    for (int be = 0; be < 3; ++be) row -= al[be] * s.dP[gm][be].transpose();
    ws.tmp.noalias() = inv_.X[gm] * ws.add;
    row += ws.tmp.transpose();
    ws.dJw.row(gm) = w[gm] * ws.trdP.transpose();
    for (int be = 0; be < 3; ++be) ws.dJw.row(gm) -= w[be] * s.dP[gm][be].transpose();
  }
  // omega x d(J omega)/da, then 2 d(H omega)/da and 2 d(H omega)/da_dot.
  ws.dfp_a.noalias() += t.wx * ws.dJw;
  ws.trZ = s.Z[0][0] + s.Z[1][1] + s.Z[2][2];
  ws.trV = s.V[0][0] + s.V[1][1] + s.V[2][2];
  ws.dfp_ad.noalias() = t.wx * inv_.R1;
  for (int gm = 0; gm < 3; ++gm) {
    ws.dfp_a.row(gm) += 2 * w[gm] * ws.trZ.transpose();
    ws.dfp_ad.row(gm) += 2 * w[gm] * ws.trV.transpose();
    for (int be = 0; be < 3; ++be) {
      ws.dfp_a.row(gm) -= 2 * w[be] * s.Z[gm][be].transpose();
      ws.dfp_ad.row(gm) -= 2 * w[be] * s.V[gm][be].transpose();
    }
  }
  out.block(kP, kA, 4, n) += (2 * c.K) * t.G.transpose().lazyProduct(ws.dfp_a);
  out.block(kP, kA, 4, n) += (2 * c.C) * t.G.transpose().lazyProduct(ws.dfp_ad);
}

// Modal rows: R_a = S1^T b + I^T alpha + Maa a_dd + c + 2 e + K a + D a_dot.
void ModalBody::addModalRows(const TangentTerms& t, const Coefficients& c, MatX& out,
                             ModalWorkspace& ws) const {
  const int n = n_;
  const ModalState& s = ws.s;
  const Vec3 &w = t.w, &al = t.al;
  // d(c + 2 e)/d omega, column k.
  for (int k = 0; k < 3; ++k) {
    auto col = ws.dRa_w.col(k);
    col = -2 * w[k] * (s.V[0][0] + s.V[1][1] + s.V[2][2]) - 2 * s.Xad[k];
    for (int be = 0; be < 3; ++be) col += w[be] * (s.V[k][be] + s.V[be][k]);
  }
  out.block(kA, kP, n, 4) += c.K * inv_.S1.transpose().lazyProduct(t.db_p);
  out.block(kA, kP, n, 4) += c.K * s.I.transpose().lazyProduct(t.dal_p);
  out.block(kA, kP, n, 4) += c.K * ws.dRa_w.lazyProduct(t.dw_p);
  out.block(kA, kP, n, 4) += c.C * ws.dRa_w.lazyProduct(t.dw_pd);
  const Mat3 N = w * w.transpose() - w.squaredNorm() * Mat3::Identity();
  ws.Kaa = data_.basis.Kaa;
  ws.Caa = D_;
  for (int gm = 0; gm < 3; ++gm) {
    ws.Kaa -= al[gm] * inv_.X[gm];
    ws.Caa -= 2 * w[gm] * inv_.X[gm];
  }
  for (int a1 = 0; a1 < 3; ++a1)
    for (int be = 0; be < 3; ++be) ws.Kaa += N(a1, be) * inv_.C[a1][be];
  out.block(kA, kA, n, n) += c.K * ws.Kaa + c.C * ws.Caa;
}

void ModalBody::addGeometricStiffening(const Mat3& A, const Vec3& b, const Vec3& w,
                                       const Mat34& db_p, const Mat34& dw_p, const Mat34& dw_pd,
                                       double cM, double cK, double cC, MatX& out,
                                       const ModalWorkspace& ws) const {
  // R_a += (b_x KG1 + (w_y^2 + w_z^2) KG2) a, b = A^T (r_dd - g).
  const int n = n_;
  const double f2 = w[1] * w[1] + w[2] * w[2];
  const Eigen::RowVector4d df2_p = 2 * (w[1] * dw_p.row(1) + w[2] * dw_p.row(2));
  const Eigen::RowVector4d df2_pd = 2 * (w[1] * dw_pd.row(1) + w[2] * dw_pd.row(2));
  out.block(kA, kA, n, n) += cK * (b[0] * data_.KG1 + f2 * data_.KG2);
  out.block(kA, kP, n, 4) += cK * ws.KG1a.lazyProduct(db_p.row(0));
  out.block(kA, kP, n, 4) += cK * ws.KG2a.lazyProduct(df2_p);
  out.block(kA, kP, n, 4) += cC * ws.KG2a.lazyProduct(df2_pd);
  out.block(kA, kR, n, 3) += cM * ws.KG1a.lazyProduct(A.col(0).transpose());
}

double ModalBody::kineticEnergy(const CRefVec& q, const CRefVec& v, Workspace& w) const {
  auto& ws = static_cast<ModalWorkspace&>(w);
  ws.R.setZero();
  addMassTimes(q, v, ws.R, ws);
  double T = 0.5 * v.dot(ws.R);
  // The geometric stiffening term of addMassTimes is a stiffness, not kinetic energy.
  if (gs_) {
    const Vec3 b = euler::A(q.segment<4>(kP)).transpose() * v.segment<3>(kR);
    ws.tmp.noalias() = data_.KG1 * q.tail(n_);
    T -= 0.5 * b[0] * v.tail(n_).dot(ws.tmp);
  }
  return T;
}

double ModalBody::potentialEnergy(const CRefVec& q, const Vec3& g) const {
  Vec3 S = inv_.S0;
  if (n_ > 0) S.noalias() += inv_.S1 * q.tail(n_);
  return -g.dot(inv_.m * q.segment<3>(kR) + euler::A(q.segment<4>(kP)) * S);
}

double ModalBody::strainEnergy(const CRefVec& q, Workspace& w) const {
  auto& ws = static_cast<ModalWorkspace&>(w);
  if (n_ == 0) return 0.0;
  ws.tmp.noalias() = data_.basis.Kaa * q.tail(n_);
  return 0.5 * q.tail(n_).dot(ws.tmp);
}

bool ModalBody::framePose(const CRefVec& q, Vec3& r, Eigen::Vector4d& quat) const {
  r = q.segment<3>(kR);
  quat = q.segment<4>(kP);
  return true;
}

void ModalBody::intrinsicConstraints(const CRefVec& q, const CRefVec& v, RefVec phi,
                                     RefMat Phi_q, RefVec gamma) const {
  frame::normalization(q, v, phi, Phi_q, gamma);
}

void ModalBody::addIntrinsicHessian(const CRefVec& lambda, double c,
                                    std::vector<MatX>& blocks) const {
  frame::addNormalizationHessian(lambda, c, blocks);
}

}  // namespace flexmbd
