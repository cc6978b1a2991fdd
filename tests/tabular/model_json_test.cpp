// gdcbf-mdp/1: round trips, and one test per kind of malformed input, each error naming the JSON path.
#include "gdcbf/tabular/generators.hpp"
#include "gdcbf/core/input_error.hpp"
#include "gdcbf/tabular/mdp_json.hpp"
#include "gdcbf/tabular/model_builder.hpp"

#include "support/model_checks.hpp"
#include "support/property.hpp"

#include <doctest/doctest.h>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

#include <sstream>
#include <vector>
#include <string>

using namespace gdcbf::tabular;
using gdcbf::InputError;

namespace {

const std::string toy = R"({
  "format": "gdcbf-mdp/1", "name": "toy", "gamma": 0.9, "cost_scale": 2.0,
  "states": [
    {"name": "s0", "initial": true, "choices": [
      {"action": "safe", "reward": 1.0, "cost": 0.0, "next": [["s1", 1.0]]},
      {"action": "unsafe", "reward": 10.0, "cost": 1.0, "next": [["su", 0.7], [0, 0.3]]}]},
    {"name": "s1", "choices": [{"action": "stay", "next": [["s1", 1]]}]},
    {"name": "su", "choices": [{"action": "stay", "h": 0.5, "next": [[2, 1]]}]}
  ]})";

