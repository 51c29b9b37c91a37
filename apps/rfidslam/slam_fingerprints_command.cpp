// `rfidslam slam fingerprints RUN --out OUT [--preset paper|scale] [--threshold P]
// [--search exhaustive|index] [--robust none|dcs|...] [--min-kernel-weight W] [--support N]
// [--online]`: Vorst & Zell's
// trajectory estimation from UHF fingerprints on a run folder. Writes trajectory.tum,
// odometry.tum, graph.g2o, loop_closures.csv, tags.csv, metrics.json (errors when the run has
// ground truth) and trajectory.png, all into OUT at once.
#include <iostream>
#include <memory>
#include <optional>

#include "command.hpp"
#include "rfidslam/experiments/fingerprint_outputs.hpp"
#include "rfidslam/io/run_io.hpp"

namespace rfidslam::app {
namespace {

namespace fp = rfidslam::fingerprints;
namespace ex = rfidslam::experiments;

struct FingerprintArgs {
  std::string run;
  std::string out;
  std::string preset = "paper";
  double threshold = 0.8;
  std::optional<std::string> search;  ///< the preset's when not given
  std::string robust = "none";
  double robust_delta = 1.0;
  double min_kernel_weight = fp::FingerprintConfig{}.loop_min_kernel_weight;
  std::size_t support = 0;
  bool online = false;
};

fp::FingerprintConfig make_config(const FingerprintArgs& a) {
  fp::FingerprintConfig c = a.preset == "scale" ? fp::scale_config() : fp::FingerprintConfig{};
  c.posterior_threshold = a.threshold;
  if (a.search) {
    c.search = *a.search == "index" ? fp::CandidateSearch::kInvertedIndex
                                    : fp::CandidateSearch::kExhaustive;
  }
  c.optimizer.robust = {graph::parse_robust_kernel(a.robust), a.robust_delta, true};
  c.loop_min_kernel_weight = a.min_kernel_weight;
  c.support_min = a.support;
  c.validate();
  return c;
}

void run_fingerprints(const FingerprintArgs& args) {
  const Run run = io::read_run(args.run);
  const ex::FingerprintOutcome outcome =
      ex::run_fingerprint_outcome(run, make_config(args), args.online);
  ex::write_fingerprint_outputs(args.out, run, outcome);
  std::cout << ex::fingerprint_metrics(outcome).dump() << '\n';
}

void add_fingerprints_command(CLI::App& slam) {
  CLI::App* cmd = slam.add_subcommand(
      "fingerprints", "Trajectory from UHF RFID fingerprints and odometry (Vorst & Zell 2010)");
  auto a = std::make_shared<FingerprintArgs>();
  cmd->add_option("run", a->run, "run folder")->required();
  cmd->add_option("--out", a->out, "output folder")->required();
  cmd->add_option("--preset", a->preset,
                  "paper (every parameter the paper's) or scale (long runs: the setting "
                  "bench/fingerprints_bench.cpp measures up to 10^6 inquiries)")
      ->check(CLI::IsMember({"paper", "scale"}));
  cmd->add_option("--threshold", a->threshold, "posterior threshold theta_p in [0.5, 1]");
  cmd->add_option("--search", a->search, "loop candidates: exhaustive (paper) or index (scale)")
      ->check(CLI::IsMember({"exhaustive", "index"}));
  cmd->add_option("--robust", a->robust, "kernel on loop edges: none (paper), huber, cauchy, dcs")
      ->check(CLI::IsMember({"none", "huber", "cauchy", "dcs"}));
  cmd->add_option("--robust-delta", a->robust_delta, "kernel width (DCS: phi)");
  cmd->add_option("--min-kernel-weight", a->min_kernel_weight,
                  "with a kernel: remove loop edges weighted below this at the optimum (0: off)");
  cmd->add_option("--support", a->support,
                  "sequence support: candidates need this many consistent neighbours (0: off, "
                  "the paper; the vorst experiments use 1)");
  cmd->add_flag("--online", a->online, "also run online; report latency and batch agreement");
  cmd->callback([a] { run_fingerprints(*a); });
}

RFIDSLAM_REGISTER_COMMAND("slam", add_fingerprints_command);

}  // namespace
}  // namespace rfidslam::app
