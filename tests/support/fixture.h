// Test helpers: models from inline JSON, finite-difference Jacobians.
#pragma once

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "io/model_io.h"
#include "simulation.h"

namespace flexmbd::test {

// Parses and compiles an inline model; throws with every problem if it is invalid.
inline std::unique_ptr<Simulation> build(const std::string& json) {
  spec::Model model;
  std::vector<spec::Issue> issues = io::parseModel(json, model);
  std::unique_ptr<Simulation> sim;
  if (issues.empty()) sim = Simulation::create(model, issues);
  if (!issues.empty()) {
    std::string msg;
    for (const auto& i : issues) msg += i.path + ": " + i.message + "\n";
    throw std::runtime_error(msg);
  }
  return sim;
}

// Central-difference Jacobian of f: R^n -> R^k at x.
inline Eigen::MatrixXd fdJacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                                  const Eigen::VectorXd& x, double h = 1e-6) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd J(f0.size(), x.size());
  for (int j = 0; j < x.size(); ++j) {
    Eigen::VectorXd xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    J.col(j) = (f(xp) - f(xm)) / (2 * h);
  }
  return J;
}

// Max |A - B| relative to max(1, |B|).
inline double relError(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  return (A - B).lpNorm<Eigen::Infinity>() / std::max(1.0, B.lpNorm<Eigen::Infinity>());
}

}  // namespace flexmbd::test

namespace flexmbd::test {

// Text of a model file in models/.
inline std::string readModel(const std::string& name) {
  return io::readFile(std::string(FLEXMBD_MODELS_DIR) + "/" + name);
}

}  // namespace flexmbd::test
