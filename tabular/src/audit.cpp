#include "gdcbf/tabular/audit.hpp"

#include "gdcbf/core/thread_count.hpp"
#include "gdcbf/tabular/generators.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <array>
#include <atomic>
#include <chrono>
#include <random>
#include <stdexcept>
#include <tuple>

namespace gdcbf::tabular {
namespace {

constexpr std::array<const char*, 4> audit_families{"random", "grid", "corridor", "chute"};

struct Outcome {
  bool done = false;
  std::size_t states = 0, transitions = 0;
  std::vector<Verdict> verdict;        // per (psi, statement)
  std::vector<std::int8_t> condition;  // -1 none, 0 unmet, 1 met
  std::vector<double> ratio;
  std::vector<std::string> condition_text;
};

bool smaller(const Outcome& a, std::size_t ia, const Outcome& b, std::size_t ib) {
  return std::tie(a.states, a.transitions, ia) < std::tie(b.states, b.transitions, ib);
}

}  // namespace

VerifyOptions AuditOptions::audit_verify_options() {
  VerifyOptions o;
  o.random_pairs = 24;
  o.random_starts = 3;
  o.candidates = 24;
  o.trajectories = 6;
  return o;
}

AuditCase make_audit_case(std::uint64_t seed, std::size_t index) {
  std::seed_seq seq{std::uint32_t(seed), std::uint32_t(seed >> 32), std::uint32_t(index), std::uint32_t(index >> 32)};
  std::mt19937_64 rng(seq);
  const auto pick = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  constexpr std::array<double, 3> gammas{0.6, 0.9, 0.99};
  constexpr std::array<double, 3> cost_scales{1.0, 4.0, 25.0};
  const double gamma = gammas[pick(3)], cost_scale = cost_scales[pick(3)];
  const std::uint64_t model_seed = rng();
  AuditCase c;
  c.index = index;
  c.family = audit_families[index % audit_families.size()];
  const std::size_t round = index / audit_families.size();
  std::string spec;
  if (c.family == std::string("random")) {
    // Mostly tiny models, so that the smallest counterexamples are small.
    const std::size_t states = 1 + pick(4) * pick(7);
    // Every other one with rare successors, where expectiles and maxima part.
    spec = fmt::format("gen:random:{}:actions={}:branching={}:unsafe={}:skew={}:seed={}", states, 1 + pick(3),
                       1 + pick(std::min<std::size_t>(3, states)), std::array{0.1, 0.25, 0.5}[pick(3)], round % 2 == 0 ? 0 : 6,
                       model_seed % 1000000);
  } else if (c.family == std::string("grid")) {
    spec = fmt::format("gen:grid:{}x{}:slip={}:hazards={}:walls={}:seed={}", 2 + pick(5), 2 + pick(5),
                       std::array{0.0, 0.1, 0.3}[pick(3)], std::array{0.1, 0.25}[pick(2)], std::array{0.0, 0.1}[pick(2)],
                       model_seed % 1000000);
  } else if (c.family == std::string("corridor")) {
    spec = fmt::format("gen:corridor:{}:slip={}", 2 + round % 199, std::array{0.0, 0.2}[pick(2)]);
  } else {
    spec = fmt::format("gen:chute:{}", 2 + round % 149);
  }
  spec += fmt::format(":gamma={}", gamma);
  c.spec = fmt::format("{} --cost-scale {}", spec, cost_scale);
  c.model = with_cost_scale(generate(spec), cost_scale);
  c.model.name = fmt::format("audit case {} ({})", index, c.spec);
  return c;
}

const AuditCell& AuditResult::cell(std::string_view id, std::string_view psi) const {
  for (const auto& c : cells)
    if (c.id == id && c.psi == psi) return c;
  throw std::out_of_range(fmt::format("no audit cell {} / {}", id, psi));
}

AuditResult run_audit(const AuditOptions& options) {
  check_thread_count(options.threads, "audit");
  if (options.cases < 1) throw std::invalid_argument(fmt::format("audit: cases is {}; it must be at least 1", options.cases));
  const auto start = std::chrono::steady_clock::now();
  const auto& all = statements();
  const std::size_t per_psi = all.size(), cells = per_psi * builtin_psi_kinds.size();
  std::vector<Outcome> outcomes(options.cases);
  std::atomic<std::size_t> done{0};
  std::atomic<bool> stop{false};
  const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
  const auto n = static_cast<std::ptrdiff_t>(options.cases);
#pragma omp parallel for schedule(dynamic, 2) num_threads(threads)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    if (stop.load(std::memory_order_relaxed)) continue;
    const AuditCase c = make_audit_case(options.seed, std::size_t(i));
    Outcome& o = outcomes[std::size_t(i)];
    o.states = c.model.num_states();
    o.transitions = c.model.num_transitions();
    o.verdict.reserve(cells);
    for (const PsiKind kind : builtin_psi_kinds) {
      for (Check& check : verify_psi(c.model, make_builtin_psi(kind, c.model.gamma), options.verify)) {
        o.verdict.push_back(check.verdict);
        o.condition.push_back(check.condition ? std::int8_t(*check.condition) : std::int8_t(-1));
        o.ratio.push_back(check.condition_ratio);
        o.condition_text.push_back(std::move(check.condition_text));
      }
    }
    o.done = true;
    const std::size_t finished = ++done;
    if (options.progress && omp_get_thread_num() == 0 && !options.progress(finished, options.cases)) stop = true;
  }

