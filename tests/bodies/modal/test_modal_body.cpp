// The modal (FFRF) body on a synthetic basis: random mass points with random mode shapes, so
// that no term of the invariants vanishes by symmetry. References: the kinetic energy summed
// point by point, Lagrange's equations by finite differences of that energy, and central
// differences of every Jacobian.
#include <gtest/gtest.h>

#include <random>

#include "bodies/modal/modal_body.h"
#include "support/fixture.h"

namespace flexmbd {
namespace {

using euler::Vec4;
using test::fdJacobian;
using test::relError;

struct Synthetic {
  ModalBodyData data;
  std::vector<MassPoint> points;
};

MatX randomMatrix(std::mt19937& rng, int r, int c, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  MatX m(r, c);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) m(i, j) = u(rng);
  return m;
}

// n modes on 6 mass points with random masses, positions, rotary inertias and shapes.
ModalBodyData synthetic(int n, unsigned seed = 3) {
  std::mt19937 rng(seed);
  ModalBodyData d;
  for (int k = 0; k < 6; ++k) {
    MassPoint p;
    p.m = 0.5 + 0.1 * k;
    p.u0 = randomMatrix(rng, 3, 1, 0.8);
    const MatX B = randomMatrix(rng, 3, 3, 0.1);
    p.J = B * B.transpose() + 0.01 * Mat3::Identity();
    p.Phi = randomMatrix(rng, 3, n, 0.5);
    p.Psi = randomMatrix(rng, 3, n, 0.7);
    d.basis.mass_points.push_back(p);
  }
  const MatX B = randomMatrix(rng, n, n, 1.0);
  d.basis.Kaa = 100 * (B * B.transpose() + MatX::Identity(n, n));
  d.basis.frequencies_hz = VecX::Ones(n);
  const auto pts = d.basis.mass_points;
  d.basis.at = [pts](double s, double) {
    const MassPoint& p = pts[static_cast<size_t>(s * 5.0 + 0.5)];
    return ModalPoint{p.u0, p.Phi, p.Psi};
  };
  d.r0 = Vec3(0.1, -0.2, 0.3);
  d.p0 = Vec4(0.9, 0.1, -0.3, 0.2).normalized();
  d.beta = 0.01;
  d.alpha = 0.3;
  return d;
}

// A random state: unit p, p_dot with p^T p_dot = 0, modal coordinates of order 0.1.
void randomState(int n, VecX& q, VecX& v, VecX& a, unsigned seed = 11) {
  std::mt19937 rng(seed);
  q = randomMatrix(rng, 7 + n, 1, 0.3);
  v = randomMatrix(rng, 7 + n, 1, 1.5);
  a = randomMatrix(rng, 7 + n, 1, 2.0);
  Vec4 p = Vec4(0.8, -0.2, 0.4, 0.3).normalized();
  q.segment<4>(3) = p;
  Vec4 pd = v.segment<4>(3);
  v.segment<4>(3) = pd - p.dot(pd) * p;
}

// The body's residual M(q) a - Q(q, v) (the 7 + 3 coordinates of the synthetic body).
VecX residual(const ModalBody& body, const VecX& q, const VecX& v, const VecX& a, const Vec3& g) {
  VecX R = VecX::Zero(q.size()), Q = VecX::Zero(q.size());
  body.addMassTimes(q, a, R);
  body.addForces(q, v, g, Q);
  return R - Q;
}

// Kinetic energy summed point by point: x_dot = r_dot + A (omega x u + Phi a_dot), plus the
// rotary energy of each point's own inertia with its angular velocity omega + Psi a_dot.
double pointwiseKinetic(const ModalBodyData& d, const VecX& q, const VecX& v) {
  const int n = d.basis.modes();
  const Vec4 p = q.segment<4>(3);
  const Mat3 A = euler::A(p);
  const Vec3 w = 2 * euler::G(p) * v.segment<4>(3);
  double T = 0.0;
  for (const MassPoint& k : d.basis.mass_points) {
    const Vec3 u = k.u0 + k.Phi * q.tail(n);
    const Vec3 xd = v.head<3>() + A * (w.cross(u) + k.Phi * v.tail(n));
    const Vec3 wk = w + k.Psi * v.tail(n);
    T += 0.5 * k.m * xd.squaredNorm() + 0.5 * wk.dot(k.J * wk);
  }
  return T;
}

TEST(ModalBody, KineticEnergyAndMassMatrixMatchThePointSums) {
  const ModalBodyData d = synthetic(3);
  ModalBody body("b", d);
  VecX q, v, a;
  randomState(3, q, v, a);
  EXPECT_NEAR(body.kineticEnergy(q, v), pointwiseKinetic(d, q, v), 1e-12);
  // M from the iteration matrix (cM = 1) against M v from addMassTimes.
  std::vector<MatX> blocks{MatX::Zero(10, 10)};
  body.addIterationMatrix(q, v, a, Vec3::Zero(), 1, 0, 0, blocks);
  VecX Mv = VecX::Zero(10);
  body.addMassTimes(q, v, Mv);
  EXPECT_LT((blocks[0] * v - Mv).norm(), 1e-12 * Mv.norm());
  EXPECT_LT((blocks[0] - blocks[0].transpose()).norm(), 1e-12);
  // Potential energy against the point sum.
  const Vec3 g(0.3, -1.0, -9.81);
  double V = 0.0;
  for (const MassPoint& k : d.basis.mass_points)
    V -= k.m * g.dot(q.head<3>() + euler::A(q.segment<4>(3)) * (k.u0 + k.Phi * q.tail(3)));
  EXPECT_NEAR(body.potentialEnergy(q, g), V, 1e-12);
}

// Lagrange: M a - Q = d/dt(dT/dv) - dT/dq + dV/dq + K a + D v, up to a multiple of p in the
// Euler parameter rows (the normalization constraint's reaction).
TEST(ModalBody, EquationsOfMotionAreLagrangesEquationsOfThePointMasses) {
  const ModalBodyData d = synthetic(3);
  ModalBody body("b", d);
  VecX q, v, a;
  randomState(3, q, v, a);
  const Vec3 g(0.3, -1.0, -9.81);
  const VecX R = residual(body, q, v, a, g);
  // Reference from the energies alone.
  const auto T = [&](const VecX& qq, const VecX& vv) { return pointwiseKinetic(d, qq, vv); };
  const auto dTdv = [&](const VecX& qq, const VecX& vv) {
    return fdJacobian([&](const VecX& x) { return VecX::Constant(1, T(qq, x)); }, vv)
        .transpose()
        .eval();
  };
  const double h = 1e-5;
  const VecX ddt = (dTdv(q + h * v, v + h * a) - dTdv(q - h * v, v - h * a)) / (2 * h);
  const VecX dTdq =
      fdJacobian([&](const VecX& x) { return VecX::Constant(1, T(x, v)); }, q).transpose();
  const VecX dVdq = fdJacobian([&](const VecX& x) {
                      return VecX::Constant(1, body.potentialEnergy(x, g));
                    }, q).transpose();
  VecX ref = ddt - dTdq + dVdq;
  const MatX Dm = d.alpha * ModalInvariants(d.basis).Maa + d.beta * d.basis.Kaa;
  ref.tail(3) += d.basis.Kaa * q.tail(3) + Dm * v.tail(3);
  VecX diff = R - ref;
  const Vec4 p = q.segment<4>(3);
  diff.segment<4>(3) -= p.dot(diff.segment<4>(3)) * p;
  EXPECT_LT(diff.norm(), 1e-5 * ref.norm()) << "R   " << R.transpose() << "\nref " << ref.transpose();
}

TEST(ModalBody, IterationMatrixMatchesFiniteDifferences) {
  const ModalBodyData d = synthetic(3);
  ModalBody body("b", d);
  VecX q, v, a;
  randomState(3, q, v, a);
  const Vec3 g(0.3, -1.0, -9.81);
  std::vector<MatX> K{MatX::Zero(10, 10)}, C{MatX::Zero(10, 10)};
  body.addIterationMatrix(q, v, a, g, 0, 1, 0, K);
  body.addIterationMatrix(q, v, a, g, 0, 0, 1, C);
  const MatX Kfd = fdJacobian([&](const VecX& x) { return residual(body, x, v, a, g); }, q);
  const MatX Cfd = fdJacobian([&](const VecX& x) { return residual(body, q, x, a, g); }, v);
  EXPECT_LT(relError(K[0], Kfd), 1e-6) << "K\n" << K[0] << "\nfd\n" << Kfd;
  EXPECT_LT(relError(C[0], Cfd), 1e-6) << "C\n" << C[0] << "\nfd\n" << Cfd;
}

TEST(ModalBody, GeometricStiffeningTermsMatchFiniteDifferences) {
  // With stiffening the residual depends on r_dd too: the mass block is checked against
  // differences of M(q) a in a, and K, C as above.
  ModalBodyData d = synthetic(3);
  std::mt19937 rng(5);
  const MatX B1 = randomMatrix(rng, 3, 3, 1.0), B2 = randomMatrix(rng, 3, 3, 1.0);
  d.KG1 = B1 + B1.transpose();
  d.KG2 = B2 * B2.transpose();
  ModalBody body("b", d);
  VecX q, v, a;
  randomState(3, q, v, a);
  const Vec3 g(0.3, -1.0, -9.81);
  std::vector<MatX> K{MatX::Zero(10, 10)}, C{MatX::Zero(10, 10)}, M{MatX::Zero(10, 10)};
  body.addIterationMatrix(q, v, a, g, 0, 1, 0, K);
  body.addIterationMatrix(q, v, a, g, 0, 0, 1, C);
  body.addIterationMatrix(q, v, a, g, 1, 0, 0, M);
  const auto inQ = [&](const VecX& x) { return residual(body, x, v, a, g); };
  const auto inV = [&](const VecX& x) { return residual(body, q, x, a, g); };
  const auto inA = [&](const VecX& x) { return residual(body, q, v, x, g); };
  EXPECT_LT(relError(K[0], fdJacobian(inQ, q)), 1e-6);
  EXPECT_LT(relError(C[0], fdJacobian(inV, v)), 1e-6);
  EXPECT_LT(relError(M[0], fdJacobian(inA, a)), 1e-6);
  // The stiffening part is no kinetic energy.
  EXPECT_NEAR(body.kineticEnergy(q, v), pointwiseKinetic(d, q, v), 1e-12);
}

TEST(ModalBody, MarkerKinematicsMatchFiniteDifferences) {
  const ModalBodyData d = synthetic(3);
  ModalBody body("b", d);
  MarkerSpec ms;
  ms.s = 0.4;
  ms.R_W = euler::A(Vec4(0.5, 0.5, -0.5, 0.5));
  const int m = body.addMarker(ms);
  VecX q, v, a;
  randomState(3, q, v, a);
  for (Quantity what : {Quantity::Position, Quantity::AxisX, Quantity::AxisY, Quantity::AxisZ}) {
    const auto x = [&](const VecX& qq) {
      Vec3 out;
      MatX J(3, 10), Jv(3, 10);
      body.kinematics(what, m, qq, v, out, J, Jv);
      return VecX(out);
    };
    const auto Jtimes = [&](const VecX& qq, const VecX& y) {
      Vec3 out;
      MatX J(3, 10), Jv(3, 10);
      body.kinematics(what, m, qq, v, out, J, Jv);
      return (J * y).eval();
    };
    Vec3 x0;
    MatX J(3, 10), Jv(3, 10);
    body.kinematics(what, m, q, v, x0, J, Jv);
    EXPECT_LT(relError(J, fdJacobian(x, q)), 1e-8);
    EXPECT_LT(relError(Jv, fdJacobian([&](const VecX& qq) { return Jtimes(qq, v); }, q)), 1e-7);
    // Hessian of J^T f.
    const Vec3 f(0.7, -1.1, 0.4);
    MatX H = MatX::Zero(10, 10);
    body.addKinematicsHessian(what, m, q, f, H);
    const MatX Hfd = fdJacobian([&](const VecX& qq) {
      Vec3 out;
      MatX JJ(3, 10), JJv(3, 10);
      body.kinematics(what, m, qq, v, out, JJ, JJv);
      return (JJ.transpose() * f).eval();
    }, q);
    EXPECT_LT(relError(H, Hfd), 1e-7);
  }
  // Angular Jacobian: the marker axes turn with omega = Jw v, to first order in a (a = 0 here).
  q.tail(3).setZero();
  MatX Jw(3, 10);
  body.angularJacobian(m, q, Jw);
  const Vec3 w = Jw * v;
  for (Quantity what : {Quantity::AxisX, Quantity::AxisY, Quantity::AxisZ}) {
    Vec3 x0;
    MatX J(3, 10), Jv(3, 10);
    body.kinematics(what, m, q, v, x0, J, Jv);
    EXPECT_LT((J * v - w.cross(x0)).norm(), 1e-12);
  }
  const Vec3 T(0.3, 0.2, -0.9);
  MatX H = MatX::Zero(10, 10);
  q.tail(3) << 0.1, -0.2, 0.05;
  body.addAngularHessian(m, q, T, H);
  const MatX Hfd = fdJacobian([&](const VecX& qq) {
    MatX JJ(3, 10);
    body.angularJacobian(m, qq, JJ);
    return (JJ.transpose() * T).eval();
  }, q);
  EXPECT_LT(relError(H, Hfd), 1e-7);
}

TEST(ModalBody, OneWorkspaceAcrossStatesGivesWhatAFreshOneGives) {
  // Reference: the same evaluations with a new workspace each (nothing cached). The
  // workspace keeps the frame and the invariants of the last state; changing only p, only
  // p_dot, only the modal coordinates or their rates must each be seen.
  const ModalBodyData d = synthetic(3);
  ModalBody body("b", d);
  VecX q, v, a;
  randomState(3, q, v, a);
  const Vec3 g(0.3, -1.0, -9.81);
  const auto ws = body.makeWorkspace();
  const auto evaluate = [&](Workspace& w, VecX& Q, MatX& K, VecX& Ma) {
    Q = VecX::Zero(10), Ma = VecX::Zero(10);
    std::vector<MatX> blocks{MatX::Zero(10, 10)};
    body.addForces(q, v, g, Q, w);
    body.addIterationMatrix(q, v, a, g, 1.0, 0.7, 0.3, blocks, w);
    body.addMassTimes(q, a, Ma, w);
    K = blocks[0];
  };
  for (int change = 0; change < 5; ++change) {
    if (change == 1) q.segment<4>(3) = Vec4(0.7, 0.3, -0.1, 0.6).normalized();
    if (change == 2) v.segment<4>(3) *= -0.5;
    if (change == 3) q.tail(3) *= 1.7;
    if (change == 4) v.tail(3) *= -2.0;
    VecX Q1, Q2, M1, M2;
    MatX K1, K2;
    evaluate(*ws, Q1, K1, M1);
    evaluate(*body.makeWorkspace(), Q2, K2, M2);
    EXPECT_EQ(Q1, Q2) << change;
    EXPECT_EQ(K1, K2) << change;
    EXPECT_EQ(M1, M2) << change;
  }
}

TEST(ModalBody, MarkerAccelerationTermHoldsOffTheUnitSphere) {
  // Reference: finite differences of J(q) v. Newton iterates have |p| != 1, and Jv (the
  // A_dot of A(p) as written) must stay its exact derivative there.
  const ModalBodyData d = synthetic(3);
  ModalBody body("b", d);
  MarkerSpec ms;
  ms.s = 0.7;
  const int m = body.addMarker(ms);
  VecX q, v, a;
  randomState(3, q, v, a);
  q.segment<4>(3) *= 1.05;
  v.segment<4>(3) += 0.2 * q.segment<4>(3);  // p . p_dot != 0
  for (Quantity what : {Quantity::Position, Quantity::AxisY}) {
    const auto Jtimes = [&](const VecX& qq) {
      Vec3 out;
      MatX J(3, 10), Jv(3, 10);
      body.kinematics(what, m, qq, v, out, J, Jv);
      return (J * v).eval();
    };
    Vec3 x0;
    MatX J(3, 10), Jv(3, 10);
    body.kinematics(what, m, q, v, x0, J, Jv);
    EXPECT_LT(relError(Jv, fdJacobian(Jtimes, q)), 1e-7);
  }
}

// With no modes the modal body is the rigid body of the same mass points.
TEST(ModalBody, WithoutModesItIsTheRigidBody) {
  ModalBodyData d = synthetic(0);
  ModalBody body("b", d);
  VecX q, v, a;
  randomState(0, q, v, a);
  EXPECT_NEAR(body.kineticEnergy(q, v), pointwiseKinetic(d, q, v), 1e-12);
  EXPECT_EQ(body.size(), 7);
}

}  // namespace
}  // namespace flexmbd
