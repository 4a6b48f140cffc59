// The element loops shared by the ANCF bodies (cable, beam, plate): each element has NV nodal
// 3-vectors at given body coordinates, a constant scalar mass matrix m (M_e = m kron I3), a
// gravity vector (Q_g = gravity kron g), an elastic Element (energy, addForce with the
// analytic tangent) and Rayleigh damping -(alpha M + beta K(q)) v.
#pragma once

#include <algorithm>
#include <memory>
#include <vector>

#include "bodies/formulation.h"
#include "util/thread_pool.h"
#include "math/euler.h"

namespace flexmbd {

template <class Element, int NV>
class ElementAssembly {
 public:
  using VecE = Eigen::Matrix<double, 3 * NV, 1>;
  using MatE = Eigen::Matrix<double, 3 * NV, 3 * NV>;
  using MassE = Eigen::Matrix<double, NV, NV>;
  using GravE = Eigen::Matrix<double, NV, 1>;

  ElementAssembly(Element element, std::vector<std::vector<int>> coords, const MassE& m,
                  const GravE& gravity, double alpha, double beta)
      : element_(std::move(element)), coords_(std::move(coords)), m_(m), gravity_(gravity),
        alpha_(alpha), beta_(beta) {}

  const std::vector<std::vector<int>>& coordinates() const { return coords_; }
  const Element& element() const { return element_; }

  VecE gather(const CRefVec& x, size_t e) const {
    VecE out;
    const auto& c = coords_[e];
    for (int k = 0; k < 3 * NV; ++k) out[k] = x[c[k]];
    return out;
  }

  // Gravity, elastic and damping forces. Each element's force goes to its slot of Qe (on the
  // pool's threads when given), and the slots are added into Q in element order: the same sums
  // in the same order for any number of threads.
  void addForces(const CRefVec& q, const CRefVec& v, const Vec3& g, RefVec Q, ThreadPool* pool,
                 std::vector<VecE>& Qe) const {
    parallelFor(pool, size(), grain(), [&](int begin, int end) {
      MatE K;
      for (int e = begin; e < end; ++e) {
        VecE& f = Qe[e];
        for (int i = 0; i < NV; ++i) f.template segment<3>(3 * i) = gravity_[i] * g;
        if (beta_ != 0.0) K.setZero();
        element_.addForce(gather(q, e), f, beta_ != 0.0 ? &K : nullptr, 1.0);
        if (alpha_ != 0.0 || beta_ != 0.0) {
          const VecE ve = gather(v, e);
          f -= alpha_ * massTimes(ve);
          if (beta_ != 0.0) f.noalias() -= beta_ * K * ve;
        }
      }
    });
    for (int e = 0; e < size(); ++e) scatterAdd(Qe[e], e, Q);
  }

  void addMassTimes(const CRefVec& a, RefVec out, ThreadPool* pool, std::vector<VecE>& Ma) const {
    parallelFor(pool, size(), 4 * grain(), [&](int begin, int end) {
      for (int e = begin; e < end; ++e) Ma[e] = massTimes(gather(a, e));
    });
    for (int e = 0; e < size(); ++e) scatterAdd(Ma[e], e, out);
  }

  int size() const { return static_cast<int>(coords_.size()); }

  // (cM + cC alpha) M_e + (cK + cC beta) K_e per element; the q-derivative of the damping
  // force beta K(q) v is left out of the Newton matrix (it changes convergence, not results).
  void addIterationMatrix(const CRefVec& q, double cM, double cK, double cC,
                          std::vector<MatX>& blocks, ThreadPool* pool) const {
    const double cm = cM + cC * alpha_, ck = cK + cC * beta_;
    // Each element writes its own block: no sums across elements here.
    parallelFor(pool, size(), std::max(1, grain() / 4), [&](int begin, int end) {
      MatE K;
      VecE unused = VecE::Zero();
      for (int e = begin; e < end; ++e) {
        Eigen::Ref<MatX> B = blocks[e];
        for (int i = 0; i < NV; ++i)
          for (int j = 0; j < NV; ++j)
            if (m_(i, j) != 0.0) B.block<3, 3>(3 * i, 3 * j).diagonal().array() += cm * m_(i, j);
        if (ck == 0.0) continue;
        K.setZero();
        element_.addForce(gather(q, e), unused, &K, ck);
        B += K;
      }
    });
  }

  double kineticEnergy(const CRefVec& v) const {
    double T = 0;
    for (size_t e = 0; e < coords_.size(); ++e) {
      const VecE ve = gather(v, e);
      T += 0.5 * ve.dot(massTimes(ve));
    }
    return T;
  }

  double potentialEnergy(const CRefVec& q, const Vec3& g) const {
    double V = 0;
    for (size_t e = 0; e < coords_.size(); ++e) {
      const VecE qe = gather(q, e);
      for (int i = 0; i < NV; ++i) V -= gravity_[i] * g.dot(qe.template segment<3>(3 * i));
    }
    return V;
  }

  double strainEnergy(const CRefVec& q) const {
    double U = 0;
    for (size_t e = 0; e < coords_.size(); ++e) U += element_.energy(gather(q, e));
    return U;
  }

