// The training loop of `gdcbf train`: minibatches from a seeded sampler, Algorithm 1's step, metrics as
// CSV every K steps, checkpoints (atomic) every K steps, at the end and when interrupted. A run
// directory holds config.json, metrics.csv and checkpoint.h5; resuming from it continues bit for bit
// as if the run had never stopped (the sampler's generator state is in the checkpoint, and metric rows
// written after the checkpoint are dropped).
#pragma once

#include "gdcbf/neural/agent.hpp"
#include "gdcbf/neural/checkpoint.hpp"
#include "gdcbf/neural/run_settings.hpp"

#include <memory>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace gdcbf::neural {

// The options of one run; make_config (run_settings.hpp) builds them from a preset, a method, a run's
// record and single settings: train_options(settings) below.
struct TrainOptions {
  std::string data_path;
  std::string run_dir;
  AgentConfig config;
  std::int64_t steps = 500'000;
  std::int64_t metrics_every = 1000;
  std::int64_t checkpoint_every = 50'000;
  bool resume = false;  // continue the run in run_dir (its configuration wins; `steps` may extend it)
  // Not empty: the data must have this checksum (run_settings.hpp), or nothing is written.
  std::string data_checksum;
  int threads = 0;      // 0: all cores

  // Called after every step with (steps done, total); returning false stops the run with a checkpoint.
  std::function<bool(std::int64_t, std::int64_t)> on_step;

  // A learning curve: every `evaluate_every` steps (and at the budget's last step) the checkpoint is
  // written and `evaluate(step)` scores it (it may load the run: the checkpoint is the current agent),
  // returning one value per name of `curve_columns`; the row goes to curve.csv. Resumable like
  // metrics.csv: a resume drops the rows after its checkpoint and redoes a missing one at it. Training's
  // numbers do not depend on it. 0: no curve.
  std::int64_t evaluate_every = 0;
  std::vector<std::string> curve_columns;
  std::function<std::vector<double>(std::int64_t)> evaluate;
};

struct TrainResult {
  std::int64_t steps_done = 0;
  std::int64_t resumed_from = -1;  // the checkpoint's step when resumed, else -1
  bool interrupted = false;
  double seconds = 0;
  StepMetrics last;
};

// Throws std::invalid_argument unless the options give a run: 0 to 1024 threads, and steps,
// metrics_every and checkpoint_every at least 1. train() checks them before it writes anything; so does
// a caller that writes into the run directory first (the Python train, which puts its dataset there).
void check_train_options(const TrainOptions& options);

TrainResult train(const TrainOptions& options);

// The options of a run with `settings` (its budget and data; run_dir, threads and resume stay to set).
TrainOptions train_options(const RunSettings& settings);

// The file names inside a run directory.
std::string run_checkpoint_path(const std::string& run_dir);
std::string run_metrics_path(const std::string& run_dir);
std::string run_curve_path(const std::string& run_dir);
std::string run_config_path(const std::string& run_dir);

// An agent restored from a run's checkpoint (with the normaliser it was trained with).
struct LoadedRun {
  AgentConfig config;
  Normalizer normalizer;
  std::unique_ptr<Agent> agent;
  std::string data_path;
};
LoadedRun load_run(const std::string& run_dir, int batch_size = 0);  // 0: the run's batch size

}  // namespace gdcbf::neural
