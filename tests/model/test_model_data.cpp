// The frozen Model and the Data of a run (model/model.h, model/data.h): one compiled model runs
// on two threads at once, each run with its own Data, and gives what a serial run gives, bit
// for bit; the runs leave the model as it was. Reference: the serial run of the same code.
#include <gtest/gtest.h>

#include <cstring>
#include <thread>

#include "model/compile.h"
#include "support/fixture.h"

namespace flexmbd {
namespace {

// A rigid pendulum driven about its pin, a modal beam on a revolute joint, an ANCF cable
// clamped to the ground, a spring from the cable's tip to the pendulum, gravity.
const char* kMixed = R"J({
  "bodies": [
    {"name": "arm", "type": "rigid", "mass": 1, "inertia": [0.01, 0.01, 0.01], "position": [0.5, 0, 0]},
    {"name": "flex", "type": "beam", "from": [0, 0, -1], "to": [1, 0, -1],
     "section": {"shape": "rectangle", "width": 0.02, "height": 0.01},
     "material": {"density": 7800, "youngs_modulus": 1e9},
     "formulation": {"type": "modal", "modes": 3, "fe_elements": 6, "mode_set": "craig-bampton"}},
    {"name": "cable", "type": "beam", "from": [0, 0, -2], "to": [1, 0, -2],
     "section": {"shape": "circle", "diameter": 0.01},
     "material": {"density": 7800, "youngs_modulus": 1e9}, "formulation": {"type": "ancf-cable", "elements": 4}}],
  "joints": [
    {"name": "pin", "type": "revolute", "axis": [0, 0, 1], "a": {"body": "arm", "point": [-0.5, 0, 0]}, "b": {"body": "ground"}},
    {"name": "drive", "type": "motion", "dof": "rz", "value": "0.5*sin(4*t)", "a": {"body": "arm", "point": [-0.5, 0, 0]}, "b": {"body": "ground"}},
    {"name": "hinge", "type": "revolute", "axis": [0, 1, 0], "a": {"body": "flex", "s": 0}, "b": {"body": "ground"}},
    {"name": "clamp", "type": "fixed", "a": {"body": "cable", "s": 0}, "b": {"body": "ground"}}],
  "forces": [
    {"name": "spring", "type": "spring_damper", "a": {"body": "cable", "s": 1}, "b": {"body": "arm", "point": [0.5, 0, 0]},
     "stiffness": 50, "damping": 0.1}],
  "sensors": [{"name": "tip", "type": "position", "at": {"body": "cable", "s": 1}},
              {"name": "e", "type": "energy"}, {"name": "r", "type": "reaction", "joint": "pin"},
              {"name": "m", "type": "modal_coordinates", "body": "flex"}],
  "solver": {"integrator": "hht", "step": 1e-3, "t_end": 0.05}
})J";

spec::Model parse(const std::string& json) {
  spec::Model model;
  const auto issues = io::parseModel(json, model);
  if (!issues.empty()) throw std::runtime_error(issues[0].path + ": " + issues[0].message);
  return model;
}

// Every sample row of a run of `compiled`, then the final q (a run with its own Data).
std::vector<double> runOnce(const std::shared_ptr<const Model>& compiled, const spec::Model& spec) {
  std::vector<spec::Issue> issues;
  auto sim = Simulation::create(compiled, spec, issues);
  if (!sim) throw std::runtime_error(issues[0].message);
  std::vector<double> out;
  const RunResult r = sim->run([&](double t, const std::vector<double>& row) {
    out.push_back(t);
    out.insert(out.end(), row.begin(), row.end());
  });
  if (r.status != "ok") throw std::runtime_error(r.error);
  const VecX& q = sim->state().q;
  out.insert(out.end(), q.data(), q.data() + q.size());
  return out;
}

