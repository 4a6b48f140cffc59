// Modal body: floating frame of reference plus modal coordinates (the seed's Eqs. (1)-(6)).
// q = [r (3), p (4), a (nm)], v = q_dot: r and p place the body frame as for a rigid body
// (Euler parameters, with the normalization row), a are the modal coordinates. A material
// point is at r + A(p) (u0 + Phi a); its frame turns by the small rotation Psi a.
//
// Equations of motion: the exact FFRF equations of the basis's mass points (Shabana, Dynamics
// of Multibody Systems, ch. 5), written with the body-axes angular velocity omega = 2 G p_dot
// and projected on p_dot by 2 G^T, with the inertia shape invariants of ModalInvariants:
//   R_r = m r_dd + A (alpha x S + S1 a_dd + omega x (omega x S) + 2 omega x S1 a_dot) - m g
//   R_p = 2 G^T (S x b + J alpha + I a_dd + omega x (J omega + R1 a_dot) + 2 H omega)
//   R_a = S1^T b + I^T alpha + Maa a_dd + c + 2 e + K a + D a_dot
// with alpha = 2 G p_dd, b = A^T (r_dd - g), H omega = sum m u x (omega x w), c_j = sum m Phi_j .
// (omega x (omega x u)), e_j = sum m Phi_j . (omega x w). M q_dd - Q = R, and the tangent is
// analytic. D is Rayleigh damping alpha Maa + beta K on the modal coordinates. With geometric
// stiffening R_a also has (b_x KG1 + (omega_y^2 + omega_z^2) KG2) a (geometric_stiffening.h),
// whose r_dd part makes the mass matrix slightly unsymmetric.
#pragma once

#include <array>
#include <vector>

#include "bodies/formulation.h"
#include "bodies/modal/modal_basis.h"
#include "bodies/modal/modal_invariants.h"
#include "math/euler.h"

namespace flexmbd {

struct ModalBodyData {
  ModalBasis basis;
  Vec3 r0 = Vec3::Zero();          // m, frame origin in world at t = 0
  Eigen::Vector4d p0{1, 0, 0, 0};  // frame orientation at t = 0
  Vec3 v0 = Vec3::Zero();          // m/s, velocity of the frame origin
  Vec3 omega0 = Vec3::Zero();      // rad/s, world axes
  double alpha = 0.0;              // 1/s, mass-proportional damping of the modes
  double beta = 0.0;               // s, stiffness-proportional damping of the modes
  // Geometric stiffening (geometric_stiffening.h): K_G = b_x KG1 + (omega_y^2 + omega_z^2) KG2
  // added to the modal stiffness, b = A^T (r_dd - g). Empty matrices: off.
  Eigen::MatrixXd KG1, KG2;
};

// The body frame at one evaluation: Euler parameters p and their rate, A(p), G(p) and the
// body-axes angular velocity omega = 2 G p_dot.
struct ModalFrame {
  euler::Vec4 p = euler::Vec4::Zero(), pd = euler::Vec4::Zero();
  Mat3 A;
  euler::Mat34 G;
  Vec3 w;
  bool valid = false;  // p (and pd when `rates`) hold the last evaluation's values
  bool rates = false;  // pd and w are set
};

// A modal body's scratch for one Data (sized once; a step allocates nothing).
struct ModalWorkspace final : Workspace {
  explicit ModalWorkspace(int n);
  ModalFrame frame;                    // the frame at the last evaluation
  ModalState s;                        // invariants at the last evaluation
  VecX a, ad, add, tmp, R, trdP, trZ, trV;  // n (R: 7 + n)
  MatX dfr_a, dfp_a, dfp_ad, dRa_w, Kaa, Caa, dJw;
  VecX KG1a, KG2a;                     // KG1 a, KG2 a at the last evaluation (n)
};

class ModalBody final : public Body {
 public:
  ModalBody(std::string name, ModalBodyData data);

  int size() const override { return 7 + n_; }
  std::string formulation() const override { return "modal"; }
  // 1 for r and p; for modal coordinate j, the amplitude (Phi, Psi per unit a_j) that moves the
  // most displaced lump of the body's material by 1 m, as a position's scale is 1 m: a lump's
  // displacement is its translation and its rotation at its radius of gyration,
  // sqrt(|Phi_j|^2 + Psi_j^T J Psi_j / m), so that torsion modes count. Since
  // sum m d_j^2 = Maa_jj over the lumps, the scale is at most sqrt(mass / Maa_jj) (sqrt(mass
  // in kg) for mass-normalized modes), the bound met by a mode that moves every lump alike.
  void coordinateScale(RefVec s) const override;
  void initialState(RefVec q, RefVec v) const override;
  int addMarker(const MarkerSpec& m) override;
  const std::vector<int>& markerCoordinates(int) const override { return all_; }

