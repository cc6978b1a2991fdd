// Readers and writers against the machine's own file speed, measured in the same run. The reference for
// reading is a plain read of the same file (128 KiB blocks, newlines counted: what `wc -l` does); for
// writing, one write of a buffer of the same size through the atomic writer (temporary file, rename).
//
// Models: a csma3_4-like MDP (1.46e6 states, one choice each, two successors of probability 0.5, 10 %
// of the states labelled unsafe; about 66 MB of PRISM rows) with its successors drawn uniformly at random
// (no locality: the worst case for the exact safe set) and renumbered breadth-first (the locality of an
// explorer's state order); the 1000 x 1000 gridworld for the solution writer (1e6 states, 4e6 choices).
#include "gdcbf/tabular/dataset_restriction.hpp"
#include "gdcbf/tabular/drn.hpp"
#include "gdcbf/tabular/exact_safe_set.hpp"
#include "gdcbf/core/atomic_file.hpp"
#include "gdcbf/tabular/generators.hpp"
#include "gdcbf/tabular/mdp_json.hpp"
#include "gdcbf/tabular/model_builder.hpp"
#include "gdcbf/tabular/prism_explicit.hpp"
#include "gdcbf/tabular/renumber.hpp"
#include "gdcbf/tabular/solution_json.hpp"
#include "gdcbf/tabular/state_labels.hpp"
#include "gdcbf/tabular/value_iteration.hpp"

#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <vector>

namespace {

using namespace gdcbf::tabular;
namespace fs = std::filesystem;

const fs::path& bench_dir() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / fmt::format("gdcbf-io-bench-{}", ::getpid());
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

Model csma_like(bool breadth_first) {
  constexpr Index states = 1'460'000;
  std::mt19937_64 rng(1);
  std::uniform_int_distribution<Index> any(0, states - 1);
  std::bernoulli_distribution unsafe(0.1);
  ModelBuilder b("csma-like");
  b.reserve(states, states, 2 * states);
  for (Index s = 0; s < states; ++s) {
    b.add_state({}, s == 0);
    b.add_choice("a0", 0.0, unsafe(rng) ? 1.0 : 0.0);
    const Index first = any(rng);
    Index second = any(rng);
    while (second == first) second = any(rng);
    b.add_successor(first, 0.5);
    b.add_successor(second, 0.5);
  }
  Model m = b.finish("csma-like");
  return breadth_first ? renumber_states(m, breadth_first_order(m)).model : m;
}

// Writes the model once as PRISM files (.tra, .lab with the unsafe label) and returns the .tra's path.
std::string prism_files(bool breadth_first) {
  const std::string path = (bench_dir() / (breadth_first ? "csma-bfs.tra" : "csma-random.tra")).string();
  if (!fs::exists(path)) {
    const Model m = csma_like(breadth_first);
    StateLabels labels;
    add_unsafe_label(m, labels, "unsafe");
    write_prism_explicit(m, labels, "", path);
  }
  return path;
}

std::size_t file_bytes(const std::string& path) {
  std::size_t bytes = fs::file_size(path);
  for (const char* extension : {".lab", ".sta", ".srew", ".trew"})
    if (const auto sibling = fs::path(path).replace_extension(extension); fs::exists(sibling)) bytes += fs::file_size(sibling);
  return bytes;
}

// Newlines counted 64 bytes at a time into byte counters, emptied before they can wrap: a loop the
// compiler vectorizes, as fast as `wc -l`'s own. std::count's 64-bit counter is not, and made the
// reference twice the time of `wc -l` on the Intel machine (26-34 ms against 13-16 ms for the .tra).
std::size_t count_newlines(const char* at, std::size_t bytes) {
  std::size_t total = 0;
  while (bytes >= 64) {
    const std::size_t rounds = std::min<std::size_t>(bytes / 64, 255);
    std::uint8_t lanes[64] = {};
    for (std::size_t r = 0; r < rounds; ++r, at += 64)
      for (int i = 0; i < 64; ++i) lanes[i] += at[i] == '\n';
    for (const std::uint8_t lane : lanes) total += lane;
    bytes -= rounds * 64;
  }
  return total + static_cast<std::size_t>(std::count(at, at + bytes, '\n'));
}

// `wc -l`: 128 KiB reads (inside the L2 cache), newlines counted.
std::size_t count_lines(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  std::vector<char> block(1 << 17);
  std::size_t lines = 0;
  for (ssize_t got; (got = ::read(fd, block.data(), block.size())) > 0;)
    lines += count_newlines(block.data(), static_cast<std::size_t>(got));
  ::close(fd);
  return lines;
}

void raw_read(benchmark::State& state, const std::string& path) {
  const std::string lab = fs::path(path).replace_extension(".lab").string();
  for (auto _ : state) benchmark::DoNotOptimize(count_lines(path) + (fs::exists(lab) ? count_lines(lab) : 0));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * file_bytes(path)));
}

