#include "gdcbf/experiments/dsrl_generator.hpp"

#include "gdcbf/core/atomic_file.hpp"
#include "gdcbf/core/input_error.hpp"
#include "gdcbf/core/thread_count.hpp"
#include "gdcbf/envs/task_registry.hpp"
#include "gdcbf/experiments/episode_log.hpp"
#include "gdcbf/experiments/episode_streams.hpp"
#include "gdcbf/experiments/online_expert.hpp"
#include "gdcbf/experiments/trajectory_buffer.hpp"
#include "gdcbf/neural/checkpoint.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <zlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <unistd.h>

namespace gdcbf::experiments {

namespace fs = std::filesystem;

std::string archived_snapshots(const std::string& task) {
  return (fs::path(GDCBF_SOURCE_DIR) / "experiments" / "experts" / (task + ".h5.gz")).string();
}

namespace {

// A snapshots file, gzip-compressed (the repository's archive) or not.
neural::Checkpoint read_snapshots(const std::string& path) {
  if (!path.ends_with(".gz")) return neural::read_checkpoint(path);
  gzFile in = gzopen(path.c_str(), "rb");
  if (!in) throw InputError(path, "", "cannot open the snapshot archive");
  std::vector<char> image;
  char chunk[1 << 16];
  for (int got; (got = gzread(in, chunk, sizeof chunk)) > 0;) image.insert(image.end(), chunk, chunk + got);
  int status = 0;
  const char* message = gzerror(in, &status);
  const bool damaged = status != Z_OK && status != Z_STREAM_END;
  const std::string why = damaged ? message : "";
  gzclose(in);
  if (damaged || image.empty()) throw InputError(path, "", "the snapshot archive does not decompress: " + (why.empty() ? "empty" : why));
  // The image gets a name no file has: HDF5 opens an existing file of the name instead of the image.
  return neural::read_checkpoint_image(image, path + " (decompressed)");
}

}  // namespace

void write_snapshot_archive(const std::string& snapshots_path, const std::string& archive, int keep, std::size_t replay_episodes) {
  const neural::Checkpoint all = read_snapshots(snapshots_path);
  std::vector<int> present;
  for (int k = 0; all.arrays.count(fmt::format("snapshot/{}/epoch", k)); ++k) present.push_back(k);
  if (keep == 0) keep = int(present.size());
  if (present.size() < 2 || keep < 2)
    throw InputError(snapshots_path, "", fmt::format("{} snapshots, keeping {}: an archive needs at least the first and the last",
                                                     present.size(), keep));
  neural::Checkpoint kept;
  kept.text = all.text;
  kept.text.erase("checksum");
  for (const auto& [name, values] : all.arrays)
    if (!name.starts_with("snapshot/")) kept.arrays[name] = values;
  if (replay_episodes > 0) kept.arrays["replay_episodes"] = Eigen::VectorXd::Constant(1, double(replay_episodes));
  const std::size_t count = std::min(present.size(), std::size_t(keep));
  for (std::size_t j = 0; j < count; ++j) {
    // Evenly spread over the present ones, the last always kept; renumbered from 0 in epoch order.
    const int k = present[j * (present.size() - 1) / (count - 1)];
    for (const char* part : {"actor", "log_std", "epoch"})
      kept.arrays[fmt::format("snapshot/{}/{}", j, part)] = all.arrays.at(fmt::format("snapshot/{}/{}", k, part));
  }
  const std::string plain = archive + ".plain.tmp";
  neural::write_checkpoint(kept, plain);
  std::ifstream in(plain, std::ios::binary);
  const std::vector<char> image((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  fs::remove(plain);
  z_stream z{};
  // windowBits 15 + 16: a gzip wrapper, whose header zlib writes without a time stamp.
  if (deflateInit2(&z, 9, Z_DEFLATED, 15 + 16, 9, Z_DEFAULT_STRATEGY) != Z_OK) throw InputError(archive, "", "zlib refused to start");
  std::vector<char> packed(deflateBound(&z, uLong(image.size())) + 64);
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(image.data()));
  z.avail_in = uInt(image.size());
  z.next_out = reinterpret_cast<Bytef*>(packed.data());
  z.avail_out = uInt(packed.size());
  const int status = deflate(&z, Z_FINISH);
  packed.resize(z.total_out);
  deflateEnd(&z);
  if (status != Z_STREAM_END) throw InputError(archive, "", "zlib could not compress the snapshots");
  write_file_atomically(archive, [&](std::ostream& out) { out.write(packed.data(), std::streamsize(packed.size())); });
}

neural::Dataset replay_expert_snapshots(const DsrlReplayOptions& o) {
  check_thread_count(o.threads, "collect");
  const neural::Checkpoint snapshots = read_snapshots(o.snapshots);
  const auto task_of = snapshots.text.find("task");
  if (task_of == snapshots.text.end() || envs::task_name(task_of->second) != envs::task_name(o.task))
    throw InputError(o.snapshots, "", fmt::format("the snapshots are of task '{}', not '{}'",
                                                  task_of == snapshots.text.end() ? "?" : task_of->second, o.task));
  const envs::TaskRegistration& registration = envs::task_registration(envs::task_name(o.task));
  const auto array = [&](const std::string& name, Eigen::Index size) -> const Eigen::VectorXd& {
    const auto it = snapshots.arrays.find(name);
    if (it == snapshots.arrays.end() || (size >= 0 && it->second.size() != size))
      throw InputError(o.snapshots, name, "missing or of the wrong size: not an expert run's snapshots");
    return it->second;
  };
  // The run's own buffer and learner settings (a run may override the task's schedule); runs from
  // before they were recorded ran the task's registered ones.
  envs::ExpertSchedule facts = registration.facts.expert;
  if (snapshots.arrays.count("buffer") || snapshots.arrays.count("learner")) {
    const Eigen::VectorXd &buffer_settings = array("buffer", 3), &learner_settings = array("learner", 3);
    facts.capacity = int(buffer_settings(0)), facts.reward_min = buffer_settings(1), facts.cost_max = buffer_settings(2);
    facts.hidden = int(learner_settings(0)), facts.gamma = learner_settings(1), facts.target_kl = learner_settings(2);
  }
  const Eigen::VectorXd& schedule = array("schedule", 5);
  envs::ExpertSchedule run_schedule = facts;
  run_schedule.epochs = int(schedule(4));
  const Eigen::VectorXd& logged = array("logged_per_epoch", run_schedule.epochs);
  // The snapshots in epoch order: k at the start of epoch e_k; the one at the run's end is its result.
  std::vector<std::pair<int, int>> taken;  // (epoch, k)
  for (int k = 0;; ++k) {
    const auto it = snapshots.arrays.find(fmt::format("snapshot/{}/epoch", k));
    if (it == snapshots.arrays.end()) break;
    taken.emplace_back(int(it->second(0)), k);
  }
  if (taken.size() < 2 || taken.back().first != run_schedule.epochs)
    throw InputError(o.snapshots, "", "the snapshots are of an unfinished run (no snapshot at its last epoch)");

  // Each snapshot stands for the epochs nearer to it than to its neighbours (an epoch by its middle),
  // the run's final policy for the last of them: the episodes the run logged there are its share.
  const std::size_t n_snapshots = taken.size();
  std::vector<double> per_interval(n_snapshots, 0.0);
  for (std::size_t k = 0; k < n_snapshots; ++k) {
    const double from = k == 0 ? 0.0 : 0.5 * (taken[k - 1].first + taken[k].first);
    const double to = k + 1 == n_snapshots ? double(run_schedule.epochs) : 0.5 * (taken[k].first + taken[k + 1].first);
    for (int e = 0; e < run_schedule.epochs; ++e)
      if (e + 0.5 >= from && e + 0.5 < to) per_interval[k] += logged(e);
  }
  const double logged_total = logged.sum();
  const auto archived = snapshots.arrays.find("replay_episodes");
  const std::size_t wanted = o.episodes > 0                       ? o.episodes
                             : archived != snapshots.arrays.end() ? std::size_t(archived->second(0))
                                                                  : std::size_t(logged_total);
  const double used = double(wanted) / std::max(1.0, logged_total);
  std::vector<std::size_t> first_of(n_snapshots + 1, 0);  // first episode index of each snapshot's share
  double cumulative = 0;
  for (std::size_t k = 0; k < n_snapshots; ++k) {
    cumulative += per_interval[k];
    first_of[k + 1] = std::size_t(std::llround(used * cumulative));
  }
  const std::size_t total = first_of.back();
  if (total == 0) throw InputError(o.snapshots, "", "the run logged no episodes to replay");

  const std::unique_ptr<envs::Task> probe = envs::make_task(o.task);
  const int obs = probe->observation_size(), act = probe->action_size();
  std::vector<neural::TrpoLagrangian> policies;
  for (std::size_t k = 0; k < n_snapshots; ++k) {
    policies.emplace_back(obs, act, expert_learner_options(facts), 1, 0);
    policies.back().load_policy(snapshots, fmt::format("snapshot/{}/", taken[k].second));
  }

  const int threads = o.threads > 0 ? o.threads : omp_get_max_threads();
  const std::string scratch = o.scratch.empty() ? (fs::temp_directory_path() / fmt::format("gdcbf-replay-{}.bin", ::getpid())).string()
                                                : o.scratch;
  struct RemoveOnExit {
    std::string path;
    ~RemoveOnExit() { std::error_code e; fs::remove(path, e); }
  } remove_scratch{scratch};
  if (fs::exists(scratch)) fs::remove(scratch);
  EpisodeLog log(scratch, obs, act, 0);
  const ReturnWindow window{facts.reward_min, 9999, 0, facts.cost_max};
  TrajectoryBuffer buffer(std::size_t(facts.capacity), window, 1.5, o.seed);
  std::vector<std::unique_ptr<envs::Task>> tasks;
  for (int t = 0; t < threads; ++t) tasks.push_back(envs::make_task(o.task));
  const std::size_t chunk = std::size_t(8 * threads);
  std::vector<LoggedEpisode> episodes(chunk);
  for (std::size_t begin = 0; begin < total; begin += chunk) {
    const std::size_t count = std::min(chunk, total - begin);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (std::ptrdiff_t j = 0; j < std::ptrdiff_t(count); ++j) {
      const std::size_t index = begin + std::size_t(j);
      const std::size_t interval = std::size_t(std::upper_bound(first_of.begin(), first_of.end(), index) - first_of.begin()) - 1;
      const EpisodeStreams streams = episode_streams(o.seed, index);
      run_policy_episode(*tasks[std::size_t(omp_get_thread_num())], policies[interval], streams.task_seed, streams.policy_seed,
                         episodes[std::size_t(j)], nullptr);
    }
    for (std::size_t j = 0; j < count; ++j) {
      const double reward = episodes[j].reward_return(), cost = episodes[j].cost_return();
      if (window.admits(reward, cost)) buffer.offer({reward, cost, log.append(episodes[j])});
    }
    if (o.progress && !o.progress(begin + count, total)) return {};
  }
  log.sync();
  const double cap = registration.facts.cost_cap;
  std::vector<std::uint64_t> kept;
  for (const EpisodeReturns& e : buffer.episodes())
    if (!(e.cost > cap)) kept.push_back(e.id);
  neural::Dataset data = log.read(kept);
  data.source = "gdcbf collect " + o.task + " --generator dsrl";
  data.attributes = task_attributes(o.task, *probe);
  data.attributes.insert({{"generator", "dsrl"},
                          {"expert_run", snapshots.text.count("identity") ? snapshots.text.at("identity") : "?"},
                          {"replayed_episodes", std::to_string(total)},
                          {"seed", std::to_string(o.seed)},
                          {"episodes", std::to_string(kept.size())},
                          {"cost_cap", fmt::format("{}", cap)}});
  return data;
}

}  // namespace gdcbf::experiments
