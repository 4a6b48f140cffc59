// The Dae of a multibody system (dae.h, Eq. (9)): a thin view of a frozen Model
// (model/model.h: bodies, joints, forces, rows, the sparse pattern) and the Data of one run
// (model/data.h: the evaluation point, results, workspaces, KKT values). It owns nothing; two
// views of one Model with two Data evaluate independently (two threads, two runs).
#pragma once

#include <vector>

#include "assembly/dae.h"
#include "model/data.h"
#include "model/model.h"

namespace flexmbd {

class SystemDae final : public Dae {
 public:
  SystemDae(const Model& model, Data& data) : model_(model), data_(data) {}

  const Model& model() const { return model_; }
  Data& data() const { return data_; }

  // Dae
  int numCoordinates() const override { return model_.n; }
  int numConstraints() const override { return model_.m; }
  void evaluate(double t, const VecX& q, const VecX& v) override;
  const VecX& Q() const override { return data_.Q; }
  const VecX& phi() const override { return data_.phi; }
  const VecX& phiT() const override { return data_.phi_t; }
  const VecX& gamma() const override { return data_.gamma; }
  void massTimes(const VecX& a, VecX& out) override;
  void constraintJacobianTimes(const VecX& v, VecX& out) override;
  void constraintForces(const VecX& lambda, VecX& out) override;
  void assembleKkt(const VecX& a, const VecX& lambda, const KktCoefficients& c) override;
  const SparseMatrix& kkt() const override { return data_.kkt; }
  const std::vector<int>& heldKktRows() const override { return data_.held_kkt; }
  const VecX& coordinateScale() const override { return model_.scale; }

 private:
  void evaluateForces(double t, const VecX& q, const VecX& v);
  void evaluateConstraints(double t, const VecX& q, const VecX& v);
  void assembleBodies(const VecX& a, const VecX& lambda, const KktCoefficients& c);
  void assembleJoints(const VecX& lambda, const KktCoefficients& c);

  const Model& model_;
  Data& data_;
};

// Turns joint constraint rows off (found redundant at t = 0) for this run: their Phi, Phi_q,
// gamma are zero from then on and their multiplier is held at zero by a unit diagonal in the
// KKT matrix. Only joint rows (not the bodies' intrinsic rows) can be turned off.
void deactivateRows(const Model& model, Data& data, const std::vector<int>& rows);
// Generalized force of joint j's multipliers on its body a (on_a) or b, over that body's
// marker coordinates: -Phi_q^T lambda_j, from the last evaluate() into data.
void jointForce(const Model& model, const Data& data, size_t j, bool on_a, const VecX& lambda,
                VecX& out);
// Energies at (q, v) (J): kinetic, gravitational + spring potential, strain (writes the
// elements' workspaces in data).
void energies(const Model& model, Data& data, double t, const VecX& q, const VecX& v,
              double& kinetic, double& potential, double& strain);

}  // namespace flexmbd