bool bitwiseEqual(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// The model's layout, pattern and one evaluation (forces, constraints, KKT values) at a fixed
// off-manifold state with a fresh Data: changes if anything reached through the model does.
std::vector<double> fingerprint(const Model& model) {
  std::vector<double> f{double(model.n), double(model.m), double(model.joint_rows)};
  for (const auto* v : {&model.body_offset, &model.joint_row, &model.body_row, &model.sensor_marker})
    f.insert(f.end(), v->begin(), v->end());
  const SparseMatrix& S = model.pattern.structure();
  f.insert(f.end(), S.outerIndexPtr(), S.outerIndexPtr() + S.outerSize() + 1);
  f.insert(f.end(), S.innerIndexPtr(), S.innerIndexPtr() + S.nonZeros());
  f.insert(f.end(), model.scale.data(), model.scale.data() + model.n);
  Data data(model);
  SystemDae dae(model, data);
  VecX q, v;
  initialState(model, q, v);
  for (int i = 0; i < model.n; ++i) q[i] += 0.01 * std::sin(i + 1.0), v[i] = std::cos(i + 1.0);
  dae.evaluate(0.3, q, v);
  dae.assembleKkt(VecX::Constant(model.n, 0.5), VecX::Constant(model.m, 2.0), {1, 0.3, 0.2, 1});
  for (const VecX* x : {&dae.Q(), &dae.phi(), &dae.phiT(), &dae.gamma()})
    f.insert(f.end(), x->data(), x->data() + x->size());
  f.insert(f.end(), dae.kkt().valuePtr(), dae.kkt().valuePtr() + dae.kkt().nonZeros());
  return f;
}

TEST(ModelData, OneCompiledModelRunsOnTwoThreadsBitForBitAsASerialRun) {
  const spec::Model spec = parse(kMixed);
  std::vector<spec::Issue> issues;
  const std::shared_ptr<const Model> compiled = compileSystem(spec, issues);
  ASSERT_TRUE(compiled) << issues[0].message;
  const std::vector<double> before = fingerprint(*compiled);
  const std::vector<double> serial = runOnce(compiled, spec);
  ASSERT_GT(serial.size(), 50u);

  std::vector<double> a, b;
  std::thread ta([&] { a = runOnce(compiled, spec); });
  std::thread tb([&] { b = runOnce(compiled, spec); });
  ta.join();
  tb.join();
  EXPECT_TRUE(bitwiseEqual(a, serial)) << "thread a";
  EXPECT_TRUE(bitwiseEqual(b, serial)) << "thread b";
  EXPECT_TRUE(bitwiseEqual(fingerprint(*compiled), before)) << "the runs changed the model";
}

TEST(ModelData, ASimulationOfACompiledModelMatchesOneThatCompilesItself) {
  // Reference: Simulation::create(spec), which compiles its own model.
  const spec::Model spec = parse(kMixed);
  std::vector<spec::Issue> issues;
  auto own = Simulation::create(spec, issues);
  ASSERT_TRUE(own);
  std::vector<double> rows;
  own->run([&](double t, const std::vector<double>& row) {
    rows.push_back(t);
    rows.insert(rows.end(), row.begin(), row.end());
  });
  const VecX& q = own->state().q;
  rows.insert(rows.end(), q.data(), q.data() + q.size());
  EXPECT_TRUE(bitwiseEqual(runOnce(own->sharedModel(), spec), rows));
}

TEST(ModelData, ASimulationRejectsAModelCompiledFromOtherSensors) {
  // Reference: the sensor markers live in the compiled model, one per spec sensor.
  spec::Model spec = parse(kMixed);
  std::vector<spec::Issue> issues;
  const auto compiled = compileSystem(spec, issues);
  ASSERT_TRUE(compiled);
  spec.sensors.pop_back();
  EXPECT_EQ(Simulation::create(compiled, spec, issues), nullptr);
  EXPECT_FALSE(issues.empty());
}

}  // namespace
}  // namespace flexmbd
