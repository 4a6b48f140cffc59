#include "model/model.h"

namespace flexmbd {

int Model::bodyIndex(const std::string& name) const {
  for (size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i]->name() == name) return static_cast<int>(i);
  return -1;
}

std::string rowOwner(const Model& model, int r) {
  for (size_t j = 0; j < model.constraints.size(); ++j) {
    const Constraint& c = *model.constraints[j];
    const int r0 = model.joint_row[j];
    if (r >= r0 && r < r0 + c.rows())
      return "joint '" + c.name() + "' (" + c.type() + ", row " + std::to_string(r - r0) + ")";
  }
  for (size_t i = 0; i < model.bodies.size(); ++i)
    if (r >= model.body_row[i] && r < model.body_row[i] + model.bodies[i]->intrinsicRows())
      return "body '" + model.bodies[i]->name() + "' (Euler parameter normalization)";
  return "row " + std::to_string(r);
}

void initialState(const Model& model, VecX& q, VecX& v) {
  q = VecX::Zero(model.n);
  v = VecX::Zero(model.n);
  for (const auto& b : model.bodies)
    b->initialState(q.segment(b->offset(), b->size()), v.segment(b->offset(), b->size()));
}

}  // namespace flexmbd
