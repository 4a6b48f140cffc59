#include "bodies/rigid/rigid_body.h"

#include "bodies/rigid/euler_frame.h"

namespace flexmbd {

using euler::Vec4;

namespace {
Vec4 quat(const CRefVec& q) { return q.segment<4>(3); }
}  // namespace

RigidBody::RigidBody(std::string name, const RigidBodyData& data, std::string formulation)
    : Body(std::move(name)), data_(data), formulation_(std::move(formulation)) {
  data_.p0.normalize();
}

void RigidBody::initialState(RefVec q, RefVec v) const {
  frame::initialState(data_.r0, data_.p0, data_.v0, data_.omega0, q, v);
}

int RigidBody::addMarker(const MarkerSpec& m) {
  const Mat3 A0 = euler::A(data_.p0);
  const Mat3 R_B = A0.transpose() * m.R_W;
  local_B_.push_back({A0.transpose() * (m.p_W - data_.r0), R_B.col(0), R_B.col(1), R_B.col(2)});
  return static_cast<int>(local_B_.size()) - 1;
}

void RigidBody::kinematics(Quantity what, int marker, const CRefVec& q, const CRefVec& v,
                           Vec3& x, RefMat J, RefMat Jv) const {
  const Vec4 p = quat(q);
  const Vec4 pd = v.segment<4>(3);
  const Vec3& s = local(what, marker);
  // x = r + A s (point) or A u (axis); A s is quadratic in p, so d(J v)/dp = Jp(p_dot, s).
  // Fixed-size blocks of the 3 x 7 J and Jv: unrolled stores, no run-time sized copy.
  x = euler::rotate(p, s);
  if (what == Quantity::Position) {
    x += q.head<3>();
    J.block<3, 3>(0, 0).setIdentity();
  } else {
    J.block<3, 3>(0, 0).setZero();
  }
  J.block<3, 4>(0, 3) = euler::Jp(p, s);
  Jv.block<3, 3>(0, 0).setZero();
  Jv.block<3, 4>(0, 3) = euler::Jp(pd, s);
}

void RigidBody::addKinematicsHessian(Quantity what, int marker, const CRefVec&, const Vec3& f,
                                     RefMat H) const {
  H.bottomRightCorner<4, 4>() += euler::JpHessian(local(what, marker), f);
}

void RigidBody::angularJacobian(int, const CRefVec& q, RefMat Jw) const {
  Jw.leftCols<3>().setZero();
  Jw.rightCols<4>() = 2 * euler::E(quat(q));
}

void RigidBody::addAngularHessian(int, const CRefVec&, const Vec3& T, RefMat H) const {
  H.bottomRightCorner<4, 4>() += 2 * euler::LE(T);
}

bool RigidBody::wrenchAt(int marker, const CRefVec& q, const CRefVec& Q, Vec3& F, Vec3& T) const {
  frame::wrench(quat(q), local(Quantity::Position, marker), Q, F, T);
  return true;
}

void RigidBody::addForces(const CRefVec& q, const CRefVec& v, const Vec3& g, RefVec Q,
                          Workspace&) const {
  const Vec4 p = quat(q);
  const Vec4 pd = v.segment<4>(3);
  Q.head<3>() += data_.mass * g;
  // Quadratic velocity force of the Euler parameter form: 8 G(p_dot)^T J G(p_dot) p.
  const euler::Mat34 Gd = euler::G(pd);
  Q.segment<4>(3) += 8 * Gd.transpose() * (data_.inertia * (Gd * p));
}

void RigidBody::addMassTimes(const CRefVec& q, const CRefVec& a, RefVec out, Workspace&) const {
  const euler::Mat34 G = euler::G(quat(q));
  out.head<3>() += data_.mass * a.head<3>();
  out.segment<4>(3) += 4 * G.transpose() * (data_.inertia * (G * a.segment<4>(3)));
}

void RigidBody::addIterationMatrix(const CRefVec& q, const CRefVec& v, const CRefVec& a,
                                   const Vec3&, double cM, double cK, double cC,
                                   std::vector<MatX>& blocks, Workspace&) const {
  MatX& out = blocks[0];
  const Vec4 p = quat(q);
  const Vec4 pd = v.segment<4>(3);
  const Vec4 pdd = a.segment<4>(3);
  const Mat3& J = data_.inertia;
  const euler::Mat34 G = euler::G(p);
  const euler::Mat34 Gd = euler::G(pd);
  auto block = out.bottomRightCorner<4, 4>();
  // Mass matrix.
  out.topLeftCorner<3, 3>().diagonal().array() += cM * data_.mass;
  block += cM * 4 * G.transpose() * J * G;
  if (cK != 0.0) {
    // d(4 G^T J G p_dd)/dp = 4 L(J G p_dd) - 4 G^T J G(p_dd);  d(Q_v)/dp = 8 Gd^T J Gd.
    block += cK * (4 * euler::L(J * (G * pdd)) - 4 * G.transpose() * J * euler::G(pdd) -
                   8 * Gd.transpose() * J * Gd);
  }
  if (cC != 0.0) {
    // Q_v = 8 Gd^T u with u = J Gd p:  dQ_v/dp_dot = 8 L(u) - 8 Gd^T J G(p).
    const Vec3 u = J * (Gd * p);
    block -= cC * (8 * euler::L(u) - 8 * Gd.transpose() * J * G);
  }
}

double RigidBody::kineticEnergy(const CRefVec& q, const CRefVec& v, Workspace&) const {
  const Vec3 omega_B = 2 * euler::G(quat(q)) * v.segment<4>(3);
  return 0.5 * data_.mass * v.head<3>().squaredNorm() + 0.5 * omega_B.dot(data_.inertia * omega_B);
}

double RigidBody::potentialEnergy(const CRefVec& q, const Vec3& g) const {
  return -data_.mass * g.dot(q.head<3>());
}

bool RigidBody::framePose(const CRefVec& q, Vec3& r, Eigen::Vector4d& p) const {
  r = q.head<3>();
  p = quat(q);
  return true;
}

void RigidBody::intrinsicConstraints(const CRefVec& q, const CRefVec& v, RefVec phi, RefMat Phi_q,
                                     RefVec gamma) const {
  frame::normalization(q, v, phi, Phi_q, gamma);
}

void RigidBody::addIntrinsicHessian(const CRefVec& lambda, double c,
                                    std::vector<MatX>& blocks) const {
  frame::addNormalizationHessian(lambda, c, blocks);
}

}  // namespace flexmbd