  void kinematics(Quantity what, int marker, const CRefVec& q, const CRefVec& v, Vec3& x,
                  RefMat J, RefMat Jv) const override;
  void addKinematicsHessian(Quantity what, int marker, const CRefVec& q, const Vec3& f,
                            RefMat H) const override;
  void angularJacobian(int marker, const CRefVec& q, RefMat Jw) const override;
  void addAngularHessian(int marker, const CRefVec& q, const Vec3& T, RefMat H) const override;
  bool wrenchAt(int marker, const CRefVec& q, const CRefVec& Q, Vec3& F, Vec3& T) const override;

  using Body::addForces;
  using Body::addIterationMatrix;
  using Body::addMassTimes;
  using Body::kineticEnergy;
  using Body::strainEnergy;
  std::unique_ptr<Workspace> makeWorkspace() const override;
  void addForces(const CRefVec& q, const CRefVec& v, const Vec3& g, RefVec Q,
                 Workspace& ws) const override;
  void addMassTimes(const CRefVec& q, const CRefVec& a, RefVec out, Workspace& ws) const override;
  void addIterationMatrix(const CRefVec& q, const CRefVec& v, const CRefVec& a, const Vec3& g,
                          double cM, double cK, double cC, std::vector<MatX>& blocks,
                          Workspace& ws) const override;

  double kineticEnergy(const CRefVec& q, const CRefVec& v, Workspace& ws) const override;
  double potentialEnergy(const CRefVec& q, const Vec3& g) const override;
  double strainEnergy(const CRefVec& q, Workspace& ws) const override;
  bool framePose(const CRefVec& q, Vec3& r, Eigen::Vector4d& quat) const override;

  int intrinsicRows() const override { return 1; }
  void intrinsicConstraints(const CRefVec& q, const CRefVec& v, RefVec phi, RefMat Phi_q,
                            RefVec gamma) const override;
  void addIntrinsicHessian(const CRefVec& lambda, double c,
                           std::vector<MatX>& blocks) const override;

  const ModalBasis& basis() const { return data_.basis; }
  int modes() const { return n_; }

 private:
  // A marker quantity is x = delta r + A (w0 + W a): the point (delta = 1, w0 = u0, W = Phi)
  // or a frame axis c (delta = 0, w0 = c, W = -skew(c) Psi).
  struct Marker {
    std::array<Vec3, 4> w0;
    std::array<MatX, 4> W;
    MatX Psi;
  };
  // Loads (a, a_dot) into ws and evaluates the frame and the invariants there (each only if
  // its coordinates changed since the last evaluation).
  void evaluateAt(const CRefVec& q, const CRefVec& v, ModalWorkspace& ws) const;
  // The frame at q (and at v, unless null) in ws.frame, computed once per state.
  const ModalFrame& frameAt(const CRefVec& q, const CRefVec* v, ModalWorkspace& ws) const;
  // The iteration matrix in stages (addIterationMatrix), sharing the frame's terms.
  struct Coefficients {
    double M, K, C;
  };
  struct TangentTerms {
    euler::Vec4 p;
    Mat3 A, Sx, wx, H;
    euler::Mat34 G, dw_p, dal_p, dw_pd, db_p;  // d omega/dp, d alpha/dp, d omega/dp_dot, d b/dp
    Vec3 w, al, b;                              // omega, alpha (body axes), A^T (r_dd - g)
  };
  TangentTerms tangentTerms(const ModalFrame& f, const CRefVec& v, const CRefVec& acc,
                            const Vec3& g, const ModalState& s) const;
  void addMassMatrix(const TangentTerms& t, double cM, MatX& out, const ModalState& s) const;
  void addTranslationRows(const TangentTerms& t, const Coefficients& c, MatX& out,
                          ModalWorkspace& ws) const;
  void addRotationRows(const TangentTerms& t, const Coefficients& c, MatX& out,
                       ModalWorkspace& ws) const;
  void addModalRows(const TangentTerms& t, const Coefficients& c, MatX& out,
                    ModalWorkspace& ws) const;
  // The geometric stiffening terms of the iteration matrix.
  void addGeometricStiffening(const Mat3& A, const Vec3& b, const Vec3& w,
                              const euler::Mat34& db_p, const euler::Mat34& dw_p,
                              const euler::Mat34& dw_pd, double cM, double cK, double cC,
                              MatX& out, const ModalWorkspace& ws) const;
  // Inertial, gravity, elastic and damping terms of R with q_dd = 0 (R0 = -Q).
  void residualAtRest(const Vec3& g, RefVec R, const ModalWorkspace& ws) const;

  ModalBodyData data_;
  int n_;
  ModalInvariants inv_;
  MatX D_;  // modal damping matrix
  std::vector<Marker> markers_;
  std::vector<int> all_;
  bool gs_ = false;  // geometric stiffening on
};

}  // namespace flexmbd
