// What the web page needs to draw a run (docs/streaming.md): the scene message, sent once per
// client, and the binary frames. A frame is the generalized coordinates q of the whole system
// at one output time, as float32: rigid and modal bodies carry their frame pose (position,
// Euler parameters) and modal coordinates, ANCF bodies their nodal positions and gradients.
// The page rebuilds every drawn point from q and the static data of the scene (reference
// nodes, mode shapes, element topology), so nothing static is re-sent per frame.
//
// Frame layout (little-endian): u32 kind = 1, u32 frame index, f64 t (s), f32 q[n].
#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Dense>

namespace flexmbd {
class Simulation;
}

namespace flexmbd::server {

constexpr std::uint32_t kFrameKind = 1;
constexpr std::size_t kFrameHeaderBytes = 16;

// The scene message (JSON text, {"type":"scene", ...}) of a compiled simulation, before it
// runs: every body with its formulation, the slice of q it owns, its display shape and
// reference geometry. `run_id` and `model_name` are echoed for the page.
std::string sceneMessage(Simulation& sim, const std::string& run_id,
                         const std::string& model_name);

// Appends nothing: replaces `out` with the encoded frame.
void encodeFrame(std::uint32_t index, double t, const Eigen::VectorXd& q, std::string& out);

// Size of a frame of n coordinates, bytes.
inline std::size_t frameBytes(long n) { return kFrameHeaderBytes + 4 * static_cast<std::size_t>(n); }

}  // namespace flexmbd::server
