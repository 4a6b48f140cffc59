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
//   [--executor local|slurm --spool DIR [Slurm options]] (slurm: docs/slurm.md)
// Exit: 0 done, 1 bad usage or an output that cannot be written, 2 invalid model or plan,
// 3 the reference run failed.
int tradeoff(const std::vector<std::string>& args);
// flexmbd batch PLAN.json [--executor local|slurm] [--models DIR] [--out TABLE.csv]
//   [--json TABLE.json] [--workers N] [Slurm options] [--quiet]: the plan POST /api/batch takes,
// run to its end; the table GET /api/batch/{id} returns. Exit: 0 every run done, 1 bad usage,
// 2 invalid plan, 3 a run did not end done.
int batch(const std::vector<std::string>& args);
// The Slurm options of batch and serve (docs/slurm.md): --spool DIR, --slurm-binary PATH,
// --partition P, --account A, --time-limit T, --throttle K, --sbatch-arg ARG (repeatable),
// --retries N, --spool-quota-mb N, --poll-seconds S. False when args[i] is none of them; `given`
// turns true when it is one.
}  // namespace flexmbd::cli
namespace flexmbd::server {
struct SlurmOptions;
}
namespace flexmbd::cli {
bool slurmOption(const std::vector<std::string>& args, size_t& i, server::SlurmOptions& o, bool& given);
// flexmbd serve [--port 8080] [--ws-port 8081] [--bind 127.0.0.1] [--models DIR] [--web DIR]
int serve(const std::vector<std::string>& args);

}  // namespace flexmbd::cli
