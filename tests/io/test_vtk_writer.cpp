// ParaView output (io/vtk_scene.h, io/vtk_writer.h): seed scenes run through the library, their
// series written and read back by Debian's VTK (tests/io/vtk_check.py, /usr/bin/python3 with
// python3-vtk9), each sensor's material point against the sensor columns of the same run; and
// the scene's own counts and values against their definitions.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/csv.h"
#include "io/vtk_scene.h"
#include "io/vtk_writer.h"
#include "model/compile.h"
#include "support/fixture.h"
#include "support/vtk_check.h"

namespace flexmbd {
namespace {

namespace fs = std::filesystem;

std::string tempDir(const std::string& name) {
  const std::string d = ::testing::TempDir() + "/vtk_" + std::to_string(getpid()) + "_" + name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

using test::checkVtk;
using test::sensorArg;

// Runs models/FILE to t_end with the CSV and the ParaView series in dir; returns the spec.
spec::Model runWithVtk(const std::string& file, double t_end, const std::string& dir) {
  LoadedModel loaded = loadModel(test::readModel(file), FLEXMBD_MODELS_DIR,
                                 {{"solver.t_end", io::formatNumber(t_end)}});
  if (!loaded.ok()) throw std::runtime_error(loaded.issues.front().message);
  io::VtkScene scene(loaded.spec);
  io::VtkSeriesWriter vtk(scene, dir, "run");
  std::ofstream csv_file(dir + "/run.csv");
  io::CsvWriter csv(csv_file);
  csv.header(loaded.sim->columns());
  Simulation& sim = *loaded.sim;
  const RunResult r = sim.run([&](double t, const std::vector<double>& v) {
    csv.row(t, v);
    vtk.write(t, sim.state().q, sim.state().v);
  });
  if (r.status != "ok") throw std::runtime_error(r.error);
  csv.flush();
  vtk.finish();
  return loaded.spec;
}

// Positions are written exactly (shortest round-trip decimals) and come from the same marker
// kinematics the sensors use: 1e-9 m leaves room for a marker at a node found from s in another
// element (same point, other shape functions) and nothing else.
constexpr double kTol = 1e-9;

TEST(VtkWriter, CableSeedSceneMatchesItsTipSensorWithTheVtkReader) {
  // Seed scene 6.2-like: an ANCF cable cantilever with a rigid sphere at its tip.
  const std::string dir = tempDir("cable");
  const spec::Model m = runWithVtk("seed-flexible-cantilever.json", 0.05, dir);
  const test::VtkChecked c =
      checkVtk(dir + "/run.pvd " + dir + "/run.csv" + sensorArg("--point", m, "tip") +
               " --tol 1e-9 --zero-at-start --meshio --joints " + std::to_string(m.joints.size()));
  EXPECT_EQ(c.code, 0) << c.out;
  EXPECT_NE(c.out.find("\"files\": 51"), std::string::npos) << c.out;  // 0.05 s every 1 ms
}

TEST(VtkWriter, ModalSeedSceneMatchesItsMidpointSensorAtTheFeNode) {
  // The modal beam: the FE node at s = 0.5 carries the sensor's mode shapes.
  const std::string dir = tempDir("modal");
  const spec::Model m = runWithVtk("seed-modal-beam.json", 0.05, dir);
  const test::VtkChecked c =
      checkVtk(dir + "/run.pvd " + dir + "/run.csv" + sensorArg("--point", m, "mid") +
               " --tol 1e-9 --joints " + std::to_string(m.joints.size()));
  EXPECT_EQ(c.code, 0) << c.out;
}

TEST(VtkWriter, MixedRigidAndModalSceneMatchesPositionAndVelocitySensors) {
  // Rigid crank (a beam), modal connecting rod, rigid box slider with position and velocity
  // sensors at its centre of mass.
  const std::string dir = tempDir("mixed");
  const spec::Model m = runWithVtk("flexible-slider-crank.json", 0.05, dir);
  const test::VtkChecked c =
      checkVtk(dir + "/run.pvd " + dir + "/run.csv" + sensorArg("--point", m, "slider") +
               sensorArg("--velocity", m, "vslider") + sensorArg("--point", m, "mid") +
               " --tol 1e-9 --meshio --joints " + std::to_string(m.joints.size()));
  EXPECT_EQ(c.code, 0) << c.out;
}

TEST(VtkWriter, AncfPlateSceneMatchesItsCornerSensors) {
  const std::string dir = tempDir("plate");
  const spec::Model m = runWithVtk("plate-pendulum.json", 0.05, dir);
  const test::VtkChecked c =
      checkVtk(dir + "/run.pvd " + dir + "/run.csv" + sensorArg("--point", m, "far") +
               sensorArg("--point", m, "corner") + " --tol 1e-9 --zero-at-start");
  EXPECT_EQ(c.code, 0) << c.out;
}

TEST(VtkWriter, TheCheckerFailsOnAWrongComparison) {
  // The tip's velocity compared with its position column: the check must say they differ.
  const std::string dir = tempDir("wrong");
  const spec::Model m = runWithVtk("seed-flexible-cantilever.json", 0.01, dir);
  const test::VtkChecked c =
      checkVtk(dir + "/run.pvd " + dir + "/run.csv" + sensorArg("--velocity", m, "tip"));
  EXPECT_EQ(c.code, 1) << c.out;
  EXPECT_NE(c.out.find("tip velocity: largest difference"), std::string::npos) << c.out;
}

constexpr const char* kSpinningBox = R"({
  "name": "spin", "gravity": [0, 0, 0],
  "bodies": [{"name": "box", "type": "rigid", "mass": 1, "inertia": [1, 0, 0, 0, 1, 0, 0, 0, 1],
              "position": [1, 2, 3], "velocity": [0.5, 0, 0], "angular_velocity": [0, 0, 2],
              "shape": {"type": "box", "size": [0.2, 0.4, 0.6]}},
             {"name": "rod", "type": "beam", "from": [0, 0, 0], "to": [1, 0, 0],
              "section": {"shape": "circle", "diameter": 0.01},
              "material": {"density": 7800, "youngs_modulus": 2e11},
              "formulation": {"type": "ancf-cable", "elements": 3}}],
  "joints": [{"name": "pin", "type": "spherical", "a": {"body": "rod", "s": 0}, "b": {"body": "ground"}}],
  "solver": {"t_end": 0.01, "step": 0.001}
})";

TEST(VtkScene, CountsPointsAndCellsByBody) {
  const std::unique_ptr<Simulation> sim = test::build(kSpinningBox);
  const io::VtkScene scene(sim->model());
  // box: centre + 8 corners; cable: 3 elements x 4 pieces + 1; the joint's two sides.
  EXPECT_EQ(scene.points(), 9u + 13u + 2u);
  // box: centre vertex + 6 quads; cable: 12 segments; the joint: two vertices.
  EXPECT_EQ(scene.cells(), 7u + 12u + 2u);
  EXPECT_EQ(scene.bodyNames(), (std::vector<std::string>{"ground", "box", "rod"}));
  int joint_vertices = 0;
  for (size_t c = 0; c < scene.cells(); ++c)
    if (scene.cellJoint()[c] == 0) {
      ++joint_vertices;
      EXPECT_EQ(scene.cellTypes()[c], io::VtkCell::Vertex);
    }
  EXPECT_EQ(joint_vertices, 2);
  EXPECT_EQ(scene.offsets().back(), static_cast<long>(scene.connectivity().size()));
}

TEST(VtkScene, RigidPointsMoveAtTheRigidBodyVelocity) {
  // Reference: v_P = v + omega x (p - r) for a rigid body, and zero displacement at the
  // initial state.
  const std::unique_ptr<Simulation> sim = test::build(kSpinningBox);
  const io::VtkScene scene(sim->model());
  VecX q, v;
  initialState(sim->compiledModel(), q, v);
  io::VtkPointValues out;
  scene.evaluate(q, v, out);
  const Vec3 r(1, 2, 3), vel(0.5, 0, 0), omega(0, 0, 2);
  for (size_t i = 0; i < scene.points(); ++i) {
    EXPECT_LT(out.displacement[i].norm(), 1e-15);
    if (scene.pointBody()[i] == 1)
      EXPECT_LT((out.velocity[i] - (vel + omega.cross(out.position[i] - r))).norm(), 1e-12) << i;
  }
  EXPECT_THROW(scene.evaluate(q.head(3), v, out), std::invalid_argument);
}

TEST(VtkWriter, PvdListsEveryFileWithItsTimeAndNamesAreSafe) {
  EXPECT_EQ(io::pvdText({0, 0.001}, {"a_000000.vtu", "a_000001.vtu"}),
            "<?xml version=\"1.0\"?>\n"
            "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
            "<Collection>\n"
            "<DataSet timestep=\"0\" group=\"\" part=\"0\" file=\"a_000000.vtu\"/>\n"
            "<DataSet timestep=\"0.001\" group=\"\" part=\"0\" file=\"a_000001.vtu\"/>\n"
            "</Collection>\n</VTKFile>\n");
  EXPECT_EQ(io::vtkStem("my model/../x\"y"), "my_model_.._x_y");
  EXPECT_EQ(io::vtkStem(""), "model");
  EXPECT_EQ(io::vtkStem(".."), "model");
  EXPECT_EQ(io::vtuFileName("m", 12), "m_000012.vtu");
  EXPECT_EQ(io::vtuFileName("m", 1234567), "m_1234567.vtu");
}

TEST(VtkWriter, AFolderThatCannotBeMadeIsAClearError) {
  const std::unique_ptr<Simulation> sim = test::build(kSpinningBox);
  const io::VtkScene scene(sim->model());
  const std::string file = tempDir("file") + "/plain";
  std::ofstream(file) << "x";
  try {
    io::VtkSeriesWriter w(scene, file + "/sub", "m");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot make the folder " + file + "/sub"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace flexmbd
