#include "gdcbf/neural/trainer.hpp"

#include "gdcbf/core/atomic_file.hpp"
#include "gdcbf/core/input_error.hpp"
#include "gdcbf/core/thread_count.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>

namespace gdcbf::neural {

std::string run_checkpoint_path(const std::string& run_dir) { return run_dir + "/checkpoint.h5"; }
std::string run_metrics_path(const std::string& run_dir) { return run_dir + "/metrics.csv"; }
std::string run_curve_path(const std::string& run_dir) { return run_dir + "/curve.csv"; }
std::string run_config_path(const std::string& run_dir) { return run_dir + "/config.json"; }

namespace {

constexpr const char* metrics_header =
    "step,loss_qh,loss_vh,loss_qr,loss_vr,loss_actor,mean_qh,share_qh_positive,mean_qr_safe,mean_qr_unsafe,"
    "leakage_gap,grad_qh,grad_vh,grad_qr,grad_vr,grad_actor";

std::string metrics_row(std::int64_t step, const StepMetrics& m) {
  return fmt::format("{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}",
                     step, m.loss_qh, m.loss_vh, m.loss_qr, m.loss_vr, m.loss_actor, m.mean_qh, m.share_qh_positive,
                     m.mean_qr_safe, m.mean_qr_unsafe, m.mean_qr_unsafe - m.mean_qr_safe, m.grad_qh, m.grad_vh,
                     m.grad_qr, m.grad_vr, m.grad_actor);
}

// Keeps the header and the rows up to `step` (rows after the last checkpoint are redone on resume). A
// run killed while writing a row leaves it without its newline (perhaps "1" of "1000,..."): only whole
// lines count. Rewritten atomically, so a kill now loses nothing either.
// Returns the last kept row's step (-1 if none).
std::int64_t truncate_rows(const std::string& path, const std::string& header, std::int64_t step) {
  std::vector<std::string> kept{header};
  std::int64_t last = -1;
  if (std::ifstream in(path); in) {
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line) && !in.eof()) {
      std::int64_t row_step = 0;
      const auto [end, error] = std::from_chars(line.data(), line.data() + line.size(), row_step);
      if (error != std::errc() || end == line.data() + line.size() || *end != ',') continue;
      if (row_step <= step) kept.push_back(line), last = row_step;
    }
  }
  write_file_atomically(path, [&](std::ostream& out) {
    for (const auto& line : kept) out << line << '\n';
  });
  return last;
}

std::string curve_header(const TrainOptions& o) {
  std::string header = "step";
  for (const std::string& c : o.curve_columns) header += "," + c;
  return header;
}

// Appends a metrics row; a full disk or a lost file stops training with the reason rather than going on
// with a curve that silently ends.
void append_row(std::ofstream& metrics, const std::string& path, const std::string& row) {
  errno = 0;
  metrics << row << '\n' << std::flush;
  if (!metrics) throw InputError(path, "", std::string("cannot write: ") + (errno != 0 ? std::strerror(errno) : "write failed"));
}

Checkpoint make_checkpoint(const Agent& agent, const AgentConfig& config, const TrainingData& data,
                           const std::mt19937_64& rng, const std::string& data_path) {
  Checkpoint c;
  c.arrays = agent.state();
  if (data.normalizer.enabled()) {
    c.arrays["normalizer/mean"] = data.normalizer.mean.cast<double>();
    c.arrays["normalizer/std"] = data.normalizer.std.cast<double>();
  }
  std::ostringstream state;
  state << rng;
  c.text["format"] = "gdcbf-checkpoint/1";
  c.text["config"] = config_to_json(config);
  c.text["sampler"] = state.str();
  c.text["data"] = data_path;
  c.text["r_min"] = fmt::format("{:.17g}", agent.r_min());
  c.text["observation_size"] = std::to_string(agent.observation_size());
  c.text["action_size"] = std::to_string(agent.action_size());
  return c;
}

const std::string& text_of(const Checkpoint& c, const std::string& path, const char* key) {
  const auto it = c.text.find(key);
  if (it == c.text.end()) throw InputError(path, key, "missing from the checkpoint");
  return it->second;
}

}  // namespace

