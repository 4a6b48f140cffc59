// The streaming half of `flexmbd serve` (interfaces.md section 4, docs/streaming.md) over
// websocketpp + standalone Asio, on one I/O thread: ws://HOST:PORT/stream?run=ID follows a
// run started through REST (live while it runs, a replay of its recorded frames after), and
// ws://HOST:PORT/stream?model=NAME starts a run of a stored model for viewing (cancelled when
// its last client leaves). Each client gets the scene message, then binary frames (scene.h),
// paced by its own playback clock (real time, xN, or as fast as it reads), and may pause,
// resume, restart, seek and change speed. A client's queue is bounded: a slow client gets
// frames dropped (counted, and told so), never slowing the solver or the other clients.
// websocketpp stays inside stream.cpp (built with ASIO_STANDALONE).
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "runs.h"

namespace flexmbd::server {

class ModelStore;

// A client's command message (docs/streaming.md): {"cmd": "pause" | "resume" | "restart" |
// "status"}, {"cmd": "speed", "value": 2 or "max"}, {"cmd": "seek", "t": 1.5}.
struct Control {
  enum class Cmd { pause, resume, restart, speed, seek, status };
  Cmd cmd = Cmd::status;
  double value = 0.0;  // speed: factor on real time (0 = as fast as the client reads); seek: t (s)
};

// Parses one text message; false with `error` (the message the client gets) when it is not a
// command. Does not throw.
bool parseControl(const std::string& text, Control& out, std::string& error);

struct StreamOptions {
  std::string bind = "127.0.0.1";
  int port = 8081;                        // 0: any free port (tests)
  std::size_t max_clients = 64;           // more get 503 at the handshake
  std::size_t max_queue_bytes = 2 << 20;  // per client, queued and not yet written
  double tick_s = 0.004;                  // pump period
  // Required at the upgrade when not empty: ?token=T or `Authorization: Bearer T` (else 401).
  std::string token;
};

class StreamServer {
 public:
  // Starts a run of stored model `name` for viewing; nullptr with `status` (HTTP code) and
  // `error` when it cannot.
  using LiveStarter =
      std::function<std::shared_ptr<Run>(const std::string& name, int& status, std::string& error)>;
  // The starter of `flexmbd serve`: the model from `store` (400 for an invalid name, 404 for
  // none, 400 with its first problem when invalid), queued on `runs` (429/503 when refused).
  static LiveStarter storedModels(const ModelStore& store, RunManager& runs);

  StreamServer(const StreamOptions& options, RunManager& runs, LiveStarter live);
  ~StreamServer();
  // Listens; returns the port (the chosen one when options.port is 0), or -1 on failure.
  int bind();
  // Serves until stop() (blocking). Call bind() first.
  void serve();
  // Closes every connection (going away) and ends serve(). Safe from any thread.
  void stop();
  // Connected clients (any thread).
  std::size_t clients() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace flexmbd::server
