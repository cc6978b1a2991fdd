#include "gdcbf/tabular/dataset_restriction.hpp"

#include "gdcbf/tabular/file_io.hpp"
#include "name_index.hpp"
#include "text_lines.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <optional>

namespace gdcbf::tabular {
namespace {

bool all_digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// A triple's state field: the state of that name (the first, should names repeat), else the state of
// that index. Most models' states have the names readers give unnamed states, s<i>, and then a name is
// its index: no lookup. Otherwise names go through the name index, built at the first field that needs
// it (a digits-only field needs none unless some state's name is digits-only). On a model of 1.46e6
// states, building and probing a std::unordered_map was 8 s of a 9 s read of a 51 MB dataset.
class StateFields {
 public:
  explicit StateFields(const Model& m) : m_(m) {
    std::string scratch;
    for (Index s = 0; !m.state_names.all_default() && s < m.num_states() && (default_names_ || !digit_names_); ++s) {
      const std::string_view name = m.state_names.view(s, scratch);
      default_names_ = default_names_ && default_name_index(name) == s;
      digit_names_ = digit_names_ || all_digits(name);
    }
  }

  // The state, or `none` when the field is neither a name nor an index below the state count.
  static constexpr Index none = std::numeric_limits<Index>::max();
  // The name index once a field has needed it (then the reader prefetches for the lines ahead), else null.
  const NameIndex* built_index() const { return by_name_ ? &*by_name_ : nullptr; }

  Index find(const TextLines& lines, std::string_view field, std::string_view what) {
    const bool digits = all_digits(field);
    if (default_names_) {
      if (const std::size_t s = default_name_index(field); s < m_.num_states()) return static_cast<Index>(s);
    } else if (!digits || digit_names_) {
      if (!by_name_) by_name_.emplace(m_.state_names);
      if (const Index s = by_name_->find(field); s != NameIndex::none) return s;
    }
    if (digits) {
      const auto s = parse_integer<Index>(lines, field, what);
      if (s < m_.num_states()) return s;
    }
    return none;
  }

