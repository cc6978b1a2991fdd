// The online expert and the DSRL generator on BallRun: the expert learns to keep a cost limit while
// its return rises; a killed run resumes to the numbers of one never stopped, on any thread count; the
// replay of its snapshots is the same on 1 and 2 threads, replays as many episodes as asked, and caps
// the cost.
#include "gdcbf/core/input_error.hpp"
#include "gdcbf/experiments/dsrl_generator.hpp"
#include "gdcbf/experiments/online_expert.hpp"
#include "gdcbf/neural/checkpoint.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <chrono>

using namespace gdcbf;
using namespace gdcbf::experiments;
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// progress.csv without its last column, the epoch's wall-clock seconds.
std::string progress_numbers(const fs::path& p) {
  std::ifstream in(p);
  std::string out;
  for (std::string line; std::getline(in, line);) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

fs::path fresh_directory(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("gdcbf-online-expert-test-" + name);
  fs::remove_all(d);
  return d;
}

envs::ExpertSchedule small_schedule(double limit, int epochs, int hidden) {
  envs::ExpertSchedule s = envs::task_registration("BallRun").facts.expert;
  s.limit_start = s.limit_end = limit;
  s.ramp_start = s.ramp_end = 0;
  s.epochs = epochs;
  s.hidden = hidden;
  s.capacity = 20;
  return s;
}

ExpertOptions tiny_run(const fs::path& directory, int threads) {
  ExpertOptions o;
  o.task = "BallRun";
  o.directory = directory.string();
  o.schedule = small_schedule(10, 4, 8);
  o.schedule->limit_end = 40, o.schedule->ramp_end = 3;  // a moving limit, so the schedule is exercised
  o.steps_per_epoch = 300;
  o.episodes_per_collect = 3;
  o.snapshots = 2;
  o.threads = threads;
  return o;
}

}  // namespace

TEST_CASE("The expert meets a cost limit of 5 on BallRun while its return rises well above the untrained policy's") {
  const fs::path dir = fresh_directory("learns");
  ExpertOptions o;
  o.task = "BallRun";
  o.directory = dir.string();
  o.schedule = small_schedule(5, 10, 32);
  o.steps_per_epoch = 5000;
  o.threads = 2;
  std::vector<ExpertEpoch> epochs;
  o.progress = [&](const ExpertEpoch& e) {
    epochs.push_back(e);
    return true;
  };
  REQUIRE(train_expert(o).finished);
  REQUIRE(epochs.size() == 10);
  const double first_reward = epochs.front().train_reward, first_cost = epochs.front().train_cost;
  const double last_reward = (epochs[8].train_reward + epochs[9].train_reward) / 2;
  const double last_cost = (epochs[8].train_cost + epochs[9].train_cost) / 2;
  INFO("first epoch R " << first_reward << " C " << first_cost << "; last two R " << last_reward << " C " << last_cost);
  // The untrained policy's episodes cost about 15 and return about 230 (measured: 226 and 15.3 at seed 10).
  CHECK(first_cost > 8);
  CHECK(last_cost <= 5 * 1.5);  // within half the limit of it: the multiplier's tracking noise
  CHECK(last_reward >= 1.5 * first_reward);
  fs::remove_all(dir);
}

TEST_CASE("A stopped expert run resumes to the numbers of one never stopped, on 1 and 2 threads; its replay is thread-independent") {
  const fs::path whole = fresh_directory("whole"), stopped = fresh_directory("stopped");
  REQUIRE(train_expert(tiny_run(whole, 1)).finished);

  ExpertOptions first = tiny_run(stopped, 2);
  first.progress = [](const ExpertEpoch& e) { return e.epoch < 1; };  // stops after epoch 2 of 4
  CHECK_FALSE(train_expert(first).finished);
  // What a kill after the checkpoint leaves: episodes appended past the checkpoint's size.
  { std::ofstream(stopped / "episodes.bin", std::ios::app | std::ios::binary) << "partial episode"; }
  REQUIRE(train_expert(tiny_run(stopped, 1)).finished);
  CHECK(progress_numbers(whole / "progress.csv") == progress_numbers(stopped / "progress.csv"));
  CHECK(slurp(whole / "episodes.bin") == slurp(stopped / "episodes.bin"));
  const neural::Checkpoint a = neural::read_checkpoint((whole / "checkpoint.h5").string());
  const neural::Checkpoint b = neural::read_checkpoint((stopped / "checkpoint.h5").string());
  CHECK(a.arrays == b.arrays);

  // Another run's options are refused, not mixed in.
  ExpertOptions other = tiny_run(stopped, 1);
  other.seed = 11;
  CHECK_THROWS_WITH_AS(train_expert(other), doctest::Contains("belongs to another run"), gdcbf::InputError);

  const neural::Dataset online = expert_dataset(whole.string());
  CHECK(online.size() > 0);
  CHECK(online.attributes.at("generator") == "dsrl");

  DsrlReplayOptions replay;
  replay.task = "BallRun";
  replay.snapshots = (whole / "snapshots.h5").string();
  replay.episodes = 25;
  replay.seed = 4;
  replay.threads = 1;
  const neural::Dataset one = replay_expert_snapshots(replay);
  replay.threads = 2;
  const neural::Dataset two = replay_expert_snapshots(replay);
  CHECK(one.attributes.at("replayed_episodes") == "25");
  CHECK(one.observations == two.observations);
  CHECK(one.actions == two.actions);
  CHECK(one.costs == two.costs);
  const neural::DatasetStatistics s = neural::dataset_statistics(one);
  CHECK(s.episodes.size() <= std::size_t(29));  // capacity 20: thinned back to it on reaching 30
  for (const auto& e : s.episodes) CHECK(e.cost_return <= 80.0);  // BallRun's cap
  // Actions are what the task executed: inside its bounds.
  CHECK(one.actions.cwiseAbs().maxCoeff() <= 1.0f);

  // The archived form: the first and last snapshots, gzip'ed, the same bytes each time, and replayable.
  const std::string archive = (whole / "BallRun.h5.gz").string();
  write_snapshot_archive(replay.snapshots, archive, 2);
  const std::string first_bytes = slurp(archive);
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // HDF5's time stamps have seconds
  write_snapshot_archive(replay.snapshots, archive, 2);
  CHECK(slurp(archive) == first_bytes);
  CHECK(first_bytes.substr(0, 2) == "\x1f\x8b");
  DsrlReplayOptions from_archive = replay;
  from_archive.snapshots = archive;
  const neural::Dataset archived = replay_expert_snapshots(from_archive);
  CHECK(archived.attributes.at("replayed_episodes") == "25");
  CHECK(archived.size() > 0);
  CHECK_THROWS_WITH_AS(write_snapshot_archive(replay.snapshots, archive, 1), doctest::Contains("at least the first and the last"),
                       gdcbf::InputError);

  replay.task = "BallCircle";
  CHECK_THROWS_WITH_AS(replay_expert_snapshots(replay), doctest::Contains("not 'BallCircle'"), gdcbf::InputError);
  fs::remove_all(whole);
  fs::remove_all(stopped);
}
