// Sensors of the model (interfaces.md 1.5) sampled from a state: the CSV columns of a run.
#pragma once

#include <string>
#include <vector>

#include "assembly/system.h"
#include "model/model.h"
#include "model/spec.h"
#include "state/state.h"

namespace flexmbd {

class SensorSet {
 public:
  // The sensors of `model`, on the markers compileSystem added for them (compiled.sensor_marker).
  // Problems (with paths) go to `errors`.
  SensorSet(const spec::Model& model, const Model& compiled, std::vector<spec::Issue>& errors);

  // Column names without "t" ("mid.x", "e.total", ...).
  const std::vector<std::string>& columns() const { return columns_; }
  // Values at s into out (columns().size()); evaluates the system at s when a sensor reads
  // its results (reactions, constraint violation).
  void sample(SystemDae& system, const State& s, double* out);

 private:
  struct Item {
    spec::SensorType type;
    const Body* body = nullptr;
    int marker = -1;
    int joint = -1;
    std::vector<int> keep;  // indices of the sensor's full columns that are written
  };
  void full(SystemDae& system, const State& s, const Item& item, double* values);

  std::vector<Item> items_;
  bool evaluate_ = false;  // a sensor reads the system's evaluation (Phi, Phi_q, lambda)
  std::vector<std::string> columns_;
  MatX J_, Jv_;
  VecX cv_, Qa_, vm_;
  std::vector<double> values_ = std::vector<double>(8);  // one sensor's full columns
};

}  // namespace flexmbd