void load_prism(benchmark::State& state, const std::string& path, bool with_exact_set) {
  for (auto _ : state) {
    LabelledModel loaded = read_prism_explicit(path);
    apply_unsafe_label(loaded.model, loaded.labels, "unsafe", path);
    if (with_exact_set) benchmark::DoNotOptimize(compute_exact_safe_set(loaded.model).num_safe_states);
    benchmark::DoNotOptimize(loaded.model.successor.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * file_bytes(path)));
}

void BM_raw_read_prism_random(benchmark::State& state) { raw_read(state, prism_files(false)); }
void BM_load_prism_random(benchmark::State& state) { load_prism(state, prism_files(false), false); }
void BM_load_prism_and_exact_set_random(benchmark::State& state) { load_prism(state, prism_files(false), true); }
void BM_raw_read_prism_bfs(benchmark::State& state) { raw_read(state, prism_files(true)); }
void BM_load_prism_bfs(benchmark::State& state) { load_prism(state, prism_files(true), false); }
void BM_load_prism_and_exact_set_bfs(benchmark::State& state) { load_prism(state, prism_files(true), true); }

void BM_exact_set_random(benchmark::State& state) {
  static const Model m = [] {
    LabelledModel loaded = read_prism_explicit(prism_files(false));
    apply_unsafe_label(loaded.model, loaded.labels, "unsafe", "");
    return loaded.model;
  }();
  for (auto _ : state) benchmark::DoNotOptimize(compute_exact_safe_set(m).num_safe_states);
}

// The other text formats of the same model: DRN and gdcbf-mdp/1 JSON.
std::string other_format(const char* extension) {
  const std::string path = (bench_dir() / fmt::format("csma-bfs{}", extension)).string();
  if (!fs::exists(path)) {
    const LabelledModel loaded = read_prism_explicit(prism_files(true));
    if (std::string_view(extension) == ".drn")
      gdcbf::write_file_atomically(path, [&](std::ostream& out) { write_drn(loaded.model, loaded.labels, out); });
    else
      write_mdp_json_file(loaded.model, path);
  }
  return path;
}

void BM_raw_read_drn(benchmark::State& state) { raw_read(state, other_format(".drn")); }
void BM_load_drn(benchmark::State& state) {
  const std::string path = other_format(".drn");
  for (auto _ : state) benchmark::DoNotOptimize(read_drn(path).model.successor.data());
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * fs::file_size(path)));
}
void BM_raw_read_mdp_json(benchmark::State& state) { raw_read(state, other_format(".json")); }
void BM_load_mdp_json(benchmark::State& state) {
  const std::string path = other_format(".json");
  for (auto _ : state) benchmark::DoNotOptimize(read_mdp_json(path).successor.data());
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * fs::file_size(path)));
}

// `--dataset` triples: one `state action successor` line for every transition of the random csma-like
// model, its states by their default names s<i> (read as indices), and the same for the model with
// other names, `(i)`, which go through the name map.
const Model& dataset_model(bool other_names) {
  static const Model plain = [] {
    LabelledModel loaded = read_prism_explicit(prism_files(false));
    return loaded.model;
  }();
  static const Model renamed = [] {
    Model m = plain;
    for (Index s = 0; s < m.num_states(); ++s) m.state_names.set(s, fmt::format("({})", s));
    return m;
  }();
  return other_names ? renamed : plain;
}
std::string dataset_file(bool other_names) {
  const std::string path = (bench_dir() / (other_names ? "triples-named.txt" : "triples.txt")).string();
  if (!fs::exists(path)) {
    const Model& m = dataset_model(other_names);
    gdcbf::write_file_atomically(path, [&](std::ostream& out) {
      for (Index s = 0; s < m.num_states(); ++s)
        for (Index c = m.first_choice(s); c < m.end_choice(s); ++c)
          for (Index t = m.first_transition(c); t < m.end_transition(c); ++t)
            out << m.state_names[s] << ' ' << m.action_name(c) << ' ' << m.state_names[m.successor[t]] << '\n';
    });
  }
  return path;
}
void load_dataset(benchmark::State& state, bool other_names) {
  const Model& m = dataset_model(other_names);
  const std::string path = dataset_file(other_names);
  for (auto _ : state) benchmark::DoNotOptimize(read_transition_samples(m, path).data());
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * fs::file_size(path)));
}
void BM_raw_read_dataset(benchmark::State& state) { raw_read(state, dataset_file(false)); }
void BM_load_dataset(benchmark::State& state) { load_dataset(state, false); }
void BM_load_dataset_named(benchmark::State& state) { load_dataset(state, true); }

