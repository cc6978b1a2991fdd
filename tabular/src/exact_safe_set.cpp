#include "gdcbf/tabular/exact_safe_set.hpp"

#include "huge_pages.hpp"

#include <algorithm>
#include <thread>
#include <utility>
#include <vector>

namespace gdcbf::tabular {
namespace {

// The predecessor relation in compressed rows: the choices that have state s as a successor are
// choice[begin[s] .. begin[s+1]), in model order. Built by counting (two passes over the transitions).
// Raw arrays rather than a Boost.Graph CSR, because the search below prefetches from them by address.
struct Predecessors {
  std::vector<Index> begin, choice;
};

// Both passes are scattered increments and writes, a miss each on large models; on two threads each
// takes one half of the choices, and the first half's entries of a row come before the second's, so
// every row holds the same choices in the same order as on one thread.
Predecessors predecessors(const Model& m) {
  const Index n = static_cast<Index>(m.num_states());
  const Index nc = static_cast<Index>(m.num_choices());
  const bool two_threads = m.num_transitions() >= (std::size_t(1) << 20) && std::thread::hardware_concurrency() >= 2;
  // The first choice of the second half: the one holding the middle transition.
  const Index split =
      two_threads ? static_cast<Index>(std::upper_bound(m.transition_begin.begin(), m.transition_begin.end() - 1,
                                                        static_cast<Index>(m.num_transitions() / 2)) -
                                       m.transition_begin.begin() - 1)
                  : nc;
  // Counts per state of each half, then in place the next free entry of each half in the row. On one
  // thread the second half is empty.
  std::vector<Index> first_half(n, 0), second_half(n, 0);
  Predecessors p;
  reserve_on_huge_pages(p.choice, m.num_transitions());
  p.choice.resize(m.num_transitions());
  p.begin.resize(n + 1);
  const auto count = [&](Index from, Index to, std::vector<Index>& into) {
    for (Index t = m.first_transition(from); t < m.first_transition(to); ++t) ++into[m.successor[t]];
  };
  const auto scatter = [&](Index from, Index to, std::vector<Index>& next) {
    for (Index c = from; c < to; ++c)
      for (Index t = m.first_transition(c); t < m.end_transition(c); ++t) p.choice[next[m.successor[t]]++] = c;
  };
  const auto halves = [&](auto&& first, auto&& second) {
    if (!two_threads) {
      first();
      second();
      return;
    }
    std::thread other(second);
    first();
    other.join();
  };
  halves([&] { count(0, split, first_half); }, [&] { count(split, nc, second_half); });
  p.begin[0] = 0;
  for (Index s = 0; s < n; ++s) {
    p.begin[s + 1] = p.begin[s] + first_half[s] + second_half[s];
    second_half[s] = p.begin[s] + first_half[s];
    first_half[s] = p.begin[s];
  }
  halves([&] { scatter(0, split, first_half); }, [&] { scatter(split, nc, second_half); });
  return p;
}

}  // namespace

ExactSafeSet compute_exact_safe_set(const Model& m) {
  const Index n = static_cast<Index>(m.num_states());
  const Index nc = static_cast<Index>(m.num_choices());
  constexpr std::uint32_t never = ExactSafeSet::never;
  // Everything the search touches for one choice, or one state, shares a cache line: on models whose
  // successors are scattered each touch is a miss, and the search is the misses (3 per edge instead
  // of 7 with one array per field: 2.4x on the benchmark's random model of 1.46e6 states).
  struct ChoiceRecord {
    Index owner;
    std::uint32_t steps;  // `never` while the choice is safe
  };
  struct StateRecord {
    Index safe_choices_left;
    std::uint32_t steps;
  };
  std::vector<ChoiceRecord> choice;
  std::vector<StateRecord> state;
  reserve_on_huge_pages(choice, nc);
  reserve_on_huge_pages(state, n);
  choice.resize(nc);
  state.resize(n);
  for (Index s = 0; s < n; ++s) {
    state[s] = {m.end_choice(s) - m.first_choice(s), never};
    for (Index c = m.first_choice(s); c < m.end_choice(s); ++c) choice[c] = {s, never};
  }
  // States whose every choice is doomed, with the round in which their last choice fell, in the order
  // they fell (breadth-first layers: rounds only grow along the queue). The round travels with the
  // state so that taking a state from the queue reads nothing scattered.
  struct Doomed {
    Index state;
    std::uint32_t steps;
  };
  std::vector<Doomed> dead;
  reserve_on_huge_pages(dead, n);
  const auto doom_choice = [&](Index c, std::uint32_t steps) {
    choice[c].steps = steps;
    StateRecord& owner = state[choice[c].owner];
    if (--owner.safe_choices_left == 0) {
      owner.steps = steps;
      dead.push_back({choice[c].owner, steps});
    }
  };
  for (Index c = 0; c < nc; ++c)
    if (m.h[c] > 0.0) doom_choice(c, 0);

  // Breadth-first over the predecessors of the doomed states. Each step depends on the one before
  // (the queued state's row, its choices, their owners), so the loop fetches each link of that chain
  // for a queue entry further ahead than the link after it (row bounds, row, choices, owners); the
  // order of the work, and every result, is unchanged.
  const Predecessors pred = predecessors(m);
  constexpr std::size_t ahead_row_bounds = 32, ahead_row = 24, ahead_choices = 16, ahead_owners = 8;
  for (std::size_t head = 0; head < dead.size(); ++head) {
    const std::size_t queued = dead.size();
    if (head + ahead_row_bounds < queued) __builtin_prefetch(&pred.begin[dead[head + ahead_row_bounds].state]);
    if (head + ahead_row < queued) __builtin_prefetch(&pred.choice[pred.begin[dead[head + ahead_row].state]]);
    if (head + ahead_choices < queued) {
      const Index s = dead[head + ahead_choices].state;
      for (Index e = pred.begin[s]; e < pred.begin[s + 1]; ++e) __builtin_prefetch(&choice[pred.choice[e]]);
    }
    if (head + ahead_owners < queued) {
      const Index s = dead[head + ahead_owners].state;
      for (Index e = pred.begin[s]; e < pred.begin[s + 1]; ++e) __builtin_prefetch(&state[choice[pred.choice[e]].owner]);
    }
    const auto [s, steps] = dead[head];
    for (Index e = pred.begin[s]; e < pred.begin[s + 1]; ++e) {
      const Index c = pred.choice[e];
      if (choice[c].steps == never) doom_choice(c, steps + 1);
    }
  }

  ExactSafeSet r;
  reserve_on_huge_pages(r.safe_choice, nc);
  reserve_on_huge_pages(r.choice_steps, nc);
  r.safe_choice.resize(nc);
  r.choice_steps.resize(nc);
  r.safe_state.resize(n);
  r.state_steps.resize(n);
  for (Index c = 0; c < nc; ++c) {
    r.choice_steps[c] = choice[c].steps;
    r.safe_choice[c] = choice[c].steps == never;
    r.num_safe_choices += r.safe_choice[c];
  }
  for (Index s = 0; s < n; ++s) {
    r.state_steps[s] = state[s].steps;
    r.safe_state[s] = state[s].steps == never;
    r.num_safe_states += r.safe_state[s];
  }
  return r;
}

}  // namespace gdcbf::tabular
