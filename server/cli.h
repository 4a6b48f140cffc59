// The CLI subcommands; each returns the process exit status.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace flexmbd::cli {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The value after option args[i] (i advances to it); throws UsageError when it is missing.
const std::string& optionValue(const std::vector<std::string>& args, size_t& i);
// PATH and VALUE of a --set PATH=VALUE option; throws UsageError.
std::pair<std::string, std::string> setOption(const std::string& kv);

int run(const std::vector<std::string>& args);
int check(const std::vector<std::string>& args);
int modes(const std::vector<std::string>& args);
// flexmbd tradeoff MODEL.json [--integrators A,B] [--steps H,...|none] [--rtols R,...]
//   [--formulation BODY=F,...]... [--sensors S,...] [--tolerance TOL] [--reference FILE.csv]
//   [--reference-integrator NAME] [--reference-step H] [--reference-rtol R] [--plan PLAN.json]
//   [--set PATH=VALUE]... [--t-end T] [--repeat N] [--out TABLE.csv] [--json FILE] [--svg FILE]
// Exit: 0 done, 1 bad usage or an output that cannot be written, 2 invalid model or plan,
// 3 the reference run failed.
int tradeoff(const std::vector<std::string>& args);
// flexmbd serve [--port 8080] [--ws-port 8081] [--bind 127.0.0.1] [--models DIR] [--web DIR]
int serve(const std::vector<std::string>& args);

}  // namespace flexmbd::cli
