// The one interface every body formulation implements (ground, rigid, modal, ANCF cable, beam
// and plate). A body owns a contiguous block of the generalized coordinates q (and of
// v = q_dot). It answers for its mass and internal forces (the body's part of Eq. (9)) and for
// the kinematics of its markers: material points with a frame, resolved once at compile time.
// After compile a body is frozen: every const method may run on several threads at once. The
// evaluations that need scratch write it to a Workspace the body made for each Data.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "model/workspace.h"

namespace flexmbd {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;
using CRefVec = Eigen::Ref<const VecX>;
using RefVec = Eigen::Ref<VecX>;
using RefMat = Eigen::Ref<MatX>;

// A material point and frame, as given by the model at t = 0 (world coordinates).
struct MarkerSpec {
  Vec3 p_W = Vec3::Zero();          // position in world at t = 0
  Mat3 R_W = Mat3::Identity();      // frame axes (columns) in world at t = 0
  double s = -1;                    // beams: fraction of length (or -1)
  double u = -1, v = -1;            // plates: fractions (or -1)
  int node = -1;                    // a node of the body's display mesh (Drawing::node_points),
                                    // for bodies that have one (modal); or -1
};

// What a kinematic query is about: the marker's position, or one of its frame axes.
enum class Quantity { Position = 0, AxisX = 1, AxisY = 2, AxisZ = 3 };

class Body {
 public:
  virtual ~Body() = default;

  const std::string& name() const { return name_; }
  // Offset of the body's coordinates in q (set by the compiler).
  int offset() const { return offset_; }
  void setOffset(int offset) { offset_ = offset; }

  virtual int size() const = 0;
  virtual std::string formulation() const = 0;
  // How many marker frame axes the body defines: 3 (a full frame), or 1 (AxisX only: the
  // tangent of a cable).
  virtual int frameAxes() const { return 3; }
  // True when the marker frame is carried by cross-section directors that can shear against
  // the centreline tangent (AxisX): a clamp must then hold the tangent itself.
  virtual bool shearableFrame() const { return false; }

  // Typical magnitude of each coordinate's changes, for error norms (segment of the
  // system's scale): 1 for positions (m) and rotation parameters; ANCF gradients 1 / L_e, so
  // that a tolerance on them means the same position error across an element.
  virtual void coordinateScale(RefVec s) const { s.setOnes(); }

  // Initial coordinates and velocities of this body (segments of q, v).
  virtual void initialState(RefVec q, RefVec v) const = 0;

  // Adds a marker and returns its id. Throws std::invalid_argument if it cannot lie on the body.
  virtual int addMarker(const MarkerSpec& m) = 0;
  // The body's coordinates (local indices into its q) a marker's kinematics depend on: the
  // columns of every marker Jacobian below, in this order (n_m of them).
  virtual const std::vector<int>& markerCoordinates(int marker) const = 0;

  // All kinematics take the body's whole q and v (segments of the system's).
  // Value x (world) of a marker quantity, its Jacobian J = dx/dq (3 x n_m) and
  // Jv = d(J(q) v)/dq (3 x n_m), so that x_ddot = J a + Jv v.
  virtual void kinematics(Quantity what, int marker, const CRefVec& q, const CRefVec& v,
                          Vec3& x, RefMat J, RefMat Jv) const = 0;
  // Adds d(J(q)^T f)/dq (n_m x n_m) to H for a fixed world vector f.
  virtual void addKinematicsHessian(Quantity what, int marker, const CRefVec& q, const Vec3& f,
                                    RefMat H) const = 0;
  // Angular velocity Jacobian of the marker frame: omega_W = Jw v (3 x n_m).
  virtual void angularJacobian(int marker, const CRefVec& q, RefMat Jw) const = 0;
  // Adds d(Jw(q)^T T)/dq (n_m x n_m) to H for a fixed world torque T.
  virtual void addAngularHessian(int marker, const CRefVec& q, const Vec3& T, RefMat H) const = 0;
  // Force F and torque T (world) at a marker that together produce the generalized force Q
  // (n_m, on the marker's coordinates) on this body (used for joint reactions). Returns false
  // if the body cannot say.
  virtual bool wrenchAt(int marker, const CRefVec& q, const CRefVec& Q, Vec3& F, Vec3& T) const {
    (void)marker, (void)q, (void)Q, (void)F, (void)T;
    return false;
  }

