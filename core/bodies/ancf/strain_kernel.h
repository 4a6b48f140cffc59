// The generic kernel of the structural ANCF elements (beam, plate): every strain is
//   s = sum_k (u_k . v_k) + s0,  u_k = sum_i a_ki n_i,  v_k = sum_i b_ki n_i
// over the element's N nodal 3-vectors n_i, and enters the energy as w s^2 / 2. Energy, force
// -dU/de and the analytic Hessian follow for any such term:
//   ds/dn_i = sum_k a_ki v_k + b_ki u_k,
//   d2U/dn_i dn_j = w (ds/dn_i ds/dn_j^T + s sum_k (a_ki b_kj + b_ki a_kj) I).
#pragma once

#include <algorithm>
#include <vector>

#include <Eigen/Dense>

namespace flexmbd {

template <int N>
class StrainKernel {
 public:
  using VecE = Eigen::Matrix<double, 3 * N, 1>;
  using MatE = Eigen::Matrix<double, 3 * N, 3 * N>;

  struct Term {
    int products = 1;
    double a[3][N] = {}, b[3][N] = {};
    double s0 = 0.0, weight = 0.0;
    int used[N] = {}, n_used = 0;  // the nodal vectors the strain depends on
  };

  // Adds a term (its `used` list is filled here).
  void add(Term t) {
    t.n_used = 0;
    for (int i = 0; i < N; ++i) {
      bool nz = false;
      for (int k = 0; k < t.products; ++k) nz = nz || t.a[k][i] != 0.0 || t.b[k][i] != 0.0;
      if (nz) t.used[t.n_used++] = i;
    }
    terms_.push_back(t);
  }

  double energy(const VecE& e) const {
    double U = 0;
    for (const Term& t : terms_) {
      const double s = strain(t, e);
      U += 0.5 * t.weight * s * s;
    }
    return U;
  }

  // Adds -dU/de to Q and, when K is not null, c d2U/de2 to K (K symmetric on entry).
  void addForce(const VecE& e, VecE& Q, MatE* K, double c) const {
    Eigen::Matrix<double, 3, N> g;
    for (const Term& t : terms_) {
      double s = t.s0;
      for (int m = 0; m < t.n_used; ++m) g.col(t.used[m]).setZero();
      for (int k = 0; k < t.products; ++k) {
        const Eigen::Vector3d u = combine(t.a[k], t, e), v = combine(t.b[k], t, e);
        s += u.dot(v);
        for (int m = 0; m < t.n_used; ++m) {
          const int i = t.used[m];
          g.col(i) += t.a[k][i] * v + t.b[k][i] * u;
        }
      }
      for (int m = 0; m < t.n_used; ++m)
        Q.template segment<3>(3 * t.used[m]) -= t.weight * s * g.col(t.used[m]);
      if (!K) continue;
      const double cw = c * t.weight;
      for (int mj = 0; mj < t.n_used; ++mj)
        for (int mi = 0; mi <= mj; ++mi) {
          const int i = t.used[mi], j = t.used[mj];
          double h = 0;
          for (int k = 0; k < t.products; ++k) h += t.a[k][i] * t.b[k][j] + t.b[k][i] * t.a[k][j];
          auto B = K->template block<3, 3>(3 * i, 3 * j);
          B.noalias() += cw * g.col(i) * g.col(j).transpose();
          if (h != 0.0) B.diagonal().array() += cw * s * h;
        }
    }
    if (K)
      for (int j = 0; j < N; ++j)
        for (int i = 0; i < j; ++i)
          K->template block<3, 3>(3 * j, 3 * i) = K->template block<3, 3>(3 * i, 3 * j).transpose();
  }

 private:
  static Eigen::Vector3d combine(const double* w, const Term& t, const VecE& e) {
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    for (int m = 0; m < t.n_used; ++m) v += w[t.used[m]] * e.template segment<3>(3 * t.used[m]);
    return v;
  }
  static double strain(const Term& t, const VecE& e) {
    double s = t.s0;
    for (int k = 0; k < t.products; ++k) s += combine(t.a[k], t, e).dot(combine(t.b[k], t, e));
    return s;
  }

  std::vector<Term> terms_;
};

}  // namespace flexmbd