void check_train_options(const TrainOptions& o) {
  check_thread_count(o.threads, "train");
  for (const auto& [name, value] : {std::pair{"steps", o.steps}, std::pair{"metrics_every", o.metrics_every},
                                    std::pair{"checkpoint_every", o.checkpoint_every}})
    if (value < 1) throw std::invalid_argument(fmt::format("train: {} is {}; it must be at least 1", name, value));
  if (o.evaluate_every < 0) throw std::invalid_argument(fmt::format("train: evaluate_every is {}; it must be 0 or more", o.evaluate_every));
  if (o.evaluate_every > 0 && !o.evaluate) throw std::invalid_argument("train: evaluate_every without an evaluate function");
}

TrainResult train(const TrainOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  check_train_options(o);  // before anything is written into the run directory
  std::filesystem::create_directories(o.run_dir);
  // A run killed while writing leaves its temporaries; nothing else writes into a run directory.
  remove_stale_temporaries(o.run_dir, {"checkpoint.h5", "config.json", "metrics.csv", "curve.csv"});
  const std::string checkpoint_path = run_checkpoint_path(o.run_dir);
  AgentConfig config = o.config;
  std::string data_path = o.data_path;
  Checkpoint resumed;
  if (o.resume) {
    resumed = read_checkpoint(checkpoint_path);
    config = config_from_json(text_of(resumed, checkpoint_path, "config"));
    if (data_path.empty()) data_path = text_of(resumed, checkpoint_path, "data");
  }
  std::string checksum;
  try {
    checksum = check_data_checksum(data_path, o.data_checksum);
  } catch (const std::invalid_argument& e) {
    throw InputError(data_path, "", std::string(e.what()).substr(data_path.size() + 2));
  }
  const Dataset data = read_dataset(data_path);
  if (o.resume)  // checkpoints from before these keys say nothing here; their arrays' sizes still decide below
    for (const auto& [key, name, got] : {std::tuple{"observation_size", "observations", data.observation_size()},
                                         std::tuple{"action_size", "actions", data.action_size()}})
      if (const auto it = resumed.text.find(key); it != resumed.text.end() && it->second != std::to_string(got))
        throw InputError(data_path, name, fmt::format("has {} dimensions, the run in {} was trained on {}", got, o.run_dir, it->second));
  const TrainingData training = prepare_training_data(data, config);
  if (o.threads > 0) omp_set_num_threads(o.threads);

  Agent agent(config, data.observation_size(), data.action_size(), training.r_min);
  std::mt19937_64 rng(config.seed ^ 0x9e3779b97f4a7c15ull);  // the sampler's own stream
  if (o.resume) {
    try {
      agent.set_state(resumed.arrays);
    } catch (const std::invalid_argument& e) {
      throw InputError(checkpoint_path, "", e.what());
    }
    std::istringstream(text_of(resumed, checkpoint_path, "sampler")) >> rng;
    truncate_rows(run_metrics_path(o.run_dir), metrics_header, agent.steps());
  } else {
    agent.initialize();
    write_file_atomically(run_metrics_path(o.run_dir), [](std::ostream& out) { out << metrics_header << '\n'; });
  }

  // The record says what reproduces the run (run_settings.hpp); a resume that extends it records the
  // new budget.
  const RunSettings record{config, {o.steps, o.metrics_every, o.checkpoint_every}, data_path, checksum};
  const std::string record_text = run_record_json(record) + '\n';
  std::ostringstream written;
  if (std::ifstream before(run_config_path(o.run_dir)); o.resume && before) written << before.rdbuf();
  if (written.str() != record_text)
    write_file_atomically(run_config_path(o.run_dir), [&](std::ostream& out) { out << record_text; });
  std::ofstream metrics(run_metrics_path(o.run_dir), std::ios::app);
  if (!metrics) throw InputError(run_metrics_path(o.run_dir), "", std::string("cannot write: ") + std::strerror(errno));
  Minibatch batch(data.observation_size(), data.action_size(), config.batch_size);
  TrainResult result;
  if (o.resume) result.resumed_from = agent.steps();
  std::int64_t saved_at = -1;  // the step of the last checkpoint written by this call
  const auto save = [&] {
    write_checkpoint(make_checkpoint(agent, config, training, rng, data_path), checkpoint_path);
    saved_at = agent.steps();
  };
  // The curve: its rows up to the checkpoint kept on resume; the checkpoint's own row redone if a kill
  // came between the checkpoint and the row.
  const std::string curve_path = run_curve_path(o.run_dir);
  std::ofstream curve;
  const auto evaluate_now = [&] {
    const std::vector<double> values = o.evaluate(agent.steps());
    if (values.size() != o.curve_columns.size())
      throw std::logic_error(fmt::format("train: evaluate gave {} values for {} curve columns", values.size(), o.curve_columns.size()));
    std::string row = std::to_string(agent.steps());
    for (double v : values) row += fmt::format(",{:.9g}", v);
    append_row(curve, curve_path, row);
  };
  if (o.evaluate_every > 0) {
    const std::string header = curve_header(o);
    std::int64_t last_row = -1;
    if (o.resume && std::filesystem::exists(curve_path)) last_row = truncate_rows(curve_path, header, agent.steps());
    else write_file_atomically(curve_path, [&](std::ostream& out) { out << header << '\n'; });
    curve.open(curve_path, std::ios::app);
    if (!curve) throw InputError(curve_path, "", std::string("cannot write: ") + std::strerror(errno));
    const bool due = agent.steps() == 0 || agent.steps() % o.evaluate_every == 0;
    if (due && last_row < agent.steps()) {
      if (agent.steps() == 0) save();  // the untrained agent's row: evaluate reads the checkpoint
      evaluate_now();
    }
  }
  while (agent.steps() < o.steps) {
    sample_minibatch(training, rng, batch);
    const bool record = o.metrics_every > 0 && (agent.steps() + 1) % o.metrics_every == 0;
    const StepMetrics m = agent.train_step(batch, record);
    if (record) {
      append_row(metrics, run_metrics_path(o.run_dir), metrics_row(agent.steps(), m));
      result.last = m;
    }
    // One checkpoint write per step, whether the checkpoint cadence, the curve's or the budget's end asks.
    const bool evaluate_due = o.evaluate_every > 0 && (agent.steps() % o.evaluate_every == 0 || agent.steps() == o.steps);
    if (evaluate_due || (o.checkpoint_every > 0 && agent.steps() % o.checkpoint_every == 0 && agent.steps() < o.steps)) save();
    if (evaluate_due) evaluate_now();
    if (o.on_step && !o.on_step(agent.steps(), o.steps)) {
      result.interrupted = true;
      break;
    }
  }
  if (saved_at != agent.steps()) save();
  result.steps_done = agent.steps();
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

LoadedRun load_run(const std::string& run_dir, int batch_size) {
  const std::string path = run_checkpoint_path(run_dir);
  const Checkpoint c = read_checkpoint(path);
  LoadedRun run;
  run.config = config_from_json(text_of(c, path, "config"));
  if (batch_size > 0) run.config.batch_size = batch_size;
  run.data_path = text_of(c, path, "data");
  const int obs = std::stoi(text_of(c, path, "observation_size"));
  const int act = std::stoi(text_of(c, path, "action_size"));
  run.agent = std::make_unique<Agent>(run.config, obs, act, std::stod(text_of(c, path, "r_min")));
  try {
    run.agent->set_state(c.arrays);
  } catch (const std::invalid_argument& e) {
    throw InputError(path, "", e.what());
  }
  if (const auto it = c.arrays.find("normalizer/mean"); it != c.arrays.end()) {
    run.normalizer.mean = it->second.cast<float>();
    run.normalizer.std = c.arrays.at("normalizer/std").cast<float>();
  }
  return run;
}

TrainOptions train_options(const RunSettings& s) {
  TrainOptions o;
  o.config = s.config;
  o.steps = s.budget.steps;
  o.metrics_every = s.budget.metrics_every;
  o.checkpoint_every = s.budget.checkpoint_every;
  o.data_path = s.data_path;
  o.data_checksum = s.data_checksum;
  return o;
}

}  // namespace gdcbf::neural