  // Scratch for the evaluations below that take a Workspace (one per body per Data); the
  // default is empty.
  virtual std::unique_ptr<Workspace> makeWorkspace() const { return std::make_unique<Workspace>(); }

  // Adds the body's own generalized forces (gravity g, quadratic velocity, elastic, damping).
  virtual void addForces(const CRefVec& q, const CRefVec& v, const Vec3& g, RefVec Q,
                         Workspace& ws) const = 0;
  // Adds M(q) a.
  virtual void addMassTimes(const CRefVec& q, const CRefVec& a, RefVec out,
                            Workspace& ws) const = 0;
  // The dense blocks (lists of local coordinates) that hold the body's own matrices: one
  // block of all coordinates by default, one per element for a finite-element body.
  virtual std::vector<std::vector<int>> matrixBlocks() const;
  // Adds cM M + cK d(M a - Q)/dq + cC d(-Q)/dv at (q, v, a) into the blocks (one dense
  // matrix per matrixBlocks() entry, sized and zeroed by the caller).
  virtual void addIterationMatrix(const CRefVec& q, const CRefVec& v, const CRefVec& a,
                                  const Vec3& g, double cM, double cK, double cC,
                                  std::vector<MatX>& blocks, Workspace& ws) const = 0;

  // Energies (J): kinetic, gravitational potential, strain.
  virtual double kineticEnergy(const CRefVec& q, const CRefVec& v, Workspace& ws) const = 0;
  virtual double potentialEnergy(const CRefVec& q, const Vec3& g) const = 0;
  virtual double strainEnergy(const CRefVec& q, Workspace& ws) const {
    (void)q, (void)ws;
    return 0.0;
  }

  // The same with a temporary workspace (allocates: for tests and one-off queries, not for a
  // step). Derived classes bring them in with `using Body::name;`.
  void addForces(const CRefVec& q, const CRefVec& v, const Vec3& g, RefVec Q) const {
    addForces(q, v, g, Q, *makeWorkspace());
  }
  void addMassTimes(const CRefVec& q, const CRefVec& a, RefVec out) const {
    addMassTimes(q, a, out, *makeWorkspace());
  }
  void addIterationMatrix(const CRefVec& q, const CRefVec& v, const CRefVec& a, const Vec3& g,
                          double cM, double cK, double cC, std::vector<MatX>& blocks) const {
    addIterationMatrix(q, v, a, g, cM, cK, cC, blocks, *makeWorkspace());
  }
  double kineticEnergy(const CRefVec& q, const CRefVec& v) const {
    return kineticEnergy(q, v, *makeWorkspace());
  }
  double strainEnergy(const CRefVec& q) const { return strainEnergy(q, *makeWorkspace()); }

  // Frame pose for orientation sensors and streaming; false if the body has no frame.
  virtual bool framePose(const CRefVec& q, Vec3& r, Eigen::Vector4d& quat) const {
    (void)q, (void)r, (void)quat;
    return false;
  }

  // Number of intrinsic constraints (e.g. Euler parameter normalization) and their terms:
  // Phi (rows), Phi_q (rows x size), gamma (rows) and adds c d(Phi_q^T lambda)/dq into the
  // matrix blocks.
  virtual int intrinsicRows() const { return 0; }
  virtual void intrinsicConstraints(const CRefVec& q, const CRefVec& v, RefVec phi, RefMat Phi_q,
                                    RefVec gamma) const {
    (void)q, (void)v, (void)phi, (void)Phi_q, (void)gamma;
  }
  virtual void addIntrinsicHessian(const CRefVec& lambda, double c,
                                   std::vector<MatX>& blocks) const {
    (void)lambda, (void)c, (void)blocks;
  }

 protected:
  explicit Body(std::string name) : name_(std::move(name)) {}

 private:
  std::string name_;
  int offset_ = 0;
};

// out[i] = v[index[i]] (out sized by the caller).
inline void gather(const CRefVec& v, const std::vector<int>& index, RefVec out) {
  for (size_t i = 0; i < index.size(); ++i) out[i] = v[index[i]];
}

inline std::vector<int> allCoordinates(int n) {
  std::vector<int> r(n);
  for (int i = 0; i < n; ++i) r[i] = i;
  return r;
}

inline std::vector<std::vector<int>> Body::matrixBlocks() const {
  return {allCoordinates(size())};
}

}  // namespace flexmbd
