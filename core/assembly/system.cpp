#include "assembly/system.h"

#include <algorithm>

namespace flexmbd {

namespace {
// Adds an element-local vector (its sides' marker coordinates in order) into a global one.
template <class E>
void scatterAdd(const E& e, const VecX& local, VecX& out) {
  int k = 0;
  for (int s = 0; s < e.sideCount(); ++s) {
    const int o = e.sideBody(s).offset();
    for (int i : e.sideDeps(s)) out[o + i] += local[k++];
  }
}
// Gathers an element-local vector from a global one.
template <class E>
void gatherSides(const E& e, const VecX& x, VecX& local) {
  int k = 0;
  for (int s = 0; s < e.sideCount(); ++s) {
    const int o = e.sideBody(s).offset();
    for (int i : e.sideDeps(s)) local[k++] = x[o + i];
  }
}
PairState pair(const Body& a, const Body& b, const VecX& q, const VecX& v) {
  return PairState{q.segment(a.offset(), a.size()), q.segment(b.offset(), b.size()),
                   v.segment(a.offset(), a.size()), v.segment(b.offset(), b.size()), &q, &v};
}
}  // namespace

void SystemDae::evaluate(double t, const VecX& q, const VecX& v) {
  data_.t = t;
  data_.q = q;
  data_.v = v;
  evaluateForces(t, q, v);
  evaluateConstraints(t, q, v);
}

// Generalized forces: bodies' own (gravity, inertia, elastic), then force elements.
void SystemDae::evaluateForces(double t, const VecX& q, const VecX& v) {
  Data& d = data_;
  d.Q.setZero();
  const Vec3 g = d.load_factor * model_.gravity;
  for (size_t i = 0; i < model_.bodies.size(); ++i) {
    const Body& b = *model_.bodies[i];
    const int o = model_.body_offset[i], n = b.size();
    b.addForces(q.segment(o, n), v.segment(o, n), g, d.Q.segment(o, n), *d.body_ws[i]);
  }
  for (size_t k = 0; k < model_.forces.size(); ++k) {
    const ForceElement& f = *model_.forces[k];
    const Body &a = f.bodyA(), &b = f.bodyB();
    VecX& local = d.force_Q[k];
    local.setZero();
    f.addForces(t, pair(a, b, q, v), local, *d.force_ws[k]);
    if (f.isLoad()) local *= d.load_factor;
    scatterAdd(f, local, d.Q);
  }
}

// Constraints: joints, then intrinsic rows.
void SystemDae::evaluateConstraints(double t, const VecX& q, const VecX& v) {
  Data& d = data_;
  for (size_t j = 0; j < model_.constraints.size(); ++j) {
    const Constraint& c = *model_.constraints[j];
    ConstraintTerms& tm = d.terms[j];
    c.evaluate(t, pair(c.bodyA(), c.bodyB(), q, v), tm, d.joint_ws[j]);
    for (int r : d.inactive_local[j]) {
      tm.phi[r] = tm.phi_t[r] = tm.gamma[r] = 0.0;
      tm.J.row(r).setZero();
    }
    const int r0 = model_.joint_row[j];
    d.phi.segment(r0, c.rows()) = tm.phi;
    d.phi_t.segment(r0, c.rows()) = tm.phi_t;
    d.gamma.segment(r0, c.rows()) = tm.gamma;
  }
  for (size_t i = 0; i < model_.bodies.size(); ++i) {
    const Body& b = *model_.bodies[i];
    const int r = model_.body_row[i], nr = b.intrinsicRows();
    if (nr == 0) continue;
    const int o = model_.body_offset[i], n = b.size();
    b.intrinsicConstraints(q.segment(o, n), v.segment(o, n), d.phi.segment(r, nr), d.intr_J[i],
                           d.gamma.segment(r, nr));
    d.phi_t.segment(r, nr).setZero();
  }
}

void SystemDae::massTimes(const VecX& a, VecX& out) {
  out.setZero();
  for (size_t i = 0; i < model_.bodies.size(); ++i) {
    const Body& b = *model_.bodies[i];
    const int o = model_.body_offset[i], n = b.size();
    b.addMassTimes(data_.q.segment(o, n), a.segment(o, n), out.segment(o, n), *data_.body_ws[i]);
  }
}

void SystemDae::constraintJacobianTimes(const VecX& v, VecX& out) {
  for (size_t j = 0; j < model_.constraints.size(); ++j) {
    const Constraint& c = *model_.constraints[j];
    VecX& local = data_.pair_vec[j];
    gatherSides(c, v, local);
    out.segment(model_.joint_row[j], c.rows()).noalias() = data_.terms[j].J * local;
  }
  for (size_t i = 0; i < model_.bodies.size(); ++i) {
    const Body& b = *model_.bodies[i];
    if (b.intrinsicRows() == 0) continue;
    out.segment(model_.body_row[i], b.intrinsicRows()).noalias() =
        data_.intr_J[i] * v.segment(model_.body_offset[i], b.size());
  }
}

void SystemDae::constraintForces(const VecX& lambda, VecX& out) {
  out.setZero();
  for (size_t j = 0; j < model_.constraints.size(); ++j) {
    const Constraint& c = *model_.constraints[j];
    VecX& local = data_.pair_vec[j];
    local.noalias() = data_.terms[j].J.transpose() * lambda.segment(model_.joint_row[j], c.rows());
    scatterAdd(c, local, out);
  }
  for (size_t i = 0; i < model_.bodies.size(); ++i) {
    const Body& b = *model_.bodies[i];
    if (b.intrinsicRows() == 0) continue;
    out.segment(model_.body_offset[i], b.size()).noalias() +=
        data_.intr_J[i].transpose() * lambda.segment(model_.body_row[i], b.intrinsicRows());
  }
}

void SystemDae::assembleKkt(const VecX& a, const VecX& lambda, const KktCoefficients& c) {
  SparsePattern::setZero(data_.kkt);
  assembleBodies(a, lambda, c);
  assembleJoints(lambda, c);
  // Force elements: cK (-dQ/dq) + cC (-dQ/dv).
  if (c.cK == 0.0 && c.cC == 0.0) return;
  const SparsePattern& P = model_.pattern;
  const size_t nj = model_.constraints.size();
  for (size_t k = 0; k < model_.forces.size(); ++k) {
    const ForceElement& f = *model_.forces[k];
    MatX& H = data_.pair_H[nj + k];
    H.setZero();
    f.addJacobian(data_.t, pair(f.bodyA(), f.bodyB(), data_.q, data_.v), c.cK, c.cC, H,
                  *data_.force_ws[k]);
    P.add(data_.kkt, model_.force_block[k], H, f.isLoad() ? data_.load_factor : 1.0);
  }
}

// Bodies: mass, inertial and internal force Jacobians, intrinsic constraints.
void SystemDae::assembleBodies(const VecX& a, const VecX& lambda, const KktCoefficients& c) {
  const SparsePattern& P = model_.pattern;
  SparseMatrix& K = data_.kkt;
  const Vec3 g = data_.load_factor * model_.gravity;
  for (size_t i = 0; i < model_.bodies.size(); ++i) {
    const Body& b = *model_.bodies[i];
    const int o = model_.body_offset[i], n = b.size(), nr = b.intrinsicRows();
    std::vector<MatX>& B = data_.body_blocks[i];
    for (MatX& blk : B) blk.setZero();
    b.addIterationMatrix(data_.q.segment(o, n), data_.v.segment(o, n), a.segment(o, n), g, c.cM,
                         c.cK, c.cC, B, *data_.body_ws[i]);
    if (nr > 0) {
      // The intrinsic constraints' Hessian adds to the body block.
      if (c.cK != 0.0) b.addIntrinsicHessian(lambda.segment(model_.body_row[i], nr), c.cK, B);
      P.add(K, model_.intr_J[i], data_.intr_J[i]);
      P.addTransposed(K, model_.intr_JT[i], data_.intr_J[i], c.cL);
    }
    for (size_t k = 0; k < B.size(); ++k) P.add(K, model_.body_blocks[i][k], B[k]);
  }
}

// Joints: Phi_q, cL Phi_q^T and cK d(Phi_q^T lambda)/dq; inactive rows.
void SystemDae::assembleJoints(const VecX& lambda, const KktCoefficients& c) {
  const SparsePattern& P = model_.pattern;
  SparseMatrix& K = data_.kkt;
  for (size_t j = 0; j < model_.constraints.size(); ++j) {
    const Constraint& k = *model_.constraints[j];
    P.add(K, model_.joint_J[j], data_.terms[j].J);
    P.addTransposed(K, model_.joint_JT[j], data_.terms[j].J, c.cL);
    if (c.cK == 0.0) continue;
    MatX& H = data_.pair_H[j];
    H.setZero();
    k.addHessian(data_.t, pair(k.bodyA(), k.bodyB(), data_.q, data_.v),
                 lambda.segment(model_.joint_row[j], k.rows()), H, data_.joint_ws[j]);
    P.add(K, model_.joint_H[j], H, c.cK);
  }
  // Inactive joint rows: a unit diagonal holds their multiplier at zero.
  const Eigen::Matrix<double, 1, 1> one(1.0);
  for (int r : data_.inactive_rows) P.add(K, model_.joint_diag[r], one);
}

void deactivateRows(const Model& model, Data& data, const std::vector<int>& rows) {
  for (int r : rows) {
    if (std::find(data.inactive_rows.begin(), data.inactive_rows.end(), r) !=
        data.inactive_rows.end())
      continue;
    for (size_t j = 0; j < model.constraints.size(); ++j) {
      const int r0 = model.joint_row[j], nr = model.constraints[j]->rows();
      if (r < r0 || r >= r0 + nr) continue;
      data.inactive_rows.push_back(r);
      data.inactive_local[j].push_back(r - r0);
      data.held_kkt.push_back(model.n + r);
    }
  }
  std::sort(data.held_kkt.begin(), data.held_kkt.end());
}

void jointForce(const Model& model, const Data& data, size_t j, bool on_a, const VecX& lambda,
                VecX& out) {
  const Constraint& c = *model.constraints[j];
  const auto l = lambda.segment(model.joint_row[j], c.rows());
  const int na = static_cast<int>(c.depsA().size()), nb = static_cast<int>(c.depsB().size());
  if (on_a)
    out = -data.terms[j].J.leftCols(na).transpose() * l;
  else
    out = -data.terms[j].J.middleCols(na, nb).transpose() * l;
}

void energies(const Model& model, Data& data, double, const VecX& q, const VecX& v,
              double& kinetic, double& potential, double& strain) {
  kinetic = potential = strain = 0.0;
  const Vec3 g = data.load_factor * model.gravity;
  for (size_t i = 0; i < model.bodies.size(); ++i) {
    const Body& b = *model.bodies[i];
    const int o = model.body_offset[i], n = b.size();
    const auto qb = q.segment(o, n);
    Workspace& ws = *data.body_ws[i];
    kinetic += b.kineticEnergy(qb, v.segment(o, n), ws);
    potential += b.potentialEnergy(qb, g);
    strain += b.strainEnergy(qb, ws);
  }
  for (size_t k = 0; k < model.forces.size(); ++k) {
    const ForceElement& f = *model.forces[k];
    potential += f.potentialEnergy(pair(f.bodyA(), f.bodyB(), q, v), *data.force_ws[k]);
  }
}

}  // namespace flexmbd