  AuditResult result;
  result.cases = options.cases;
  result.interrupted = stop.load();
  result.cells.resize(cells);
  std::vector<std::size_t> smallest(cells, options.cases);
  std::array<std::size_t, audit_families.size()> family_counts{};
  for (std::size_t i = 0; i < options.cases; ++i) {
    const Outcome& o = outcomes[i];
    if (!o.done) continue;
    ++result.completed;
    ++family_counts[i % audit_families.size()];
    for (std::size_t k = 0; k < cells; ++k) {
      AuditCell& cell = result.cells[k];
      const Verdict v = o.verdict[k];
      cell.holds += v == Verdict::holds;
      cell.fails += v == Verdict::fails;
      cell.not_applicable += v == Verdict::not_applicable;
      cell.undecided += v == Verdict::undecided;
      if (v == Verdict::fails && (smallest[k] == options.cases || smaller(o, i, outcomes[smallest[k]], smallest[k])))
        smallest[k] = i;
      if (o.condition[k] < 0 || v == Verdict::not_applicable || v == Verdict::undecided) continue;
      if (!cell.condition) cell.condition.emplace().example = o.condition_text[k];
      ConditionTally& t = *cell.condition;
      const bool met = o.condition[k] == 1, holds = v == Verdict::holds;
      (met ? (holds ? t.met_holds : t.met_fails) : (holds ? t.unmet_holds : t.unmet_fails))++;
      if (std::isfinite(o.ratio[k])) {
        if (holds) t.smallest_holding_ratio = std::min(t.smallest_holding_ratio, o.ratio[k]);
        else t.largest_failing_ratio = std::max(t.largest_failing_ratio, o.ratio[k]);
      }
    }
  }
  for (std::size_t f = 0; f < audit_families.size(); ++f) result.families.emplace_back(audit_families[f], family_counts[f]);
  for (std::size_t k = 0; k < cells; ++k) {
    AuditCell& cell = result.cells[k];
    cell.id = std::string(all[k % per_psi].id);
    cell.psi = std::string(to_string(builtin_psi_kinds[k / per_psi]));
    if (smallest[k] == options.cases) continue;
    AuditCase c = make_audit_case(options.seed, smallest[k]);
    auto checks = verify_psi(c.model, make_builtin_psi(builtin_psi_kinds[k / per_psi], c.model.gamma), options.verify);
    cell.smallest_check = std::move(checks[k % per_psi]);
    cell.smallest = std::move(c);
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace gdcbf::tabular
