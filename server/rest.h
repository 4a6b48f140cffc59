// The REST half of `flexmbd serve` (interfaces.md section 3, docs/server.md) over cpp-httplib:
// the models folder (list, read, validated atomic write, delete), runs and batches (through a
// RunManager the caller owns), the model schema, the page's configuration and the static
// files of web/.
// Bad requests get a 4xx with a JSON message; a handler's exception becomes a 500 with its
// message: the server never crashes on a request.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "runs.h"

namespace flexmbd::server {

struct ServerOptions {
  std::string bind = "127.0.0.1";
  int port = 8080;             // 0: any free port (tests)
  int ws_port = 8081;
  std::string models = "models";
  std::string web = "web";
  std::string default_model;   // the model the page opens first ("" = none)
  size_t max_body = 8 << 20;   // bytes
  double max_model_bytes = 4e9;  // memory a model may need (analysis/model_size.h)
  RunLimits runs;
  // Where batches and trade-offs run unless a request says ("local" or "slurm"; slurm needs
  // the RunManager's Slurm executor: RunManager::useSlurm).
  std::string executor = "local";
  std::size_t max_stream_clients = 64;
  // Required on /api/ requests when not empty (access.h; `serve` sets one beyond loopback).
  std::string token;
  std::size_t max_requests_per_client = 8;  // in flight per client address; more get 429
  // The results folder (results_store.h): "" keeps results in memory only. `flexmbd serve`
  // defaults to a `results` folder next to the models folder.
  std::string results;
  std::uint64_t results_quota_bytes = std::uint64_t(1024) << 20;
};

class RestServer {
 public:
  // Throws std::runtime_error when the models folder does not exist.
  RestServer(const ServerOptions& options, RunManager& runs);
  ~RestServer();
  // Binds; returns the port (the chosen one when options.port is 0), or -1 on failure.
  int bind();
  // Serves until stop() (blocking). Call bind() first.
  void serve();
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace flexmbd::server