// Writers: the gdcbf-solution/1 JSON of the 1e6-state grid and the PRISM rows of the csma-like model,
// against one atomic write of as many bytes.
const Model& grid_model() {
  static const Model m = generate("gen:grid:1000x1000:slip=0.1:hazards=0.05:seed=1");
  return m;
}
const Solution& grid_solution() {
  static const Solution s = [] {
    SolveOptions options;
    options.max_iter = 20;
    return solve(grid_model(), gdcbf::Smooth{0.99}, options);
  }();
  return s;
}

// As `gdcbf solve --exact-set --out` writes it.
void write_grid_solution(const std::string& path) {
  static const ExactSafeSet exact = compute_exact_safe_set(grid_model());
  const SolutionHeader header{"smooth", 0.99, Aggregation::max(), &exact, nullptr};
  gdcbf::write_file_atomically(path, [&](std::ostream& out) { write_solution_json(grid_model(), grid_solution(), header, out); });
}

void raw_write(benchmark::State& state, std::size_t bytes) {
  const std::string buffer(bytes, 'x');
  const std::string path = (bench_dir() / "raw.out").string();
  for (auto _ : state) gdcbf::write_file_atomically(path, [&](std::ostream& out) { out.write(buffer.data(), std::streamsize(buffer.size())); });
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes));
}

std::size_t solution_bytes() {
  static const std::size_t bytes = [] {
    const std::string path = (bench_dir() / "solution.json").string();
    write_grid_solution(path);
    return static_cast<std::size_t>(fs::file_size(path));
  }();
  return bytes;
}

void BM_raw_write_solution_size(benchmark::State& state) { raw_write(state, solution_bytes()); }
void BM_write_solution(benchmark::State& state) {
  const std::string path = (bench_dir() / "solution.json").string();
  for (auto _ : state) write_grid_solution(path);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * solution_bytes()));
}

// The writer's own speed, without the disk: the document formatted into a stream that only counts.
class CountingBuffer : public std::streambuf {
 public:
  std::size_t bytes = 0;

 protected:
  std::streamsize xsputn(const char*, std::streamsize n) override {
    bytes += static_cast<std::size_t>(n);
    return n;
  }
  int_type overflow(int_type c) override {
    ++bytes;
    return c;
  }
};

void BM_format_solution(benchmark::State& state) {
  static const ExactSafeSet exact = compute_exact_safe_set(grid_model());
  const SolutionHeader header{"smooth", 0.99, Aggregation::max(), &exact, nullptr};
  for (auto _ : state) {
    CountingBuffer counter;
    std::ostream out(&counter);
    write_solution_json(grid_model(), grid_solution(), header, out);
    benchmark::DoNotOptimize(counter.bytes);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * solution_bytes()));
}

void BM_raw_write_prism_size(benchmark::State& state) { raw_write(state, file_bytes(prism_files(true))); }
void BM_write_prism(benchmark::State& state) {
  static const LabelledModel loaded = read_prism_explicit(prism_files(true));
  const std::string path = (bench_dir() / "written.tra").string();
  for (auto _ : state) write_prism_explicit(loaded.model, loaded.labels, "", path);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * file_bytes(path)));
}

}  // namespace

BENCHMARK(BM_raw_read_prism_random)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_load_prism_random)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_load_prism_and_exact_set_random)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_exact_set_random)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_raw_read_prism_bfs)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_load_prism_bfs)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_load_prism_and_exact_set_bfs)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_raw_read_drn)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_load_drn)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_raw_read_mdp_json)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_load_mdp_json)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_raw_read_dataset)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_load_dataset)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_load_dataset_named)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_raw_write_solution_size)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_write_solution)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_format_solution)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_raw_write_prism_size)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_write_prism)->UseRealTime()->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::error_code ignored;
  fs::remove_all(bench_dir(), ignored);
  return 0;
}