 private:
  // Elements per piece of a parallel loop: about 16k multiply-adds of the tangent's size (113
  // cable, 28 beam, 7 plate elements), so that a piece outweighs handing it to a thread.
  static constexpr int grain() { return std::max(1, 16384 / (9 * NV * NV)); }

  VecE massTimes(const VecE& x) const {
    VecE out = VecE::Zero();
    for (int i = 0; i < NV; ++i)
      for (int j = 0; j < NV; ++j)
        if (m_(i, j) != 0.0)
          out.template segment<3>(3 * i) += m_(i, j) * x.template segment<3>(3 * j);
    return out;
  }
  void scatterAdd(const VecE& f, size_t e, RefVec out) const {
    const auto& c = coords_[e];
    for (int k = 0; k < 3 * NV; ++k) out[c[k]] += f[k];
  }

  Element element_;
  std::vector<std::vector<int>> coords_;
  MassE m_;
  GravE gravity_;
  double alpha_, beta_;
};

// Marker kinematics of the ANCF elements, all linear in the nodal vectors n_i of one element
// (e holds them): a quantity x = sum_i w_i n_i has J = [w_i I] and d(J v)/dq = 0.
template <int NV, class VecE>
void linearKinematics(const double (&w)[NV], const VecE& e, Vec3& x, RefMat J, RefMat Jv) {
  x.setZero();
  for (int i = 0; i < NV; ++i) {
    x += w[i] * e.template segment<3>(3 * i);
    J.middleCols<3>(3 * i) = w[i] * Mat3::Identity();
  }
  Jv.setZero();
}

// Angular velocity of a (near-orthonormal) director frame d_k = sum_i w[k][i] n_i:
// omega = sum_k d_k x d_k_dot / 2, so Jw = sum_k skew(d_k) [w_ki I] / 2.
template <int NV, class VecE>
void directorAngularJacobian(const double (&w)[3][NV], const VecE& e, RefMat Jw) {
  Jw.setZero();
  for (int k = 0; k < 3; ++k) {
    Vec3 d = Vec3::Zero();
    for (int i = 0; i < NV; ++i) d += w[k][i] * e.template segment<3>(3 * i);
    const Mat3 S = 0.5 * euler::skew(d);
    for (int i = 0; i < NV; ++i) Jw.middleCols<3>(3 * i) += w[k][i] * S;
  }
}

// Jw^T T = sum_k J_k^T (T x d_k) / 2 with d_k = J_k e: adds its e-derivative,
// sum_k J_k^T skew(T) J_k / 2, to H.
template <int NV>
void addDirectorAngularHessian(const double (&w)[3][NV], const Vec3& T, RefMat H) {
  const Mat3 S = 0.5 * euler::skew(T);
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < NV; ++j)
      for (int i = 0; i < NV; ++i)
        if (w[k][i] != 0.0 && w[k][j] != 0.0)
          H.block<3, 3>(3 * i, 3 * j) += (w[k][i] * w[k][j]) * S;
}

// A body made of such elements: the Body overrides that are element loops, in one place.
template <class Element, int NV>
class ElementBody : public Body {
 public:
  using Body::addForces;
  using Body::addIterationMatrix;
  using Body::addMassTimes;
  using Body::kineticEnergy;
  using Body::strainEnergy;
  // Per-element slots of the element loops (one per element, for one Data).
  struct ElementWorkspace : Workspace {
    std::vector<typename ElementAssembly<Element, NV>::VecE> slots;
  };
  std::unique_ptr<Workspace> makeWorkspace() const override {
    auto ws = std::make_unique<ElementWorkspace>();
    ws->slots.resize(elements_.size());
    return ws;
  }
  void addForces(const CRefVec& q, const CRefVec& v, const Vec3& g, RefVec Q,
                 Workspace& ws) const override {
    elements_.addForces(q, v, g, Q, ws.pool, static_cast<ElementWorkspace&>(ws).slots);
  }
  void addMassTimes(const CRefVec&, const CRefVec& a, RefVec out, Workspace& ws) const override {
    elements_.addMassTimes(a, out, ws.pool, static_cast<ElementWorkspace&>(ws).slots);
  }
  std::vector<std::vector<int>> matrixBlocks() const override { return elements_.coordinates(); }
  void addIterationMatrix(const CRefVec& q, const CRefVec&, const CRefVec&, const Vec3&,
                          double cM, double cK, double cC,
                          std::vector<MatX>& blocks, Workspace& ws) const override {
    elements_.addIterationMatrix(q, cM, cK, cC, blocks, ws.pool);
  }
  double kineticEnergy(const CRefVec&, const CRefVec& v, Workspace&) const override {
    return elements_.kineticEnergy(v);
  }
  double potentialEnergy(const CRefVec& q, const Vec3& g) const override {
    return elements_.potentialEnergy(q, g);
  }
  double strainEnergy(const CRefVec& q, Workspace&) const override {
    return elements_.strainEnergy(q);
  }

 protected:
  ElementBody(std::string name, ElementAssembly<Element, NV> elements)
      : Body(std::move(name)), elements_(std::move(elements)) {}
  ElementAssembly<Element, NV> elements_;
};

}  // namespace flexmbd
