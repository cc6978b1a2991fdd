// Crash safety of `gdcbf train`: the program is killed with SIGKILL at 20 moments (random ones, and ones
// chosen while a checkpoint is being written), resumed after each, and must end bit for bit where an
// uninterrupted run ends: the same checkpoint arrays and texts, the same metrics.csv, learning curve
// and config.json, no temporary left behind.
#include "gdcbf/neural/checkpoint.hpp"

#include <doctest/doctest.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace fs = std::filesystem;
using gdcbf::neural::read_checkpoint;

namespace {

// Starts `gdcbf ARGS...` with its output in `log`; returns the child's pid.
pid_t spawn_gdcbf(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> all{GDCBF_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const int status = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  REQUIRE_MESSAGE(status == 0, "cannot start " << argv[0]);
  return pid;
}

int wait_exit_code(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

int run_gdcbf(const std::vector<std::string>& args, const fs::path& log) { return wait_exit_code(spawn_gdcbf(args, log)); }

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> temporaries_in(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().filename().string().find(".tmp.") != std::string::npos) found.push_back(entry.path().filename().string());
  return found;
}

// The step of a run's last whole metrics row (0 before any).
double last_step(const fs::path& run) {
  std::ifstream in(run / "metrics.csv");
  std::string line, last;
  std::getline(in, line);  // the header
  while (std::getline(in, line))
    if (!in.eof()) last = line;
  return last.empty() ? 0.0 : std::stod(last.substr(0, last.find(',')));
}

std::vector<std::string> train_args(const fs::path& data, const fs::path& run, bool resume) {
  std::vector<std::string> a{"train", "--data", data.string(), "-o", run.string(), "--method", "gdcbf-smooth",
                             "--seed", "3", "--steps", "1500", "--hidden", "16,16", "--batch-size", "64",
                             "--checkpoint-every", "20", "--metrics-every", "10", "--threads", "1",
                             "--eval-every", "250", "--eval-episodes", "1"};
  if (resume) a.push_back("--resume");
  return a;
}

}  // namespace

TEST_CASE("gdcbf train killed with SIGKILL 20 times and resumed ends bit for bit as an uninterrupted run") {
  const fs::path work = fs::temp_directory_path() / ("gdcbf-crash-" + std::to_string(::getpid()));
  fs::remove_all(work);
  fs::create_directories(work);
  const fs::path data = work / "data.h5", log = work / "collect.log";
  REQUIRE(run_gdcbf({"collect", "DoubleIntegrator", "--episodes", "20", "--seed", "1", "-o", data.string()}, log) == 0);

  const fs::path reference = work / "reference";
  const auto started = std::chrono::steady_clock::now();
  REQUIRE(run_gdcbf(train_args(data, reference, false), work / "reference.log") == 0);
  const double uninterrupted = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  // Kill moments: two in three uniform over the first half of the time the run still needs (judged by
  // the last metrics row; so that runs make progress between kills and are still running when killed,
  // and kills also fall before the first checkpoint), every third the moment a checkpoint's temporary
  // file appears, so that the kill lands inside the write.
  const std::uint64_t seed = 2026;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> share(0.0, 0.5);
  const fs::path run = work / "killed";
  int killed_in_write = 0, kills = 0;
  for (int k = 0; k < 20; ++k) {
    INFO("seed " << seed << ", kill " << k << " of 20, uninterrupted run " << uninterrupted << " s");
    const bool resume = fs::exists(run / "checkpoint.h5");
    const fs::path log_k = work / ("kill" + std::to_string(k) + ".log");
    const pid_t pid = spawn_gdcbf(train_args(data, run, resume), log_k);
    const fs::path temporary = run / ("checkpoint.h5.tmp." + std::to_string(pid));
    if (k % 3 == 2) {
      const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(2 * uninterrupted + 10);
      struct stat st{};
      while (::stat(temporary.c_str(), &st) != 0 && std::chrono::steady_clock::now() < give_up) std::this_thread::yield();
    } else {
      std::this_thread::sleep_for(std::chrono::duration<double>(share(rng) * uninterrupted * (1.0 - last_step(run) / 1500.0)));
    }
    ::kill(pid, SIGKILL);
    const int code = wait_exit_code(pid);
    if (code == -SIGKILL) ++kills;
    else CHECK_MESSAGE(code == 0, "gdcbf train failed before the kill: " << slurp(log_k));
    if (fs::exists(temporary)) ++killed_in_write;
    if (fs::exists(run / "checkpoint.h5")) CHECK_NOTHROW(read_checkpoint((run / "checkpoint.h5").string()));
  }
  MESSAGE(kills << " of 20 kills landed before the run ended, " << killed_in_write << " inside a checkpoint write");
  CHECK(kills >= 15);  // not vacuous: the runs were killed, and resumed
  CHECK(killed_in_write >= 1);
  REQUIRE_MESSAGE(run_gdcbf(train_args(data, run, fs::exists(run / "checkpoint.h5")), work / "last.log") == 0, slurp(work / "last.log"));

  const auto a = read_checkpoint((reference / "checkpoint.h5").string()), b = read_checkpoint((run / "checkpoint.h5").string());
  CHECK(a.text == b.text);  // the configuration, the sampler's state, the checksum
  REQUIRE(a.arrays.size() == b.arrays.size());
  for (const auto& [name, values] : a.arrays) {
    INFO("array " << name);
    REQUIRE(b.arrays.count(name) == 1);
    const auto& other = b.arrays.at(name);
    REQUIRE(values.size() == other.size());
    // Bit for bit: compared as bytes, so that even NaN payloads and signed zeros must agree.
    CHECK(std::memcmp(values.data(), other.data(), sizeof(double) * std::size_t(values.size())) == 0);
  }
  CHECK(slurp(reference / "metrics.csv") == slurp(run / "metrics.csv"));
  CHECK(slurp(reference / "curve.csv") == slurp(run / "curve.csv"));  // the learning curve's rows, each once
  CHECK(slurp(reference / "config.json") == slurp(run / "config.json"));
  CHECK(temporaries_in(run).empty());
  fs::remove_all(work);
}