std::string error_of(const std::string& text) {
  try {
    parse_mdp_json(text, "m.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

}  // namespace

TEST_CASE("a gdcbf-mdp/1 model is read with names, indices, defaults and explicit h") {
  const Model m = parse_mdp_json(toy, "toy.json");
  CHECK(m.name == "toy");
  CHECK(m.gamma == 0.9);
  CHECK(m.num_states() == 3);
  CHECK(m.num_choices() == 4);
  CHECK(m.num_transitions() == 5);
  CHECK(m.initial[0] == 1);
  CHECK(m.h[0] == -1.0);
  CHECK(m.h[1] == 2.0);  // cost 1 times cost scale 2
  CHECK(m.h[3] == 0.5);  // explicit
  CHECK(m.successor[1] == 2);
  CHECK(m.successor[2] == 0);
  CHECK(m.action_name(1) == "unsafe");
  CHECK(m.state_of_choice(3) == 2);
}

TEST_CASE("write then read gives the same model") {
  for (const Model& original : {parse_mdp_json(toy, "toy.json"), leakage_example(0.95)}) {
    std::ostringstream out;
    write_mdp_json(original, out);
    const Model again = parse_mdp_json(out.str(), "round-trip");
    CHECK(again.name == original.name);
    CHECK(again.gamma == original.gamma);
    gdcbf::test::check_same_model(original, again);
  }
}

TEST_CASE("malformed models get one error naming the file and the JSON path") {
  CHECK(error_of("{\"format\": ") .find("m.json: line 1, column 12: invalid JSON") == 0);
  CHECK(error_of("[1]") == "m.json: the top level must be a JSON object");
  CHECK(error_of(replace(toy, R"("format": "gdcbf-mdp/1", )", "")) == "m.json: format: missing; expected \"gdcbf-mdp/1\"");
  CHECK(error_of(replace(toy, "gdcbf-mdp/1", "gdcbf-mdp/2")).find("m.json: format: expected") == 0);
  CHECK(error_of(replace(toy, "\"gamma\": 0.9", "\"gamma\": 1.0")) == "m.json: gamma: must lie in (0, 1), got 1");
  CHECK(error_of(replace(toy, "[\"su\", 0.7]", "[\"su\", 0.6]")) ==
        "m.json: states[0].choices[1].next: probabilities sum to 0.89999999999999991, not 1 (tolerance 1e-9)");
  CHECK(error_of(replace(toy, "[\"su\", 0.7]", "[\"nowhere\", 0.7]")) == "m.json: states[0].choices[1].next[0]: unknown state \"nowhere\"");
  CHECK(error_of(replace(toy, "[0, 0.3]", "[7, 0.3]")) ==
        "m.json: states[0].choices[1].next[1]: state index 7 out of range (there are 3 states)");
  CHECK(error_of(replace(toy, "[0, 0.3]", "[-1, 0.3]")) ==
        "m.json: states[0].choices[1].next[1]: the successor must be a state name or a 0-based index");
  CHECK(error_of(replace(toy, "[\"su\", 0.7], [0, 0.3]", "[\"su\", 1.3], [0, -0.3]")) ==
        "m.json: states[0].choices[1].next[0][1]: probability must lie in (0, 1], got 1.3");
  CHECK(error_of(replace(toy, "\"name\": \"s1\"", "\"name\": \"s0\"")) == "m.json: states[1].name: duplicate state name \"s0\"");
  CHECK(error_of(replace(toy, "\"cost\": 1.0", "\"cost\": -1.0")) == "m.json: states[0].choices[1].cost: must be >= 0, got -1");
  CHECK(error_of(replace(toy, "\"reward\": 10.0", "\"reward\": \"ten\"")) ==
        "m.json: states[0].choices[1].reward: expected a number, got string");
  CHECK(error_of(replace(toy, "\"reward\": 10.0", "\"rewrd\": 10.0")) == "m.json: states[0].choices[1].rewrd: unknown field");
  CHECK(error_of(replace(toy, R"("choices": [{"action": "stay", "next": [["s1", 1]]}])", R"("choices": [])")) ==
        "m.json: states[1].choices: expected a non-empty array");
  CHECK(error_of(replace(toy, R"({"action": "stay", "next": [["s1", 1]]})", R"({"action": "stay"})")) ==
        "m.json: states[1].choices[0].next: missing");
  CHECK(error_of(replace(toy, "\"action\": \"unsafe\"", "\"action\": \"safe\"")) ==
        "m.json: states[0].choices[1].action: duplicate action \"safe\" in this state");
  const std::string nan_error = error_of(replace(toy, "\"reward\": 10.0", "\"reward\": NaN"));
  CHECK(nan_error.find("m.json: line 6, column ") == 0);
  CHECK(nan_error.find("invalid JSON: syntax error") != std::string::npos);
  CHECK(error_of(replace(toy, "\"reward\": 10.0", "\"reward\": 1e999")) == "m.json: line 6, column 38: invalid JSON: number 1e999 is out of range");
}

// The reader checks each state as it is parsed and drops it; its errors must still come in the order of
// a reader of the whole tree: syntax, top level, every state's name, then the choices in document order.
TEST_CASE("errors come in the whole document's order although states are checked as they stream past") {
  const auto doc = [](const std::string& top, const std::string& states) {
    return "{" + top + "\"states\": [" + states + "]}";
  };
  const std::string header = R"("format": "gdcbf-mdp/1", )";
  const std::string ok0 = R"({"name": "a", "choices": [{"next": [["b", 1]]}]})";
  const std::string ok1 = R"({"name": "b", "choices": [{"next": [[0, 1]]}]})";
  CHECK(error_of(doc(header, ok0 + ", " + ok1)) == "no error");
  // A successor named further down resolves; one named nowhere fails at its own place even when a later
  // state has an error of its own...
  const std::string bad_prob1 = R"({"name": "b", "choices": [{"next": [[0, 0.5]]}]})";
  CHECK(error_of(doc(header, R"({"name": "a", "choices": [{"next": [["zz", 1]]}]}, )" + bad_prob1)) ==
        "m.json: states[0].choices[0].next[0]: unknown state \"zz\"");
  // ...and an earlier error wins over a later unknown name.
  CHECK(error_of(doc(header, R"({"name": "a", "choices": [{"next": [["b", 0.5]]}]}, {"name": "b", "choices": [{"next": [["zz", 1]]}]})")) ==
        "m.json: states[0].choices[0].next: probabilities sum to 0.5, not 1 (tolerance 1e-9)");
  // Within one entry the successor is checked before its probability.
  CHECK(error_of(doc(header, R"({"name": "a", "choices": [{"next": [[9, 2]]}]})")) ==
        "m.json: states[0].choices[0].next[0]: state index 9 out of range (there are 1 states)");
  // A duplicate name anywhere comes before any choice's error.
  CHECK(error_of(doc(header, R"({"name": "a", "choices": [{"next": [["a", 0.5]]}]}, )" + ok1 + R"(, {"name": "a", "choices": []})")) ==
        "m.json: states[2].name: duplicate state name \"a\"");
  // Default names "s<i>" are kept out of the name index: duplicates between them and given names are
  // still found, in both orders, and given names that look like another state's default still resolve.
  const auto named = [](const std::string& name, const std::string& next) {
    return (name.empty() ? std::string("{") : "{\"name\": \"" + name + "\", ") + "\"choices\": [{\"next\": [[" + next + ", 1]]}]}";
  };
  CHECK(error_of(doc(header, named("s1", "0") + ", " + named("", "0"))) == "m.json: states[1].name: duplicate state name \"s1\"");
  CHECK(error_of(doc(header, named("", "0") + ", " + named("s0", "0"))) == "m.json: states[1].name: duplicate state name \"s0\"");
  CHECK(error_of(doc(header, named("s5", "0") + ", " + named("s5", "0"))) == "m.json: states[1].name: duplicate state name \"s5\"");
  const Model swapped = parse_mdp_json(doc(header, named("s1", "\"s0\"") + ", " + named("s0", "\"s1\"")), "m.json");
  CHECK(swapped.successor[0] == 1);  // state 0 is called "s1" and goes to the state called "s0", state 1
  CHECK(swapped.successor[1] == 0);
  // The top level comes before the states, wherever its keys are.
  CHECK(error_of(std::string("{\"states\": [") + R"({"name": "a", "choices": [{"next": [["zz", 1]]}]})" + R"(], "gamma": 2, "format": "gdcbf-mdp/1"})") ==
        "m.json: gamma: must lie in (0, 1), got 2");
  // A syntax error after a bad state is the error.
  CHECK(error_of(doc(header, R"({"name": "a", "choices": [{"next": [["zz", 1]]}]})") + ",").find("m.json: line 1, column") == 0);
  // Elements that are not objects; no states at all.
  CHECK(error_of(doc(header, "1")) == "m.json: states[0]: expected an object");
  CHECK(error_of(doc(header, ok0 + ", [1, 2]")) == "m.json: states[1]: expected an object");
  CHECK(error_of(doc(header, "")) == "m.json: states: expected a non-empty array");
  CHECK(error_of("{" + header + "\"states\": {\"a\": 1}}") == "m.json: states: expected a non-empty array");
  // A second "states" replaces the first, errors and all.
  CHECK(error_of("{" + header + "\"states\": [1], \"states\": [" + ok0 + ", " + ok1 + "]}") == "no error");
  const Model m = parse_mdp_json("{" + header + "\"states\": [" + ok0 + "], \"states\": [" + ok0 + ", " + ok1 + "]}", "m.json");
  CHECK(m.num_states() == 2);
  CHECK(m.successor[0] == 1);
  CHECK(m.successor[1] == 0);
}

TEST_CASE("random models with their own state names, listed out of order, read back the same") {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    CAPTURE(seed);
    RandomMdpSpec spec;
    spec.states = 50;
    spec.actions = 3;
    spec.branching = 3;
    spec.seed = seed;
    Model original = random_mdp(spec);
    // Names that are not s<i> (the hash path) and some that look like s<j> of another state.
    for (Index s = 0; s < original.num_states(); ++s)
      original.state_names.set(s, s % 3 == 0 ? fmt::format("s{}", (s * 7 + seed) % 1000 + 1000) : fmt::format("state-{}", s));
    std::ostringstream out;
    write_mdp_json(original, out);
    const Model again = parse_mdp_json(out.str(), "round-trip");
    gdcbf::test::check_same_model(original, again);
    CHECK(again.state_names == original.state_names);
  }
}

TEST_CASE("a missing file is reported with its path") {
  CHECK_THROWS_WITH_AS(read_mdp_json("/nonexistent/model.json"), "/nonexistent/model.json: cannot open: No such file or directory",
                       InputError);
}

TEST_CASE("gen: specs reject unknown generators and parameters") {
  CHECK(generate("gen:leakage:gamma=0.5").gamma == 0.5);
  CHECK_THROWS_WITH_AS(generate("gen:nothing"), "gen:nothing: unknown generator \"nothing\" (known: leakage, grid, corridor, random)", InputError);
  CHECK_THROWS_WITH_AS(generate("gen:leakage:size=3"), "gen:leakage:size=3: size: unknown parameter of gen:leakage", InputError);
  CHECK_THROWS_WITH_AS(generate("gen:leakage:gamma=abc"), "gen:leakage:gamma=abc: gamma: expected a number, got \"abc\"", InputError);
}

TEST_CASE("gen: specs build grids, corridors and random models, and reject bad fields") {
  const Model g = generate("gen:grid:4x3:slip=0.1:hazards=0:seed=2");
  CHECK(g.num_states() == 12);
  CHECK(g.position.size() == 12);
  CHECK(generate("gen:corridor:7").num_states() == 7);
  const Model r = generate("gen:random:20:actions=3:branching=2:seed=5");
  CHECK(r.num_choices() == 60);
  CHECK(r.num_transitions() == 120);
  CHECK_THROWS_WITH_AS(generate("gen:grid:4by3"), "gen:grid:4by3: 4by3: expected WIDTHxHEIGHT, e.g. 10x10", InputError);
  CHECK_THROWS_WITH_AS(generate("gen:grid:4x3:slip=1.5"), "gen:grid:4x3:slip=1.5: slip: must lie in [0, 1], got 1.5", InputError);
  CHECK_THROWS_AS(generate("gen:corridor"), InputError);
}

TEST_CASE("ASCII maps report the line and column of a bad cell") {
  CHECK_THROWS_WITH_AS(parse_grid_map("S..\n.X.\n..G\n", "m.map"), "m.map: line 2, column 2: unknown map character 'X' (expected # H G S .)",
                       InputError);
  CHECK_THROWS_WITH_AS(parse_grid_map("S..\n..\n", "m.map"), "m.map: line 2: row has 2 cells, the first row 3", InputError);
  const GridSpec spec = parse_grid_map("S#G\n.H.\n", "m.map");
  const Model m = grid_world(spec);
  CHECK(m.num_states() == 5);  // the wall is not a state
  CHECK(m.initial[0] == 1);
}

// Default names are not stored until a state is named; every sequence of appends and renames must give
// the names a plain vector gives, whichever form the names are kept in.
TEST_CASE("state names kept as defaults or stored give the names of a plain vector, under any appends and renames") {
  constexpr std::uint64_t seed = 20261220;
  gdcbf::test::Draw draw(seed);
  gdcbf::test::Cases cases("state names against a vector", seed);
  for (std::size_t k = 0; k < 300; ++k) {
    StateNames names;
    std::vector<std::string> expected;
    bool ever_named = false;
    if (draw.coin()) names.reserve(draw.index(20));
    for (std::size_t op = 0, ops = draw.index(40); op < ops; ++op) {
      const bool named = draw.index(6) == 0;
      if (!expected.empty() && draw.index(8) == 0) {
        // A rename to a new name, to the empty name (stored as given) or back to the default.
        const std::size_t s = draw.index(expected.size());
        const std::size_t kind = draw.index(4);
        expected[s] = kind == 0 ? std::string() : kind == 1 ? fmt::format("s{}", s) : fmt::format("renamed-{}", op);
        ever_named = ever_named || kind != 1;
        names.set(s, expected[s]);
      } else {
        // Unnamed states come as an empty name or as their default spelled out.
        const std::string name = named ? fmt::format("state-{}", op) : draw.coin() ? fmt::format("s{}", expected.size()) : "";
        expected.push_back(named ? name : fmt::format("s{}", expected.size()));
        ever_named = ever_named || named;
        names.push_back(name);
      }
    }
    bool same = names.size() == expected.size() && names.to_vector() == expected;
    std::string scratch;
    for (std::size_t s = 0; same && s < expected.size(); ++s)
      same = names[s] == expected[s] && names.view(s, scratch) == expected[s] &&
             names.name_of(names.handle(s), s, scratch) == expected[s];
    cases.expect(same, k, "names [{}], expected [{}]", fmt::join(names.to_vector(), " "), fmt::join(expected, " "));
    // Stored once, and only once, a state was named.
    cases.expect(ever_named == !names.all_default(), k, "named: {}, stored: {}", ever_named, !names.all_default());
    cases.expect(names == StateNames(expected) && StateNames(expected) == names, k, "not equal to the same names stored");
  }
  CHECK(cases.failures() == 0);
  StateNames unnamed;
  for (int s = 0; s < 3; ++s) unnamed.push_back("");
  CHECK(unnamed.all_default());
  CHECK(unnamed.memory_bytes() == 0);
  CHECK(unnamed == std::vector<std::string>{"s0", "s1", "s2"});
  CHECK_FALSE(unnamed == std::vector<std::string>{"s0", "s1", "x"});
  CHECK_FALSE(unnamed == std::vector<std::string>{"s0", "s1"});
  CHECK_THROWS_AS(unnamed.set(3, "x"), std::out_of_range);
  // gdcbf-mdp/1 spells every name out; the defaults among them are read back as defaults, not stored.
  const Model random = generate("gen:random:40:seed=3");
  REQUIRE(random.state_names.all_default());
  std::ostringstream json;
  write_mdp_json(random, json);
  const Model again = parse_mdp_json(json.str(), "random.json");
  CHECK(again.state_names.all_default());
  CHECK(again.state_names == random.state_names);
}

// A reader may build a file's parts on separate threads and append the second builder to the first
// (prism_explicit.cpp's .tra reader does); the model must be the one a single builder makes. Random
// models with actions drawn from a small pool (so that the parts share some names and not others),
// rewards, costs and names, cut at a random state, the second part empty now and then.
TEST_CASE("a model built in two parts and appended is the model one builder makes") {
  constexpr std::uint64_t seed = 20261221;
  gdcbf::test::Draw draw(seed);
  gdcbf::test::Cases cases("ModelBuilder::append against one builder", seed);
  for (std::size_t k = 0; k < 300; ++k) {
    RandomMdpSpec spec;
    spec.states = 1 + std::uint32_t(draw.index(15));
    spec.actions = 1 + std::uint32_t(draw.index(3));
    spec.branching = 1 + std::uint32_t(draw.index(std::min<std::size_t>(3, spec.states)));
    spec.seed = draw.engine()();
    const Model m = random_mdp(spec);
    std::vector<std::string> action(m.num_choices()), name(m.num_states());
    for (std::string& a : action) a = fmt::format("act{}", draw.index(5));
    for (std::size_t s = 0; s < name.size(); ++s) name[s] = draw.index(4) == 0 ? fmt::format("n{}", draw.index(9)) : "";
    const auto build = [&](ModelBuilder& b, Index from, Index to) {
      for (Index s = from; s < to; ++s) {
        b.add_state(name[s], m.initial[s] != 0);
        for (Index c = m.first_choice(s); c < m.end_choice(s); ++c) {
          b.add_choice(action[c], m.reward[c], m.cost[c], m.h[c]);
          for (Index t = m.first_transition(c); t < m.end_transition(c); ++t) b.add_successor(m.successor[t], m.probability[t]);
        }
      }
    };
    const Index n = Index(m.num_states()), cut = Index(draw.index(n + 1));
    ModelBuilder one("m"), first("m"), second("other");
    build(one, 0, n);
    build(first, 0, cut);
    build(second, cut, n);
    first.append(std::move(second));
    const Model whole = one.finish(), joined = first.finish();
    const bool same = joined.state_names == whole.state_names && joined.initial == whole.initial &&
                      joined.choice_begin == whole.choice_begin && joined.action_names == whole.action_names &&
                      joined.choice_action == whole.choice_action && joined.h == whole.h && joined.reward == whole.reward &&
                      joined.cost == whole.cost && joined.transition_begin == whole.transition_begin &&
                      joined.successor == whole.successor && joined.probability == whole.probability;
    cases.expect(same, k, "cut at state {} of {}: actions [{}] against [{}]", cut, n, fmt::join(joined.action_names, " "),
                 fmt::join(whole.action_names, " "));
    cases.expect(second.num_states() == 0, k, "the appended builder still has {} states", second.num_states());
  }
  CHECK(cases.failures() == 0);
}

// Appending names: a default stays the default of its new index, a stored name (the empty one too)
// stays as it was.
TEST_CASE("state names appended are the names of the two vectors one after the other") {
  constexpr std::uint64_t seed = 20261221;
  gdcbf::test::Draw draw(seed);
  gdcbf::test::Cases cases("StateNames::append against vectors", seed);
  const auto random_names = [&](std::size_t first_index) {
    std::vector<std::string> v(draw.index(6));
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::size_t kind = draw.index(4);
      v[i] = kind == 0 ? "" : kind == 1 ? fmt::format("name{}", draw.index(5)) : fmt::format("s{}", first_index + i);
    }
    return v;
  };
  for (std::size_t k = 0; k < 300; ++k) {
    const std::vector<std::string> a = random_names(0), b = random_names(draw.coin() ? 0 : a.size());
    StateNames joined(a);
    if (draw.coin()) {  // the first part's defaults not stored
      joined = StateNames();
      for (const std::string& x : a) {
        joined.push_back({});
        if (x != fmt::format("s{}", joined.size() - 1)) joined.set(joined.size() - 1, x);
      }
    }
    joined.append(StateNames(b));
    std::vector<std::string> expected = a;
    for (std::size_t i = 0; i < b.size(); ++i)
      expected.push_back(b[i] == fmt::format("s{}", i) ? fmt::format("s{}", a.size() + i) : b[i]);
    cases.expect(joined.to_vector() == expected && joined == StateNames(expected), k, "[{}] + [{}] gave [{}]", fmt::join(a, " "),
                 fmt::join(b, " "), fmt::join(joined.to_vector(), " "));
  }
  CHECK(cases.failures() == 0);
}

// Models of 2^20 transitions and more are validated on two threads, a half of the states each: the
// error reported must still be the first in state order.
TEST_CASE("validating a large model reports its first error in state order") {
  RandomMdpSpec spec;
  spec.states = 140000;
  spec.actions = 2;
  spec.branching = 4;
  const Model good = random_mdp(spec);
  REQUIRE(good.num_transitions() >= (std::size_t(1) << 20));
  CHECK_NOTHROW(validate(good, "m"));
  const auto error_with = [&](std::vector<Index> bad_states) {
    Model m = good;
    for (Index s : bad_states) m.probability[m.first_transition(m.first_choice(s))] += 0.25;
    try {
      validate(m, "m");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const auto sum_error = [](Index s) { return fmt::format("m: state {} (s{}), choice 0 (a0): probabilities sum to", s, s); };
  for (const Index late : {Index(70001), Index(139990)}) {
    CAPTURE(late);
    CHECK(error_with({late}).starts_with(sum_error(late)));
    CHECK(error_with({late, 12}).starts_with(sum_error(12)));
    CHECK(error_with({69990, late}).starts_with(sum_error(69990)));
  }
}
