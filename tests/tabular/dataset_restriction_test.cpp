// The dataset-restricted operator (A.4) against a deliberately plain reference written here from its
// definition, on random models and random datasets; the full dataset gives back the exact operator;
// warm starts from a solution file; malformed triples.
#include "gdcbf/core/psi.hpp"
#include "gdcbf/tabular/dataset_restriction.hpp"
#include "gdcbf/tabular/generators.hpp"
#include "gdcbf/core/input_error.hpp"
#include "gdcbf/tabular/solution_json.hpp"
#include "gdcbf/tabular/value_iteration.hpp"

#include "support/model_checks.hpp"
#include "support/property.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <unistd.h>

namespace {

using namespace gdcbf;
using namespace gdcbf::tabular;

// B_D by its definition: sets of seen pairs and successors, no derived model.
template <class P>
std::vector<double> reference_fixed_point(const Model& m, const P& psi, const std::vector<TransitionSample>& data) {
  std::set<Index> seen;
  std::vector<std::set<Index>> next(m.num_choices());
  for (const auto& x : data) {
    seen.insert(x.choice);
    next[x.choice].insert(x.successor);
  }
  const auto live = [&](Index s) {
    for (Index c = m.first_choice(s); c < m.end_choice(s); ++c)
      if (seen.count(c)) return true;
    return false;
  };
  std::vector<double> q = m.h;
  for (int sweep = 0; sweep < 20000; ++sweep) {
    std::vector<double> v(m.num_states(), std::numeric_limits<double>::infinity());
    for (Index s = 0; s < m.num_states(); ++s)
      for (Index c = m.first_choice(s); c < m.end_choice(s); ++c)
        if (seen.count(c)) v[s] = std::min(v[s], q[c]);
    std::vector<double> updated = m.h;
    double change = 0;
    for (Index c = 0; c < m.num_choices(); ++c) {
      if (!seen.count(c)) continue;
      bool any = false;
      double worst = -std::numeric_limits<double>::infinity();
      for (Index s2 : next[c])
        if (live(s2)) {
          any = true;
          worst = std::max(worst, v[s2]);
        }
      updated[c] = any ? psi(m.h[c], worst) : m.h[c];
      change = std::max(change, std::abs(updated[c] - q[c]));
    }
    q = updated;
    if (change <= 1e-13) break;
  }
  return q;
}

std::string temp_file(const std::string& name, const std::string& text) {
  const auto path = (std::filesystem::temp_directory_path() / fmt::format("gdcbf-{}-{}", ::getpid(), name)).string();
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST_CASE("the dataset-restricted operator matches its definition on random models and datasets") {
  const std::uint64_t seed = 4242;
  test::Draw draw(seed);
  test::Cases cases("B_D fixed point = reference", seed);
  for (std::size_t k = 0; k < 300; ++k) {
    RandomMdpSpec spec;
    spec.states = 2 + static_cast<std::uint32_t>(draw.index(12));
    spec.actions = 1 + static_cast<std::uint32_t>(draw.index(3));
    spec.branching = 1 + static_cast<std::uint32_t>(draw.index(std::min<std::size_t>(3, spec.states)));
    spec.unsafe = draw.uniform(0.0, 0.5);
    spec.seed = seed * 1000 + k;
    const Model m = random_mdp(spec);
    // Each transition is in the data with probability 0.6, some twice.
    std::vector<TransitionSample> data;
    for (Index c = 0; c < m.num_choices(); ++c)
      for (Index t = m.first_transition(c); t < m.end_transition(c); ++t)
        for (int copies = 0; copies < 2; ++copies)
          if (draw.uniform(0, 1) < 0.6 / (copies + 1)) data.push_back({c, m.successor[t]});
    const RestrictedModel r = restrict_to_dataset(m, data);
    SolveOptions options;
    options.tol = 1e-13;
    const Smooth psi{0.9};
    const Solution full = expand_solution(m, r, solve(r.model, psi, options));
    const std::vector<double> expected = reference_fixed_point(m, psi, data);
    for (Index c = 0; c < m.num_choices(); ++c)
      cases.expect(std::abs(full.q[c] - expected[c]) <= 1e-10, k, "choice {}: {} vs reference {} (tolerance 1e-10)", c,
                   full.q[c], expected[c]);
    // V is the min over seen pairs; data ends fall back to min h.
    for (Index s = 0; s < m.num_states(); ++s) {
      double v = std::numeric_limits<double>::infinity(), v_h = v;
      for (Index c = m.first_choice(s); c < m.end_choice(s); ++c) {
        if (r.seen[c]) v = std::min(v, full.q[c]);
        v_h = std::min(v_h, m.h[c]);
      }
      cases.expect(full.v[s] == (std::isinf(v) ? v_h : v), k, "V of state {}", s);
    }
  }
}

TEST_CASE("a dataset with every transition gives the exact operator's fixed point, for every built-in psi") {
  const Model m = generate("gen:grid:6x5:slip=0.2:hazards=0.2:seed=3:gamma=0.9");
  std::vector<TransitionSample> data;
  for (Index c = 0; c < m.num_choices(); ++c)
    for (Index t = m.first_transition(c); t < m.end_transition(c); ++t) data.push_back({c, m.successor[t]});
  const RestrictedModel r = restrict_to_dataset(m, data);
  CHECK(r.data_end_states == 0);
  CHECK(r.terminal_pairs == 0);
  CHECK(r.model.num_transitions() == m.num_transitions());
  SolveOptions options;
  options.tol = 1e-12;
  for (const PsiKind kind : {PsiKind::maximum, PsiKind::smooth, PsiKind::additive}) {
    const BuiltinPsi psi = make_builtin_psi(kind, 0.9);
    const Solution exact = solve(m, psi, options);
    const Solution restricted = expand_solution(m, r, solve(r.model, psi, options));
    CHECK(restricted.q == exact.q);  // the same arithmetic in the same order: bit-identical
  }
}

TEST_CASE("triples name states and actions by name or index; bad lines name the file and line") {
  const Model m = corridor(4);  // c0..c3, actions left/right (c3: stay)
  const auto ok = temp_file("ok.txt", "# s a s'\nc0 right c1\n1 0 0\nc1 1 c2\n");
  const auto samples = read_transition_samples(m, ok);
  REQUIRE(samples.size() == 3);
  CHECK(samples[0].choice == 1);
  CHECK(samples[1].choice == 2);
  CHECK(samples[2].successor == 2);
  const auto bad = [&](const std::string& text) {
    const auto path = temp_file("bad.txt", text);
    return test::input_error_of([&] { read_transition_samples(m, path); }).substr(path.size());
  };
  CHECK(bad("c9 right c1\n") == ": line 1: the state 'c9' is neither a state name nor an index below 4");
  CHECK(bad("c0 jump c1\n") == ": line 1: state c0 has no action 'jump'");
  CHECK(bad("c0 right c3\n") == ": line 1: the model cannot go from c0 by right to c3");
  CHECK(bad("c0 right\n") == ": line 1: expected `state action successor`, the successor is missing");
  CHECK(bad("\nc0 right c1 c2\n") == ": line 2: unexpected text after the successor: 'c2'");
  std::filesystem::remove(ok);
}

// A state field names the first state of that name, else the state of that index. The reader skips
// its name lookup when the names allow it (all default s<i>, no digits-only name); on random models
// whose names mix defaults, other states' defaults, digits-only names, duplicates and near-misses, and
// on fields of every such form, it must resolve exactly as that rule written plainly here.
TEST_CASE("triples resolve state fields as the first state of that name, else the index") {
  const std::uint64_t seed = 20261218;
  test::Draw draw(seed);
  test::Cases cases("dataset state fields", seed);
  for (std::size_t i = 0; i < 400; ++i) {
    RandomMdpSpec spec;
    spec.states = 1 + Index(draw.index(12));
    spec.actions = 1 + Index(draw.index(2));
    spec.branching = 1;
    spec.seed = draw.engine()();
    Model m = random_mdp(spec);
    const Index n = m.num_states();
    const auto some_name = [&]() -> std::string {
      switch (draw.index(7)) {
        case 0: return fmt::format("s{}", draw.index(n + 2));   // another state's default, or none's
        case 1: return fmt::format("{}", draw.index(n + 2));    // digits only: shadows an index
        case 2: return fmt::format("s0{}", draw.index(3));      // a default with a leading zero
        case 3: return fmt::format("x{}", draw.index(3));       // duplicates likely
        default: return "";                                      // keep the default
      }
    };
    if (draw.coin())  // half the models keep every default name
      for (Index s = 0; s < n; ++s)
        if (const std::string name = some_name(); !name.empty()) m.state_names.set(s, name);
    const auto reference = [&](const std::string& field) -> std::optional<Index> {
      for (Index s = 0; s < n; ++s)
        if (m.state_names[s] == field) return s;
      if (!field.empty() && std::all_of(field.begin(), field.end(), [](char c) { return c >= '0' && c <= '9'; }) &&
          field.size() < 10 && std::stoul(field) < n)
        return Index(std::stoul(field));
      return std::nullopt;
    };
    for (int line = 0; line < 8; ++line) {
      const auto field = [&]() -> std::string {
        const std::string name = some_name();
        return !name.empty() ? name : m.state_names[draw.index(n)];
      };
      const std::string from = field();
      const std::optional<Index> s = reference(from);
      // The successor: the one the model has (by the name the reference finds first) or any field.
      const Index first_choice = s ? m.first_choice(*s) : 0;
      const std::string to = s && draw.coin() ? m.state_names[m.successors(first_choice)[0]] : field();
      const std::optional<Index> s2 = reference(to);
      const std::string text = fmt::format("{} 0 {}\n", from, to);
      std::string got;
      std::optional<TransitionSample> sample;
      try {
        const auto samples = parse_transition_samples(m, text, "d.txt");
        sample = samples.at(0);
      } catch (const InputError& e) {
        got = e.problem();
      }
      const bool unresolved = got.find("is neither a state name nor an index") != std::string::npos;
      const bool expect_unresolved = !s || !s2;
      const bool agrees = expect_unresolved ? unresolved
                                            : !unresolved && (!sample || (m.state_of_choice(sample->choice) == *s && sample->successor == *s2));
      cases.expect(agrees, i, "names [{}], line '{}': expected {} -> {}, got {}", fmt::join(m.state_names.to_vector(), " "), text.substr(0, text.size() - 1),
                   s ? fmt::format("{}", *s) : "none", s2 ? fmt::format("{}", *s2) : "none",
                   sample ? fmt::format("choice {} -> {}", sample->choice, sample->successor) : got);
    }
  }
}

// With named states the reader prefetches the names of the lines ahead, from the line where its name
// index is first needed: a whole file must read as its lines one by one, and a bad line anywhere must
// give that line's error and number.
TEST_CASE("a long file of named triples reads as its lines one by one, errors at their own lines") {
  const std::uint64_t seed = 20261219;
  test::Draw draw(seed);
  test::Cases cases("long named datasets", seed);
  for (std::size_t i = 0; i < 60; ++i) {
    RandomMdpSpec spec;
    spec.states = 2 + Index(draw.index(40));
    spec.actions = 1 + Index(draw.index(3));
    spec.seed = draw.engine()();
    Model m = random_mdp(spec);
    for (Index s = 0; s < m.num_states(); ++s) m.state_names.set(s, fmt::format("state-{}-{}", s, draw.index(1000)));
    // Index fields first (no name index needed yet), then names; comments and blank lines between.
    const std::size_t lines = 20 + draw.index(300), by_index = draw.index(30);
    std::vector<std::string> line(lines);
    for (std::size_t k = 0; k < lines; ++k) {
      const Index s = Index(draw.index(m.num_states()));
      const Index c = m.first_choice(s) + Index(draw.index(m.end_choice(s) - m.first_choice(s)));
      const auto next = m.successors(c);
      const Index s2 = next[draw.index(next.size())];
      line[k] = k < by_index ? fmt::format("{} {} {}", s, c - m.first_choice(s), s2)
                             : fmt::format("{} {} {}", m.state_names[s], m.action_name(c), m.state_names[s2]);
      if (draw.index(10) == 0) line[k] = draw.coin() ? "# a comment" : "";
    }
    const auto text_of = [&](const std::vector<std::string>& ls) {
      std::string t;
      for (const auto& l : ls) t += l + "\n";
      return t;
    };
    std::vector<TransitionSample> one_by_one;
    for (const auto& l : line)
      for (const auto& x : parse_transition_samples(m, l + "\n", "d.txt")) one_by_one.push_back(x);
    const auto whole = parse_transition_samples(m, text_of(line), "d.txt");
    bool same = whole.size() == one_by_one.size();
    for (std::size_t k = 0; same && k < whole.size(); ++k)
      same = whole[k].choice == one_by_one[k].choice && whole[k].successor == one_by_one[k].successor;
    cases.expect(same, i, "{} lines read as {} samples, one by one as {}", lines, whole.size(), one_by_one.size());
    // One line broken: a name no state has, or an action the state lacks.
    const std::size_t broken = draw.index(lines);
    line[broken] = draw.coin() ? fmt::format("{} 0 nobody", m.state_names[0]) : fmt::format("{} fly {}", m.state_names[0], m.state_names[0]);
    std::string alone, got;
    try {
      parse_transition_samples(m, line[broken] + "\n", "d.txt");
    } catch (const InputError& e) {
      alone = e.problem();
    }
    try {
      parse_transition_samples(m, text_of(line), "d.txt");
    } catch (const InputError& e) {
      got = std::string(e.what());
    }
    const std::string expected = fmt::format("line {}: {}", broken + 1, alone);
    cases.expect(!alone.empty() && got.find(expected) != std::string::npos, i, "line {} broken: expected '{}', got '{}'",
                 broken + 1, expected, got);
  }
}

TEST_CASE("a warm start from a written solution converges at once; mismatched files are refused") {
  const Model m = generate("gen:grid:5x5:slip=0.1:hazards=0.2:seed=2");
  SolveOptions options;
  options.tol = 1e-12;
  const Smooth psi{m.gamma};
  const Solution first = solve(m, psi, options);
  std::ostringstream json;
  write_solution_json(m, first, {"smooth", m.gamma, options.aggregation}, json);
  const auto path = temp_file("solution.json", json.str());
  options.q0 = read_solution_q(m, path);
  CHECK(*options.q0 == first.q);
  const Solution warm = solve(m, psi, options);
  CHECK(warm.iterations == 1);
  CHECK(warm.q == first.q);

  const Model other = generate("gen:grid:4x4:slip=0.1:hazards=0.2:seed=2");
  CHECK(test::input_error_of([&] { read_solution_q(other, path); }) == path + ": states: has 25 states, the model 16");
  // One digit changed: the checksum refuses the file. Without a checksum (files from before it), the
  // same file is read as it is, and a Q that is not a number is named.
  std::string text = json.str();
  const std::size_t digit = text.find_first_of("123456789", text.find("\"Q\": "));
  text[digit] = text[digit] == '9' ? '8' : char(text[digit] + 1);
  const auto edited = temp_file("edited.json", text);
  CHECK(test::input_error_of([&] { read_solution_q(m, edited); }) ==
        edited + ": checksum: does not match the contents: the file is damaged or was edited");
  const auto truncated = temp_file("truncated.json", json.str().substr(0, json.str().size() / 2));
  CHECK(test::input_error_of([&] { read_solution_q(m, truncated); }).rfind(truncated + ": byte ", 0) == 0);
  text = json.str();
  text.erase(text.rfind(",\n \"checksum\""), text.rfind('}') - text.rfind(",\n \"checksum\"") - 1);
  CHECK(read_solution_q(m, temp_file("legacy.json", text)) == first.q);
  text.replace(text.find("\"Q\": "), 5, "\"Q\": \"x\", \"was\": ");
  const auto broken = temp_file("broken.json", text);
  CHECK(test::input_error_of([&] { read_solution_q(m, broken); }) == broken + ": states[0].choices[0].Q: expected a number");
  const auto not_solution = temp_file("model.json", "{\"format\": \"gdcbf-mdp/1\"}");
  CHECK(test::input_error_of([&] { read_solution_q(m, not_solution); }) == not_solution + ": format: not a gdcbf-solution/1 file");
  for (const auto& p : {path, edited, truncated, broken, not_solution}) std::filesystem::remove(p);
}