 private:
  const Model& m_;
  bool default_names_ = true, digit_names_ = false;
  std::optional<NameIndex> by_name_;
};

}  // namespace

std::vector<TransitionSample> read_transition_samples(const Model& m, const std::string& path) {
  return parse_transition_samples(m, FileText(path).text(), path);
}

std::vector<TransitionSample> parse_transition_samples(const Model& m, std::string_view text, const std::string& path) {
  StateFields states(m);
  TextLines lines(text, path);
  const auto state = [&](std::string_view field, std::string_view what) -> Index {
    if (field.empty()) lines.fail(fmt::format("expected `state action successor`, {} is missing", what));
    const Index s = states.find(lines, field, what);
    if (s == StateFields::none)
      lines.fail(fmt::format("{} '{}' is neither a state name nor an index below {}", what, field, m.num_states()));
    return s;
  };
  // Once names go through the name index, two cursors run ahead of the parse and prefetch each
  // triple's names (slots `slot_lines` ahead, names `name_lines` ahead); they only split lines, and
  // validate nothing, so every error is still found by the parse itself, in file order.
  constexpr int slot_lines = 16, name_lines = 8;
  const NameIndex* index = nullptr;
  TextLines slot_cursor(text, path), name_cursor(text, path);
  const auto ahead = [](TextLines& cursor, auto&& fetch) {
    std::string_view next;
    if (!cursor.next_content(next, "#")) return;
    const std::string_view state = next_field(next);
    next_field(next);
    fetch(state);
    fetch(next_field(next));
  };
  std::vector<TransitionSample> samples;
  std::string_view line;
  while (lines.next_content(line, "#")) {
    if (!index && (index = states.built_index())) {
      // The index was built on the line before: the cursors start from the parse's place.
      slot_cursor = name_cursor = lines;
      for (int k = 0; k < slot_lines; ++k) ahead(slot_cursor, [&](std::string_view name) { index->prefetch_slot(name); });
      for (int k = 0; k < name_lines; ++k) ahead(name_cursor, [](std::string_view) {});
    }
    if (index) {
      ahead(slot_cursor, [&](std::string_view name) { index->prefetch_slot(name); });
      ahead(name_cursor, [&](std::string_view name) { index->prefetch_name(name); });
    }
    const Index s = state(next_field(line), "the state");
    const std::string_view action = next_field(line);
    const Index next = state(next_field(line), "the successor");
    if (!line.empty()) lines.fail(fmt::format("unexpected text after the successor: '{}'", line));
    Index c = m.end_choice(s);
    for (Index k = m.first_choice(s); k < m.end_choice(s); ++k)
      if (m.action_name(k) == action) c = k;
    if (c == m.end_choice(s) && all_digits(action)) {
      const auto k = parse_integer<Index>(lines, action, "the action");
      if (k < m.end_choice(s) - m.first_choice(s)) c = m.first_choice(s) + k;
    }
    if (c == m.end_choice(s))
      lines.fail(fmt::format("state {} has no action '{}'", m.state_names[s], action));
    const auto successors = m.successors(c);
    if (std::find(successors.begin(), successors.end(), next) == successors.end())
      lines.fail(fmt::format("the model cannot go from {} by {} to {}", m.state_names[s], m.action_name(c),
                             m.state_names[next]));
    samples.push_back({c, next});
  }
  return samples;
}

RestrictedModel restrict_to_dataset(const Model& m, std::span<const TransitionSample> samples) {
  const std::size_t nc = m.num_choices();
  // Sort the samples by choice, then successor, so that each seen pair's successors are counted in
  // one run (counting sort: O(samples + choices)).
  std::vector<Index> per_choice(nc + 1, 0);
  for (const auto& x : samples) ++per_choice[x.choice + 1];
  for (std::size_t c = 0; c < nc; ++c) per_choice[c + 1] += per_choice[c];
  std::vector<Index> successor_of(samples.size());
  {
    std::vector<Index> fill(per_choice.begin(), per_choice.end() - 1);
    for (const auto& x : samples) successor_of[fill[x.choice]++] = x.successor;
  }
  RestrictedModel r;
  r.seen.assign(nc, 0);
  for (std::size_t c = 0; c < nc; ++c) r.seen[c] = per_choice[c + 1] > per_choice[c];
  std::vector<std::uint8_t> live(m.num_states(), 0);
  for (Index s = 0; s < m.num_states(); ++s)
    for (Index c = m.first_choice(s); c < m.end_choice(s); ++c) live[s] = live[s] || r.seen[c];

  Model& d = r.model;
  d.name = m.name.empty() ? "dataset" : m.name + "|dataset";
  d.gamma = m.gamma;
  d.cost_scale = m.cost_scale;
  d.state_names = m.state_names;
  d.initial = m.initial;
  d.position = m.position;
  d.action_names = m.action_names;
  d.choice_begin.assign(1, 0);
  d.transition_begin.assign(1, 0);
  // Grown by the row: reserved, so that a million-choice model is not copied a dozen times over.
  const auto seen_choices = static_cast<std::size_t>(std::count(r.seen.begin(), r.seen.end(), 1));
  r.original.reserve(seen_choices);
  d.choice_begin.reserve(m.num_states() + 1);
  d.transition_begin.reserve(seen_choices + 1);
  for (auto* per_choice_array : {&d.h, &d.reward, &d.cost}) per_choice_array->reserve(seen_choices);
  d.choice_action.reserve(seen_choices);
  d.successor.reserve(std::min(samples.size(), m.num_transitions()));
  d.probability.reserve(std::min(samples.size(), m.num_transitions()));
  for (Index s = 0; s < m.num_states(); ++s) {
    r.data_end_states += !live[s];
    for (Index c = m.first_choice(s); c < m.end_choice(s); ++c) {
      if (!r.seen[c]) continue;
      r.original.push_back(c);
      d.choice_action.push_back(m.choice_action[c]);
      d.h.push_back(m.h[c]);
      d.reward.push_back(m.reward[c]);
      d.cost.push_back(m.cost[c]);
      auto* first = successor_of.data() + per_choice[c];
      auto* last = successor_of.data() + per_choice[c + 1];
      std::sort(first, last);
      Index live_count = 0;
      for (auto* p = first; p != last; ++p) live_count += live[*p];
      for (auto* p = first; p != last;) {
        auto* run = p;
        while (run != last && *run == *p) ++run;
        if (live[*p]) {
          d.successor.push_back(*p);
          d.probability.push_back(static_cast<double>(run - p) / live_count);
        }
        p = run;
      }
      r.terminal_pairs += live_count == 0;
      d.transition_begin.push_back(static_cast<Index>(d.successor.size()));
    }
    d.choice_begin.push_back(static_cast<Index>(d.h.size()));
  }
  return r;
}

Solution expand_solution(const Model& m, const RestrictedModel& r, const Solution& restricted) {
  Solution full = restricted;
  full.q = m.h;
  for (Index k = 0; k < r.original.size(); ++k) full.q[r.original[k]] = restricted.q[k];
  full.v.assign(m.num_states(), std::numeric_limits<double>::infinity());
  for (Index s = 0; s < m.num_states(); ++s) {
    const bool any_seen = r.model.end_choice(s) > r.model.first_choice(s);
    for (Index c = m.first_choice(s); c < m.end_choice(s); ++c)
      if (!any_seen || r.seen[c]) full.v[s] = std::min(full.v[s], full.q[c]);
  }
  return full;
}

}  // namespace gdcbf::tabular
