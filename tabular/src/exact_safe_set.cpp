#include "gdcbf/tabular/exact_safe_set.hpp"

#include "huge_pages.hpp"
#include "two_threads.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

namespace gdcbf::tabular {
namespace {

// What the search touches for a state and for its choices lies side by side, in 8-byte slots: state
// s takes two slots from 2s + first_choice(s) (its count of safe choices and its steps, then the
// bounds of its predecessor row), its k-th choice the slot k + 2 after them (its distance back to
// the state's first slot, and its steps), so choice c of state s is at c + 2s + 2. On models whose
// successors are scattered every touch is a miss, and the search is the misses: a doomed state then
// costs one for its predecessor row and about one for each predecessor (its owner's slots are nearly
// always in the same cache line), where separate arrays for choices, states and row bounds cost one
// more for the row's bounds and one more for each predecessor's owner.
struct Slot {
  // A state's first slot: its choices still safe, its steps. Its second: its row's begin and end.
  // A choice's slot: its distance back to its state's first slot, its steps.
  Index a, b;
};

template <class Position>
Position state_slot(const Model& m, Index s) {
  return Position(m.first_choice(s)) + 2 * Position(s);
}
template <class Position>
Position choice_slot(Index c, Index s) {
  return Position(c) + 2 * Position(s) + 2;
}

// Models of 2^20 transitions and more are searched on two threads where there are two cores.
bool on_two_threads(const Model& m) { return detail::worth_two_threads(m.num_transitions()); }

// The predecessor rows: the slots of the choices that have state s as a successor, in model order,
// entry[row_begin .. row_end), the bounds handed to `each_state(s, row_begin, row_end)` in state order
// before any row is filled. Built by counting (two passes over the transitions). Both passes are
// scattered increments and writes, a miss each on large models; on two threads each takes one half of
// the states, and the first half's entries of a row come before the second's, so every row holds the
// same entries in the same order as on one thread.
template <class Position, class EachState>
std::vector<Position> predecessor_rows(const Model& m, EachState&& each_state) {
  const Index n = static_cast<Index>(m.num_states());
  const bool two_threads = on_two_threads(m);
  // The first state of the second half: the one whose choices hold the middle transition.
  Index split = n;
  if (two_threads) {
    const auto& tb = m.transition_begin;
    const auto& cb = m.choice_begin;
    const Index middle_choice = static_cast<Index>(
        std::upper_bound(tb.begin(), tb.end() - 1, static_cast<Index>(m.num_transitions() / 2)) - tb.begin() - 1);
    split = static_cast<Index>(std::upper_bound(cb.begin(), cb.end() - 1, middle_choice) - cb.begin() - 1);
  }
  // Counts per state of each half, then in place the next free entry of each half in the row. On one
  // thread the second half is empty.
  std::vector<Index> first_half(n, 0), second_half(n, 0);
  std::vector<Position> entry;
  reserve_on_huge_pages(entry, m.num_transitions());
  entry.resize(m.num_transitions());
  const auto count = [&](Index from, Index to, std::vector<Index>& into) {
    for (Index t = m.first_transition(m.first_choice(from)); t < m.first_transition(m.first_choice(to)); ++t) ++into[m.successor[t]];
  };
  const auto scatter = [&](Index from, Index to, std::vector<Index>& next) {
    for (Index s = from; s < to; ++s)
      for (Index c = m.first_choice(s); c < m.end_choice(s); ++c)
        for (Index t = m.first_transition(c); t < m.end_transition(c); ++t)
          entry[next[m.successor[t]]++] = choice_slot<Position>(c, s);
  };
  detail::run_both(two_threads, [&] { count(0, split, first_half); }, [&] { count(split, n, second_half); });
  Index begin = 0;
  for (Index s = 0; s < n; ++s) {
    const Index end = begin + first_half[s] + second_half[s];
    each_state(s, begin, end);
    second_half[s] = begin + first_half[s];
    first_half[s] = begin;
    begin = end;
  }
  detail::run_both(two_threads, [&] { scatter(0, split, first_half); }, [&] { scatter(split, n, second_half); });
  return entry;
}

// Forward sweeps, round by round: a live choice falls in round r when a successor fell in an earlier
// round, a state when its last live choice falls. A sweep reads the live states' successors in order
// and the fallen states as bits (n / 8 bytes: 183 kB on csma3_4, in cache), where following
// predecessors back costs a miss at every step. A shallow model falls in a few rounds (the random
// csma-like one in 8), and there sweeps win; on a deep one each round would cost a sweep, so they stop
// once a round leaves few states to follow back for the scan they cost, and the predecessor search
// takes over from that round's states.
struct Sweeps {
  std::vector<std::uint32_t> choice_steps, state_steps;  // ExactSafeSet::never while live
  std::uint32_t round = 0;
  bool fixed_point = false;  // no state fell in the last round: the live ones are the safe set
};

// max_sweeps caps the rounds after round 0 (h > 0); switch_by_cost lets the cost rule stop earlier.
Sweeps sweep(const Model& m, std::uint32_t max_sweeps, bool switch_by_cost) {
  const Index n = static_cast<Index>(m.num_states());
  constexpr std::uint32_t never = ExactSafeSet::never;
  const bool two_threads = on_two_threads(m);
  Sweeps w;
  reserve_on_huge_pages(w.choice_steps, m.num_choices());
  w.choice_steps.assign(m.num_choices(), never);
  w.state_steps.assign(n, never);
  // The live states, and the states that fell in the last round (not yet followed back), in buffers
  // made once and never cleared: every round writes each of its states to one of them.
  const auto buffer = [&] { return std::make_unique_for_overwrite<Index[]>(std::max<std::size_t>(n, 1)); };
  std::unique_ptr<Index[]> live = buffer(), still_live = buffer(), last_round = buffer();
  std::size_t num_live = n, num_last = 0;  // round 0's live states are all states, not listed
  std::size_t live_transitions = 0;
  // One round over the live states: a live choice for which `falls` holds falls in `round`, a state
  // with no live choice left falls with it; the rest stay live, their transitions counted.
  //
  // States [from, to) of the live ones (the i-th is state_at(i)): the live ones stay at
  // still_live[from ..], the fallen ones go to last_round[from ..]; their counts and the transitions
  // still live are returned.
  struct Outcome {
    std::size_t kept = 0, fell = 0, live_transitions = 0;
  };
  const auto sweep_part = [&](std::uint32_t round, auto&& falls, auto&& state_at, std::size_t from, std::size_t to) {
    Outcome o;
    for (std::size_t i = from; i < to; ++i) {
      const Index s = state_at(i);
      bool alive = false;
      for (Index c = m.first_choice(s); c < m.end_choice(s); ++c) {
        const bool was_live = w.choice_steps[c] == never;
        const bool fell_now = was_live & falls(c);
        w.choice_steps[c] = fell_now ? round : w.choice_steps[c];
        const bool stays = was_live & !fell_now;
        alive |= stays;
        o.live_transitions += stays ? m.end_transition(c) - m.first_transition(c) : 0;
      }
      still_live[from + o.kept] = s;
      last_round[from + o.fell] = s;
      o.kept += alive;
      o.fell += !alive;
      w.state_steps[s] = alive ? never : round;
    }
    return o;
  };
  // On two threads each takes half the live states of a round, and the second's are moved after the
  // first's: the states, in the same order, that one thread leaves. A round waits on its loads (the
  // fallen bits, the choices' steps), not on memory bandwidth: the csma-like model's sweeps went from
  // 57.5 to 43.5 ms on the Intel machine (an earlier try measured two threads slower, 52-84 ms against
  // 43, on the AMD one).
  const auto sweep_round = [&](std::uint32_t round, auto&& falls, auto&& state_at) {
    const std::size_t middle = two_threads ? num_live / 2 : num_live;
    Outcome first, second;
    detail::run_both(two_threads, [&] { first = sweep_part(round, falls, state_at, 0, middle); },
             [&] { second = sweep_part(round, falls, state_at, middle, num_live); });
    // The second part's states after the first's, as one pass leaves them.
    std::copy_n(still_live.get() + middle, second.kept, still_live.get() + first.kept);
    std::copy_n(last_round.get() + middle, second.fell, last_round.get() + first.fell);
    live.swap(still_live);
    num_live = first.kept + second.kept;
    num_last = first.fell + second.fell;
    live_transitions = first.live_transitions + second.live_transitions;
  };
  // Round 0 is a sweep too: every state is live, and a choice falls where h > 0.
  sweep_round(0, [&](Index c) { return m.h[c] > 0.0; }, [](std::size_t i) { return static_cast<Index>(i); });
  std::vector<std::uint64_t> fallen((std::size_t(n) + 63) / 64, 0);
  const auto has_fallen = [&](Index s) { return (fallen[s / 64] >> (s % 64)) & 1u; };
  // Following a fallen state back costs about a miss per predecessor after the rows are built (two
  // scattered passes over the transitions); a sweep costs a cache hit per live transition.
  constexpr std::size_t live_transitions_per_fallen_state = 64;
  for (;; ++w.round) {
    if (num_last == 0) {
      w.fixed_point = true;
      return w;
    }
    if (w.round >= max_sweeps ||
        (switch_by_cost && num_last * live_transitions_per_fallen_state < live_transitions))
      return w;
    for (std::size_t i = 0; i < num_last; ++i) fallen[last_round[i] / 64] |= std::uint64_t(1) << (last_round[i] % 64);
    sweep_round(
        w.round + 1,
        [&](Index c) {
          bool any = false;
          for (Index t = m.first_transition(c); t < m.end_transition(c); ++t) any |= has_fallen(m.successor[t]);
          return any;
        },
        [&](std::size_t i) { return live[i]; });
  }
}

// The result from every choice's and state's steps: safe where they are `never`.
ExactSafeSet with_verdicts(std::vector<std::uint32_t>&& choice_steps, std::vector<std::uint32_t>&& state_steps) {
  ExactSafeSet r;
  r.choice_steps = std::move(choice_steps);
  r.state_steps = std::move(state_steps);
  reserve_on_huge_pages(r.safe_choice, r.choice_steps.size());
  r.safe_choice.resize(r.choice_steps.size());
  r.safe_state.resize(r.state_steps.size());
  // The counts in locals: a byte stored through the flags' pointer may alias a count kept in `r`, which
  // would then be reloaded and stored at every element (7 ms -> 3 ms on the csma-like model).
  const auto verdicts = [](const std::vector<std::uint32_t>& steps, std::vector<std::uint8_t>& safe) {
    std::size_t count = 0;
    std::uint8_t* const flags = safe.data();
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const bool is_safe = steps[i] == ExactSafeSet::never;
      flags[i] = is_safe;
      count += is_safe;
    }
    return count;
  };
  r.num_safe_choices = verdicts(r.choice_steps, r.safe_choice);
  r.num_safe_states = verdicts(r.state_steps, r.safe_state);
  return r;
}

// The predecessor search, from where the sweeps stopped: their steps so far, and the states of their
// last round to follow back.
template <class Position>
ExactSafeSet search(const Model& m, const Sweeps& w) {
  const Index n = static_cast<Index>(m.num_states());
  const Index nc = static_cast<Index>(m.num_choices());
  constexpr std::uint32_t never = ExactSafeSet::never;
  std::vector<Slot> slot;
  reserve_on_huge_pages(slot, 2 * std::size_t(n) + nc);
  slot.resize(2 * std::size_t(n) + nc);
  // States whose every choice is doomed, in the order they fell (breadth-first layers: rounds only grow
  // along the queue), each with its predecessor row and the round in which its last choice fell: taking
  // a state from the queue reads nothing scattered.
  struct Doomed {
    Index row_begin, row_end;
    std::uint32_t steps;
  };
  std::vector<Doomed> dead;
  reserve_on_huge_pages(dead, n);
  const auto doom_choice = [&](Position choice, std::uint32_t steps) {
    slot[choice].b = steps;
    const Position state = choice - slot[choice].a;
    if (--slot[state].a == 0) {
      slot[state].b = steps;
      dead.push_back({slot[state + 1].a, slot[state + 1].b, steps});
    }
  };
  // Each state's slots are filled from the sweeps as its row's bounds are known: one pass over the
  // slots in order, queueing the states of the sweeps' last round (earlier ones are followed back).
  const std::vector<Position> entry = predecessor_rows<Position>(m, [&](Index s, Index row_begin, Index row_end) {
    const Position first = state_slot<Position>(m, s);
    Index live = 0;
    for (Index c = m.first_choice(s); c < m.end_choice(s); ++c) {
      slot[choice_slot<Position>(c, s)] = {c - m.first_choice(s) + 2, w.choice_steps[c]};
      live += w.choice_steps[c] == never;
    }
    slot[first] = {live, w.state_steps[s]};
    slot[first + 1] = {row_begin, row_end};
    if (w.state_steps[s] == w.round) dead.push_back({row_begin, row_end, w.round});
  });

  // Breadth-first over the predecessors of the doomed states. Each step depends on the one before
  // (the queued state's row, then its entries' slots), so the loop fetches the row for a queue entry
  // further ahead than the slots; the order of the work, and every result, is unchanged.
  constexpr std::size_t ahead_row = 24, ahead_slots = 12;
  for (std::size_t head = 0; head < dead.size(); ++head) {
    const std::size_t queued = dead.size();
    if (head + ahead_row < queued) __builtin_prefetch(&entry[dead[head + ahead_row].row_begin]);
    if (head + ahead_slots < queued) {
      const Doomed& later = dead[head + ahead_slots];
      for (Index e = later.row_begin; e < later.row_end; ++e) __builtin_prefetch(&slot[entry[e]]);
    }
    const auto [row_begin, row_end, steps] = dead[head];
    for (Index e = row_begin; e < row_end; ++e)
      if (slot[entry[e]].b == never) doom_choice(entry[e], steps + 1);
  }

  std::vector<std::uint32_t> choice_steps, state_steps(n);
  reserve_on_huge_pages(choice_steps, nc);
  choice_steps.resize(nc);
  for (Index s = 0; s < n; ++s) {
    state_steps[s] = slot[state_slot<Position>(m, s)].b;
    for (Index c = m.first_choice(s); c < m.end_choice(s); ++c) choice_steps[c] = slot[choice_slot<Position>(c, s)].b;
  }
  return with_verdicts(std::move(choice_steps), std::move(state_steps));
}

ExactSafeSet search_after_sweeps(const Model& m, std::uint32_t max_sweeps, bool switch_by_cost, bool wide) {
  Sweeps w = sweep(m, max_sweeps, switch_by_cost);
  if (w.fixed_point) return with_verdicts(std::move(w.choice_steps), std::move(w.state_steps));
  // 4-byte slot numbers while they fit (every model up to about 1.4e9 states), 8-byte beyond.
  const std::size_t slots = 2 * m.num_states() + m.num_choices();
  return !wide && slots <= std::numeric_limits<std::uint32_t>::max() ? search<std::uint32_t>(m, w) : search<std::uint64_t>(m, w);
}

constexpr std::uint32_t unlimited = std::numeric_limits<std::uint32_t>::max();

}  // namespace

ExactSafeSet compute_exact_safe_set(const Model& m) { return search_after_sweeps(m, unlimited, true, false); }

// The predecessor search alone, on 8-byte slots.
ExactSafeSet detail::compute_exact_safe_set_wide(const Model& m) { return search_after_sweeps(m, 0, false, true); }

ExactSafeSet detail::compute_exact_safe_set_after_sweeps(const Model& m, std::uint32_t sweeps) {
  return search_after_sweeps(m, sweeps, false, false);
}

}  // namespace gdcbf::tabular
