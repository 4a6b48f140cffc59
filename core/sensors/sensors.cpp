#include "sensors/sensors.h"

#include <algorithm>

#include "bodies/modal/modal_body.h"
#include "model/compile.h"

namespace flexmbd {

namespace {

std::vector<std::string> fullColumns(spec::SensorType t) {
  using T = spec::SensorType;
  switch (t) {
    case T::Position:
    case T::Velocity: return {"x", "y", "z"};
    case T::Orientation: return {"w", "x", "y", "z"};
    case T::Reaction: return {"fx", "fy", "fz", "tx", "ty", "tz"};
    case T::Energy: return {"kinetic", "potential", "strain", "total"};
    case T::ConstraintViolation: return {"position", "velocity"};
    case T::ModalCoordinates: return {};
  }
  return {};
}

}  // namespace

SensorSet::SensorSet(const spec::Model& model, const Model& compiled,
                     std::vector<spec::Issue>& errors) {
  using T = spec::SensorType;
  if (compiled.sensor_marker.size() != model.sensors.size()) {
    errors.push_back({"sensors", "the compiled model was not compiled from these sensors"});
    return;
  }
  for (size_t k = 0; k < model.sensors.size(); ++k) {
    const spec::Sensor& sp = model.sensors[k];
    Item item;
    item.type = sp.type;
    if (sp.type == T::Position || sp.type == T::Velocity) {
      item.body = compiled.bodies[compiled.bodyIndex(sp.at.body)].get();
      item.marker = compiled.sensor_marker[k];
    } else if (sp.type == T::Orientation || sp.type == T::ModalCoordinates) {
      const int b = compiled.bodyIndex(sp.body);
      item.body = b >= 0 ? compiled.bodies[b].get() : nullptr;
      Vec3 r;
      Eigen::Vector4d p;
      if (sp.type == T::ModalCoordinates) {
        // A beam or plate that is not modal (the formulation switched) gives no columns.
        const auto* modal = dynamic_cast<const ModalBody*>(item.body);
        if (!modal) continue;
        // Columns a1..an; `component` keeps one of them.
        for (int k = 0; k < modal->modes(); ++k) {
          const std::string col = "a" + std::to_string(k + 1);
          if (!sp.component.empty() && col != sp.component) continue;
          item.keep.push_back(k);
          columns_.push_back(sp.name + "." + col);
        }
        if (item.keep.empty() && (modal->modes() > 0 || !sp.component.empty()))
          errors.push_back({sp.path + ".component", "unknown component '" + sp.component +
                                                        "' (a1..a" +
                                                        std::to_string(modal->modes()) + ")"});
        values_.resize(std::max<size_t>(values_.size(), modal->modes()));
        items_.push_back(std::move(item));
        continue;
      }
      if (!item.body || !item.body->framePose(VecX::Zero(item.body->size()), r, p)) {
        errors.push_back({sp.path + ".body", "body '" + sp.body + "' has no reference frame"});
        continue;
      }
    } else if (sp.type == T::Reaction) {
      for (size_t j = 0; j < compiled.constraints.size(); ++j)
        if (compiled.constraints[j]->name() == sp.joint) item.joint = static_cast<int>(j);
      if (item.joint < 0) {
        errors.push_back({sp.path + ".joint", "unknown joint '" + sp.joint + "'"});
        continue;
      }
    }
    const auto cols = fullColumns(sp.type);
    for (size_t k = 0; k < cols.size(); ++k) {
      if (!sp.component.empty() && cols[k] != sp.component) continue;
      item.keep.push_back(static_cast<int>(k));
      columns_.push_back(sp.name + "." + cols[k]);
    }
    if (item.keep.empty())
      errors.push_back({sp.path + ".component", "unknown component '" + sp.component + "'"});
    if (sp.type == T::Reaction || sp.type == T::ConstraintViolation) evaluate_ = true;
    items_.push_back(std::move(item));
  }
  cv_ = VecX::Zero(compiled.m);
}

void SensorSet::full(SystemDae& sys, const State& s, const Item& it, double* out) {
  using T = spec::SensorType;
  auto seg = [&](const VecX& x, const Body& b) { return x.segment(b.offset(), b.size()); };
  switch (it.type) {
    case T::Position:
    case T::Velocity: {
      const Body& b = *it.body;
      const std::vector<int>& deps = b.markerCoordinates(it.marker);
      const int nm = static_cast<int>(deps.size());
      if (J_.cols() != nm) J_.resize(3, nm), Jv_.resize(3, nm), vm_.resize(nm);
      Vec3 x;
      b.kinematics(Quantity::Position, it.marker, seg(s.q, b), seg(s.v, b), x, J_, Jv_);
      if (it.type == T::Velocity) {
        gather(seg(s.v, b), deps, vm_);
        x = J_ * vm_;
      }
      std::copy(x.data(), x.data() + 3, out);
      break;
    }
    case T::Orientation: {
      Vec3 r;
      Eigen::Vector4d p;
      it.body->framePose(seg(s.q, *it.body), r, p);
      std::copy(p.data(), p.data() + 4, out);
      break;
    }
    case T::Reaction: {
      // Force and torque the joint exerts on its body a, at a's joint point (world axes).
      const Constraint& c = *sys.model().constraints[it.joint];
      const bool on_a = c.bodyA().size() > 0;
      const Body& b = on_a ? c.bodyA() : c.bodyB();
      jointForce(sys.model(), sys.data(), it.joint, on_a, s.lambda, Qa_);
      Vec3 F = Vec3::Zero(), T = Vec3::Zero();
      b.wrenchAt(on_a ? c.markerA() : c.markerB(), seg(s.q, b), Qa_, F, T);
      if (!on_a) F = -F, T = -T;
      std::copy(F.data(), F.data() + 3, out);
      std::copy(T.data(), T.data() + 3, out + 3);
      break;
    }
    case T::Energy: {
      double k, p, e;
      energies(sys.model(), sys.data(), s.t, s.q, s.v, k, p, e);
      out[0] = k, out[1] = p, out[2] = e, out[3] = k + p + e;
      break;
    }
    case T::ConstraintViolation:
      sys.constraintJacobianTimes(s.v, cv_);
      out[0] = sys.phi().norm();
      out[1] = (cv_ + sys.phiT()).norm();
      break;
    case T::ModalCoordinates: {
      const Body& b = *it.body;
      const int n = b.size() - 7;
      for (int k = 0; k < n; ++k) out[k] = s.q[b.offset() + 7 + k];
      break;
    }
  }
}

void SensorSet::sample(SystemDae& sys, const State& s, double* out) {
  if (evaluate_) sys.evaluate(s.t, s.q, s.v);
  for (const Item& it : items_) {
    full(sys, s, it, values_.data());
    for (int k : it.keep) *out++ = values_[k];
  }
}

}  // namespace flexmbd
