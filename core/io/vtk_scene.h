// What ParaView output shows of a model (docs/paraview.md): every body as cells over material
// points, and every joint's points as vertices. The points are markers on the bodies of a model
// compiled for the purpose (model/compile.h, MarkerHook), so each position and velocity comes
// from the body's own formulation: ANCF beams and cables sampled along each element from its
// shape functions (line segments), ANCF plates over each element (quads), modal bodies at their FE
// nodes with the modes applied (segments along a beam, quads on a plate grid, else vertices),
// rigid bodies as a vertex at their centre of mass and their shape's surface (box, cylinder,
// sphere), a rigid beam's axis, a rigid plate's rectangle, or for a rigid body without a shape
// a stick figure from its centre of mass to its joint and force points. No JSON, no files:
// io/vtk_writer.h writes it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "model/model.h"
#include "model/spec.h"

namespace flexmbd::io {

// VTK cell types used (vtkCellType.h).
// Lines are segments (VTK_LINE), not polylines: meshio reads no polylines.
enum class VtkCell : std::uint8_t { Vertex = 1, Line = 3, Triangle = 5, Polygon = 7, Quad = 9 };

struct VtkSceneOptions {
  int segments_per_element = 4;  // ANCF: pieces each element is drawn in, along each direction
  int shape_segments = 16;       // rigid cylinders and spheres: pieces around the axis
};

// Positions and velocities of the scene's points at one state (world, m and m/s).
struct VtkPointValues {
  std::vector<Vec3> position, displacement, velocity;
};

class VtkScene {
 public:
  // Compiles `model` with a marker at every display point (a second compile of the model;
  // q and v of a run of the same spec fit it). Throws std::invalid_argument with the
  // problems when the model does not compile.
  explicit VtkScene(const spec::Model& model, const VtkSceneOptions& options = {});

  // Size of the q and v a state has (the model's coordinates).
  int coordinates() const { return model_->n; }
  // Bodies by index (0: the ground, then the spec's order) and joints by index (the spec's).
  const std::vector<std::string>& bodyNames() const { return body_names_; }
  const std::vector<std::string>& jointNames() const { return joint_names_; }

  std::size_t points() const { return points_.size(); }
  std::size_t cells() const { return cell_types_.size(); }
  // Per point: its body; per cell: type, body, joint (-1 for a body's own cells), and the
  // points of each cell (connectivity, cells one after the other; offsets: each cell's end).
  const std::vector<int>& pointBody() const { return point_body_; }
  const std::vector<VtkCell>& cellTypes() const { return cell_types_; }
  const std::vector<int>& cellBody() const { return cell_body_; }
  const std::vector<int>& cellJoint() const { return cell_joint_; }
  const std::vector<long>& connectivity() const { return connectivity_; }
  const std::vector<long>& offsets() const { return offsets_; }

  // Every point's position, its displacement from its position in the model's initial
  // configuration (bodies' initialState, before the run's initial conditions) and its
  // velocity J v, at coordinates q and velocities v (sized coordinates()). Throws
  // std::invalid_argument for other sizes.
  void evaluate(const VecX& q, const VecX& v, VtkPointValues& out) const;

 private:
  struct Point {
    int body = 0;
    int marker = 0;
  };
  struct Builder;

  void addCell(VtkCell type, int body, int joint, const std::vector<int>& points);
  // Scratch of the kinematics: J and Jv (3 x the most coordinates a point depends on), v's.
  struct Scratch {
    MatX J, Jv;
    VecX vm;
  };
  Scratch scratch() const;
  void position(const Point& p, const VecX& q, const VecX& v, Scratch& s, Vec3& x,
                Vec3* xdot) const;

  std::shared_ptr<const Model> model_;
  std::vector<Point> points_;
  std::vector<Vec3> reference_;
  std::vector<int> point_body_;
  std::vector<VtkCell> cell_types_;
  std::vector<int> cell_body_, cell_joint_;
  std::vector<long> connectivity_, offsets_;
  std::vector<std::string> body_names_, joint_names_;
};

}  // namespace flexmbd::io
