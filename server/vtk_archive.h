// The ParaView files of a finished run as one POSIX tar (ustar, uncompressed) that
// GET /api/runs/{id}/vtk sends (docs/server.md): NAME.pvd first, then NAME_000000.vtu, ...
// one per recorded frame, as `flexmbd run --vtk` writes them (core/io/vtk_writer.h), from the
// frames' float32 q and v. Made one entry at a time, so that a long run is never held whole.
// No HTTP here: rest.cpp sends the pieces.
#pragma once

#include <cstddef>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include "io/vtk_scene.h"
#include "runs.h"

namespace flexmbd::server {

// A ustar header block (512 bytes) of a regular file `name` (< 100 bytes) of `size` bytes.
// Throws std::invalid_argument for a longer name.
std::string tarHeader(const std::string& name, std::size_t size, std::time_t mtime);
// Zero bytes that pad `size` bytes of content to a whole 512-byte block.
std::string tarPadding(std::size_t size);

class VtkArchive {
 public:
  // The scene of `spec` (compiled again; throws std::invalid_argument when it does not fit
  // the frames) and the frames' files under `stem`.
  VtkArchive(const spec::Model& spec, std::vector<Frame> frames, const std::string& stem);
  // The next piece of the tar (an entry's header, content and padding; the end blocks last):
  // false when there is none left.
  bool next(std::string& piece);

 private:
  io::VtkScene scene_;
  std::vector<Frame> frames_;
  std::string stem_;
  std::time_t mtime_;
  io::VtkPointValues values_;
  std::size_t at_ = 0;  // 0: the .pvd, 1 + i: frame i, then the end
};

}  // namespace flexmbd::server
