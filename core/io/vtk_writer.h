// ParaView output of a run (docs/paraview.md): one VTK XML UnstructuredGrid file (.vtu, ASCII,
// numbers in their shortest exact decimal form) per output row and a .pvd collection that lists
// each file with its time. A .vtu holds the scene of io/vtk_scene.h: points with the point data
// `displacement` and `velocity` (vectors, m and m/s) and `body` (the body's index), cells with
// the cell data `body` and `joint` (the joint's index for its points' vertices, -1 for a body's
// own cells), the field data `TimeValue` (s), and the bodies' and joints' names by index in a
// comment at the top.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "io/vtk_scene.h"

namespace flexmbd::io {

// The .vtu text of the scene's points at time t (values from VtkScene::evaluate).
std::string vtuText(const VtkScene& scene, double t, const VtkPointValues& values);
// The .pvd text: a collection of `files` (names relative to the .pvd) at `times` (s).
std::string pvdText(const std::vector<double>& times, const std::vector<std::string>& files);
// A file name stem from a model name: letters, digits, '.', '_' and '-' kept, anything else
// '_', at most 80 characters; "model" for an empty one.
std::string vtkStem(const std::string& name);
// File i of a series: STEM_000012.vtu (six digits, more when needed).
std::string vtuFileName(const std::string& stem, std::size_t i);

// Writes a series into a folder: STEM_000000.vtu, ... as rows come, STEM.pvd by finish().
class VtkSeriesWriter {
 public:
  // Makes `dir` (and its parents) when missing; throws std::runtime_error naming it when it
  // cannot be made or is not a folder.
  VtkSeriesWriter(const VtkScene& scene, const std::string& dir, const std::string& stem);
  // Writes the next row's file; throws std::runtime_error when it cannot be written.
  void write(double t, const VecX& q, const VecX& v);
  // Writes STEM.pvd listing every row written; throws std::runtime_error when it cannot.
  void finish();

  std::size_t rows() const { return times_.size(); }
  std::size_t bytes() const { return bytes_; }  // written so far
  const std::string& pvdPath() const { return pvd_; }

 private:
  const VtkScene& scene_;
  std::string dir_, stem_, pvd_;
  VtkPointValues values_;
  std::vector<double> times_;
  std::vector<std::string> files_;
  std::size_t bytes_ = 0;
};

}  // namespace flexmbd::io
