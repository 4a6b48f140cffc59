// Euler parameters p = [e0, e1, e2, e3] (unit quaternion [w, x, y, z]) and the matrices of
// Haug (1989), Computer-Aided Kinematics and Dynamics, ch. 6 and 11:
//   A(p)  rotation matrix (body -> world)
//   E(p)  3x4, omega_W = 2 E(p) p_dot     G(p)  3x4, omega_B = 2 G(p) p_dot
// All of E, G, and Jp (below) are linear in p, which the Jacobian code relies on.
#pragma once

#include <Eigen/Dense>

namespace flexmbd::euler {

using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Mat3 = Eigen::Matrix3d;
using Mat34 = Eigen::Matrix<double, 3, 4>;
using Mat4 = Eigen::Matrix4d;

// Skew-symmetric matrix: skew(a) b = a x b.
inline Mat3 skew(const Vec3& a) {
  Mat3 s;
  s << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return s;
}

inline Mat3 A(const Vec4& p) {
  const double e0 = p[0];
  const Vec3 e = p.tail<3>();
  return (2 * e0 * e0 - 1) * Mat3::Identity() + 2 * (e * e.transpose() + e0 * skew(e));
}

inline Mat34 E(const Vec4& p) {
  Mat34 m;
  m.col(0) = -p.tail<3>();
  m.rightCols<3>() = skew(p.tail<3>()) + p[0] * Mat3::Identity();
  return m;
}

inline Mat34 G(const Vec4& p) {
  Mat34 m;
  m.col(0) = -p.tail<3>();
  m.rightCols<3>() = -skew(p.tail<3>()) + p[0] * Mat3::Identity();
  return m;
}

// Jp(p, s) = d(A(p) s)/dp, 3x4; linear in p, and Jp(p, s) x = Jp(x, s) p.
inline Mat34 Jp(const Vec4& p, const Vec3& s) {
  const double e0 = p[0];
  const Vec3 e = p.tail<3>();
  Mat34 m;
  m.col(0) = 2 * (2 * e0 * s + e.cross(s));
  m.rightCols<3>() = 2 * (e.dot(s) * Mat3::Identity() + e * s.transpose() - e0 * skew(s));
  return m;
}

// L(y) with G(x)^T y = L(y) x for every x (4x4).
inline Mat4 L(const Vec3& y) {
  Mat4 m;
  m(0, 0) = 0;
  m.block<1, 3>(0, 1) = -y.transpose();
  m.block<3, 1>(1, 0) = y;
  m.block<3, 3>(1, 1) = -skew(y);
  return m;
}

// LE(y) with E(x)^T y = LE(y) x for every x (4x4).
inline Mat4 LE(const Vec3& y) {
  Mat4 m;
  m(0, 0) = 0;
  m.block<1, 3>(0, 1) = -y.transpose();
  m.block<3, 1>(1, 0) = y;
  m.block<3, 3>(1, 1) = skew(y);
  return m;
}

// d(Jp(p, s)^T f)/dp (4x4): constant in p since Jp is linear in p.
inline Mat4 JpHessian(const Vec3& s, const Vec3& f) {
  Mat4 h;
  for (int k = 0; k < 4; ++k) h.col(k) = Jp(Vec4::Unit(k), s).transpose() * f;
  return h;
}

// Unit quaternion of a rotation matrix (Shepperd's method, w >= 0).
inline Vec4 fromMatrix(const Mat3& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  Vec4 p(q.w(), q.x(), q.y(), q.z());
  return p[0] < 0 ? Vec4(-p) : p;
}

}  // namespace flexmbd::euler
