// flexmbd: the command line (interfaces.md section 2).
//   flexmbd run MODEL.json [--out FILE.csv] [--set PATH=VALUE]... [--t-end T]
//               [--integrator NAME] [--step H] [--rtol R] [--max-model-gb G] [--quiet]
//               [--vtk DIR] (ParaView files of every row: docs/paraview.md)
//   flexmbd check MODEL.json
//   flexmbd modes MODEL.json BODY
//   flexmbd tradeoff MODEL.json [--integrators A,B] [--steps H,...] [--formulation BODY=F,...]
//                    [--tolerance TOL] [--out TABLE.csv] [--svg PLOT.svg] ... (docs/tradeoff.md)
//   flexmbd batch PLAN.json [--executor local|slurm] [--spool DIR] ... (docs/slurm.md)
//   flexmbd serve [--port 8080] [--ws-port 8081] [--bind 127.0.0.1] [--models DIR]
// Exit status: 0 done, 1 bad usage, 2 invalid model, 3 simulation failed.
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "cli.h"

namespace {

void usage() {
  std::cerr << "usage:\n"
               "  flexmbd run MODEL.json [--out FILE.csv] [--set PATH=VALUE]... [--t-end T]\n"
               "              [--integrator NAME] [--step H] [--rtol R] [--max-model-gb G] [--quiet]\n"
               "              [--vtk DIR]\n"
               "  flexmbd check MODEL.json\n"
               "  flexmbd modes MODEL.json BODY\n"
               "  flexmbd tradeoff MODEL.json [--integrators A,B] [--steps H1,H2|none] [--rtols R1,R2]\n"
               "                   [--formulation BODY=rigid,modal:4,ancf-beam:8]... [--sensors S1,S2]\n"
               "                   [--tolerance TOL] [--reference FILE.csv | --reference-integrator NAME\n"
               "                   --reference-step H | --reference-rtol R] [--plan PLAN.json]\n"
               "                   [--set PATH=VALUE]... [--t-end T] [--repeat N]\n"
               "                   [--out TABLE.csv] [--json REPORT.json] [--svg PLOT.svg] [--quiet]\n"
               "                   [--executor local|slurm --spool DIR [Slurm options as batch]]\n"
               "  flexmbd batch PLAN.json [--executor local|slurm] [--models DIR] [--out TABLE.csv]\n"
               "                [--json TABLE.json] [--workers N] [--spool DIR] [--partition P]\n"
               "                [--account A] [--time-limit T] [--throttle K] [--sbatch-arg ARG]...\n"
               "                [--retries N] [--slurm-binary PATH] [--spool-quota-mb N] [--quiet]\n"
               "  flexmbd serve [--port 8080] [--ws-port 8081] [--bind 127.0.0.1] [--models DIR]\n"
               "                [--web DIR] [--default-model NAME] [--workers N] [--max-queued N]\n"
               "                [--max-clients N] [--max-model-gb G] [--max-run-seconds S]\n"
               "                [--max-run-cpu-seconds S] [--token T] [--max-requests-per-client N]\n"
               "                [--results DIR | --no-results] [--results-quota-mb N]\n"
               "                [--executor local|slurm] [--spool DIR] [Slurm options as batch]\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    usage();
    return argc < 2 ? 1 : 0;
  }
  const std::string cmd = argv[1];
  std::vector<std::string> args(argv + 2, argv + argc);
  try {
    if (cmd == "run") return flexmbd::cli::run(args);
    if (cmd == "check") return flexmbd::cli::check(args);
    if (cmd == "modes") return flexmbd::cli::modes(args);
    if (cmd == "tradeoff") return flexmbd::cli::tradeoff(args);
    if (cmd == "serve") return flexmbd::cli::serve(args);
    if (cmd == "batch") return flexmbd::cli::batch(args);
  } catch (const flexmbd::cli::UsageError& e) {
    std::cerr << "flexmbd " << cmd << ": " << e.what() << "\n";
    usage();
    return 1;
  }
  std::cerr << "flexmbd: unknown command '" << cmd << "'\n";
  usage();
  return 1;
}
