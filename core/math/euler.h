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
  const double e0 = p[0], e1 = p[1], e2 = p[2], e3 = p[3];
  const double d = 2 * e0 * e0 - 1;
  Mat3 m;
  m << d + 2 * e1 * e1, 2 * (e1 * e2 - e0 * e3), 2 * (e1 * e3 + e0 * e2),  //
      2 * (e1 * e2 + e0 * e3), d + 2 * e2 * e2, 2 * (e2 * e3 - e0 * e1),   //
      2 * (e1 * e3 - e0 * e2), 2 * (e2 * e3 + e0 * e1), d + 2 * e3 * e3;
  return m;
}

// A(p) s without forming A: (2 e0^2 - 1) s + 2 e (e . s) + 2 e0 (e x s).
inline Vec3 rotate(const Vec4& p, const Vec3& s) {
  const double e0 = p[0];
  const Vec3 e = p.tail<3>();
  return (2 * e0 * e0 - 1) * s + 2 * (e.dot(s) * e + e0 * e.cross(s));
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
  const double e0 = p[0], e1 = p[1], e2 = p[2], e3 = p[3];
  const double s1 = s[0], s2 = s[1], s3 = s[2];
  const double es = e1 * s1 + e2 * s2 + e3 * s3;
  // Column 0: 2 (2 e0 s + e x s); columns 1..3: 2 ((e . s) I + e s^T - e0 skew(s)).
  Mat34 m;
  m << 2 * (2 * e0 * s1 + (e2 * s3 - e3 * s2)), 2 * (es + e1 * s1), 2 * (e1 * s2 + e0 * s3),
      2 * (e1 * s3 - e0 * s2),  //
      2 * (2 * e0 * s2 + (e3 * s1 - e1 * s3)), 2 * (e2 * s1 - e0 * s3), 2 * (es + e2 * s2),
      2 * (e2 * s3 + e0 * s1),  //
      2 * (2 * e0 * s3 + (e1 * s2 - e2 * s1)), 2 * (e3 * s1 + e0 * s2), 2 * (e3 * s2 - e0 * s1),
      2 * (es + e3 * s3);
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

// d(Jp(p, s)^T f)/dp (4x4): constant in p since Jp is linear in p, and symmetric:
// [4 f.s, 2 (s x f)^T; 2 (s x f), 2 (f s^T + s f^T)].
inline Mat4 JpHessian(const Vec3& s, const Vec3& f) {
  const Vec3 c = 2 * s.cross(f);
  Mat4 h;
  h(0, 0) = 4 * f.dot(s);
  h.block<1, 3>(0, 1) = c.transpose();
  h.block<3, 1>(1, 0) = c;
  h.block<3, 3>(1, 1) = 2 * (f * s.transpose() + s * f.transpose());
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
