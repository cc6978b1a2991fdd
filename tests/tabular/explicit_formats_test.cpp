// PRISM explicit files and Storm DRN: reading what the tools export, round trips through gdcbf's
// writers (bit-exact), and one test per kind of malformed input, each naming the file and line.
#include "gdcbf/core/memory_limit.hpp"
#include "gdcbf/tabular/drn.hpp"
#include "gdcbf/tabular/file_io.hpp"
#include "gdcbf/tabular/generators.hpp"
#include "gdcbf/core/input_error.hpp"
#include "gdcbf/tabular/load_model.hpp"
#include "gdcbf/tabular/mdp_json.hpp"
#include "gdcbf/tabular/prism_explicit.hpp"

#include "support/model_checks.hpp"
#include "support/property.hpp"

#include "text_lines.hpp"
#include "tra_row.hpp"

#include <doctest/doctest.h>

#include <charconv>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <functional>
#include <numeric>
#include <optional>
#include <random>
#include <sstream>
#include <unistd.h>

namespace {

using namespace gdcbf;
using namespace gdcbf::tabular;
namespace fs = std::filesystem;

// A fresh directory per test case, holding the files of one model.
class Scratch {
 public:
  Scratch() : dir_(fs::temp_directory_path() / fmt::format("gdcbf-explicit-{}-{}", ::getpid(), counter_++)) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  ~Scratch() { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name)) << text;
    return path(name);
  }

 private:
  static inline int counter_ = 0;
  fs::path dir_;
};

// A four-state MDP as PRISM 4.8 exports it (`-exportmodel m.tra,sta,lab,srew,trew`):
//   s=0 --go--> 1 (0.5) | 2 (0.5)      s=0 --wait--> 0
//   s=1 --go--> 3 (1/3) | 1 (2/3)      s=2, s=3 absorbing (PRISM fixed no deadlocks: these have loops)
const std::string tra = "4 5 7\n"
                        "0 0 1 0.5 go\n0 0 2 0.5 go\n0 1 0 1 wait\n"
                        "1 0 3 0.3333333333333333 go\n1 0 1 0.6666666666666666 go\n"
                        "2 0 2 1\n3 0 3 1\n";
const std::string lab = "0=\"init\" 1=\"deadlock\" 2=\"crash\" 3=\"goal\"\n0: 0\n2: 2\n3: 3\n";
const std::string sta = "(s,k)\n0:(0,false)\n1:(1,false)\n2:(2,true)\n3:(3,false)\n";
const std::string srew = "# Reward structure \"r\"\n# State rewards\n4 2\n1 0.25\n3 1\n";
const std::string trew = "# Reward structure \"r\"\n# Transition rewards\n4 5 3\n0 0 1 2\n0 0 2 2\n1 0 3 4\n";

// What validate() says of a model a reader accepted: nothing, since the PRISM and DRN readers' checks
// of every row cover it (they close their models with ModelBuilder::finish_checked). A refusal starts
// with refused_by_validate_prefix.
constexpr std::string_view refused_by_validate_prefix = "validate refuses the model read: ";
std::string refused_by_validate(const Model& m) {
  try {
    validate(m, "the model read");
    return {};
  } catch (const InputError& e) {
    return std::string(refused_by_validate_prefix) + e.what();
  }
}

}  // namespace

TEST_CASE("PRISM explicit files load with names, labels, both kinds of reward and --unsafe-label") {
  Scratch dir;
  const auto path = dir.write("m.tra", tra);
  dir.write("m.lab", lab);
  dir.write("m.sta", sta);
  dir.write("m.srew", srew);
  dir.write("m.trew", trew);
  const LabelledModel loaded = read_prism_explicit(path);
  const Model& m = loaded.model;
  REQUIRE(m.num_states() == 4);
  CHECK(m.num_choices() == 5);
  CHECK(m.num_transitions() == 7);
  CHECK(m.state_names[2] == "(2,true)");
  CHECK(loaded.state_variables == "(s,k)");
  CHECK(m.initial == std::vector<std::uint8_t>{1, 0, 0, 0});
  CHECK(m.action_name(0) == "go");
  CHECK(m.action_name(1) == "wait");
  CHECK(m.action_name(3) == "a0");  // rows without an action
  // rewards: state reward plus the choice's transition rewards (equal on every row: taken exactly)
  CHECK(m.reward[0] == 2.0);
  CHECK(m.reward[1] == 0.0);
  CHECK(m.reward[2] == doctest::Approx(0.25 + 4.0 / 3.0).epsilon(1e-15));  // 4 on one of two rows: weighted
  CHECK(m.reward[4] == 1.0);
  CHECK(m.cost == std::vector<double>(5, 0.0));

  const Model unsafe = load_model(path, LoadOptions{"crash"});
  CHECK(unsafe.cost == std::vector<double>{0, 0, 0, 1, 0});
  CHECK(unsafe.h[3] == 1.0);
  CHECK(unsafe.h[0] == -1.0);
  CHECK(test::input_error_of([&] { load_model(path, LoadOptions{"boom"}); }) ==
        path + ": --unsafe-label: no label 'boom' in the model (its labels: init, deadlock, crash, goal)");
}

TEST_CASE("a PRISM DTMC (two-number header, rows without a choice column) loads as one choice per state") {
  Scratch dir;
  const auto path = dir.write("c.tra", "3 4\n0 1 0.5\n0 2 0.5\n1 1 1\n2 2 1\n");
  const Model m = read_prism_explicit(path).model;
  CHECK(m.num_states() == 3);
  CHECK(m.num_choices() == 3);
  CHECK(m.num_transitions() == 4);
  // Without a .sta every state has its default name, and none is stored.
  CHECK(m.state_names.all_default());
  CHECK(m.state_names.size() == 3);
  CHECK(m.state_names[2] == "s2");
  CHECK(m.state_names == std::vector<std::string>{"s0", "s1", "s2"});
  CHECK(parse_drn("@type: DTMC\n@parameters\n\n@reward_models\n\n@nr_states\n2\n@model\nstate 0 init\n\t1 : 1\nstate 1\n\t1 : 1\n",
                  "c.drn").model.state_names.all_default());
}

TEST_CASE("models written as PRISM files and as DRN read back bit for bit") {
  const std::uint64_t seed = 20261212;
  for (std::uint32_t k = 0; k < 20; ++k) {
    CAPTURE(seed);
    CAPTURE(k);
    RandomMdpSpec spec;
    spec.states = 5 + 7 * k;
    spec.actions = 1 + k % 3;
    spec.branching = 1 + k % 4;
    spec.unsafe = 0.3;
    spec.seed = seed + k;
    Model original = random_mdp(spec);
    original.initial[0] = 1;
    // Costs survive through a label only when they are 0/1 per state: make them so.
    for (Index s = 0; s < original.num_states(); ++s) {
      const double c = original.cost[original.first_choice(s)];
      for (Index ch = original.first_choice(s); ch < original.end_choice(s); ++ch) {
        original.cost[ch] = c;
        original.h[ch] = c > 0 ? 1.0 : -1.0;
      }
    }
    StateLabels labels;
    REQUIRE(add_unsafe_label(original, labels, "unsafe"));

    Scratch dir;
    write_prism_explicit(original, labels, "", dir.path("r.tra"));
    Model from_prism = read_prism_explicit(dir.path("r.tra")).model;
    if (labels.find("unsafe")) from_prism = load_model(dir.path("r.tra"), LoadOptions{"unsafe"});
    test::check_same_model(original, from_prism, /*names=*/false);

    std::ostringstream drn;
    write_drn(original, labels, drn);
    LabelledModel from_drn = parse_drn(drn.str(), "r.drn");
    if (labels.find("unsafe")) apply_unsafe_label(from_drn.model, from_drn.labels, "unsafe", "r.drn");
    test::check_same_model(original, from_drn.model, /*names=*/false);
  }
}

TEST_CASE("PRISM state names survive a round trip through .sta") {
  Scratch dir;
  dir.write("m.tra", tra);
  dir.write("m.sta", sta);
  const LabelledModel first = read_prism_explicit(dir.path("m.tra"));
  write_prism_explicit(first.model, first.labels, first.state_variables, dir.path("again.tra"));
  const LabelledModel second = read_prism_explicit(dir.path("again.tra"));
  test::check_same_model(first.model, second.model);
  CHECK(second.state_variables == "(s,k)");
}

TEST_CASE("a DRN file as Storm exports it loads with rewards, labels, valuations and placeholders") {
  const std::string text =
      "// Exported by storm\n// Original model type: MDP\n@type: MDP\n@value_type: double\n@parameters\n\n"
      "@placeholders\n$0 : 1/3\n"
      "@reward_models\ncoins steps \n@nr_states\n3\n@nr_choices\n4\n@model\n"
      "state 0 [1, 7] init\n//[x=0]\n\taction 0 [2, 0]\n\t\t1 : $0\n\t\t2 : 2/3\n\taction __NOLABEL__ [0, 0]\n\t\t0 : 1\n"
      "state 1 [0, 0] \"bad place\" goal\n//[x=1]\n\taction flip [0.5, 0]\n\t\t1 : 1\n"
      "state 2 [0, 0]\n//[x=2]\n\taction 0 [0, 0]\n\t\t2 : 1\n";
  const LabelledModel loaded = parse_drn(text, "m.drn");
  const Model& m = loaded.model;
  REQUIRE(m.num_states() == 3);
  CHECK(m.num_choices() == 4);
  CHECK(m.state_names == std::vector<std::string>{"[x=0]", "[x=1]", "[x=2]"});
  CHECK(m.initial == std::vector<std::uint8_t>{1, 0, 0});
  CHECK(m.reward == std::vector<double>{3.0, 1.0, 0.5, 0.0});  // first reward model: state + action
  CHECK(m.probability[0] == 1.0 / 3.0);
  CHECK(m.action_name(1) == "a1");
  CHECK(m.action_name(2) == "flip");
  REQUIRE(loaded.labels.find("bad place"));
  CHECK(*loaded.labels.find("bad place") == std::vector<Index>{1});
  // Valuations name the states only when every state has one: here the first, a middle or the last
  // state lacks its own.
  for (const char* missing : {"//[x=0]\n", "//[x=1]\n", "//[x=2]\n"}) {
    CAPTURE(missing);
    std::string without = text;
    without.erase(without.find(missing), std::string_view(missing).size());
    const Model partly = parse_drn(without, "m.drn").model;
    CHECK(partly.state_names.all_default());
    CHECK(partly.state_names[1] == "s1");
  }
}

TEST_CASE("a DRN DTMC may leave out the action line of its single choice") {
  const LabelledModel loaded =
      parse_drn("@type: DTMC\n@parameters\n\n@reward_models\n\n@nr_states\n2\n@model\nstate 0 init\n\t1 : 1\nstate 1\n\t1 : 1\n", "c.drn");
  CHECK(loaded.model.num_choices() == 2);
}

TEST_CASE("malformed PRISM files get one error naming the file and the line") {
  Scratch dir;
  const auto tra_error = [&](const std::string& text) {
    const auto path = dir.write("bad.tra", text);
    return test::input_error_of([&] { read_prism_explicit(path); }).substr(path.size());
  };
  CHECK(tra_error("") == ": line 1: empty file, expected the header `states choices transitions`");
  CHECK(tra_error("2 x 1\n") == ": line 1: expected the number of choices (a non-negative integer), got 'x'");
  CHECK(tra_error("1 1 1 1\n") == ": line 1: expected the header `states choices transitions`");
  CHECK(tra_error("1 1 1\n0 0 0 abc\n") == ": line 2: expected the probability (a number), got 'abc'");
  CHECK(tra_error("1 1 1\n0 0 0 nan\n") == ": line 2: the probability must be finite, got 'nan'");
  CHECK(tra_error("1 1 1\n0 0 0 1.5\n") == ": line 2: probability 1.5 is not in (0, 1]");
  // A zero among probabilities that sum to 1: only the row's own check sees it (the model is closed
  // without validate's pass over the transitions).
  CHECK(tra_error("2 2 3\n0 0 0 1\n0 0 1 0\n1 0 1 1\n") == ": line 3: probability 0 is not in (0, 1]");
  CHECK(tra_error("1 1 2\n0 0 0 0.5\n0 0 0 0.4\n") ==
        ": line 2: the probabilities of this choice sum to 0.90000000000000002, not 1 (tolerance 1e-06)");
  CHECK(tra_error("1 1 1\n3 0 0 1\n") == ": line 2: state 3 is not in the model (the header says 1 states)");
  CHECK(tra_error("1 1 1\n0 0 5 1\n") == ": line 2: successor 5 is not a state (there are 1)");
  CHECK(tra_error("2 2 2\n1 0 0 1\n0 0 0 1\n") ==
        ": line 2: expected state 0 choice 1 or state 0 choice 0 (every state needs a choice, choices count up from 0), got state 1 choice 0");
  CHECK(tra_error("2 2 2\n0 0 0 1\n0 2 0 1\n") ==
        ": line 3: expected state 0 choice 1 or state 1 choice 0 (every state needs a choice, choices count up from 0), got state 0 choice 2");
  CHECK(tra_error("2 2 2\n0 1 0 1\n").find(": line 2: expected state 0 choice 1 or state 0 choice 0") == 0);
  CHECK(tra_error("3 3 3\n0 0 0 1\n1 0 0 1\n0 1 0 1\n") == ": line 4: rows must be sorted by state, then choice");
  CHECK(tra_error("2 1 1\n0 0 0 1\n") == ": the header says 2 states but rows stop at state 1 (every state needs a choice)");
  CHECK(tra_error("1 2 1\n0 0 0 1\n") == ": line 1: the header says 2 choices and 1 transitions, the rows have 1 and 1");
  CHECK(tra_error("1 1 2\n0 0 0 0.5 a\n0 0 0 0.5 b\n") == ": line 3: action 'b' differs from 'a' given earlier for this choice");
  CHECK(tra_error("1 1 1\n0 0 0 1 a extra\n") == ": line 2: unexpected text after the action: 'extra'");

  const auto sibling_error = [&](const std::string& ext, const std::string& text) {
    fs::remove(dir.path("ok.lab"));
    fs::remove(dir.path("ok.sta"));
    fs::remove(dir.path("ok.srew"));
    fs::remove(dir.path("ok.trew"));
    dir.write("ok.tra", "2 2 2\n0 0 1 1\n1 0 1 1\n");
    const auto path = dir.write("ok" + ext, text);
    return test::input_error_of([&] { read_prism_explicit(dir.path("ok.tra")); }).substr(path.size());
  };
  CHECK(sibling_error(".lab", "0=\"init\" 1=deadlock\n") == ": line 1: expected `id=\"name\"`, got '1=deadlock'");
  CHECK(sibling_error(".lab", "0=\"init\" 2=\"x\"\n") == ": line 1: label ids must count up from 0; expected 1, got 2");
  CHECK(sibling_error(".lab", "0=\"init\"\n0: 1\n") == ": line 2: label id 1 is not declared on the first line");
  CHECK(sibling_error(".lab", "0=\"init\"\n7: 0\n") == ": line 2: state 7 is not in the model (the .tra has 2 states)");
  CHECK(sibling_error(".lab", "0=\"init\"\n0 0\n") == ": line 2: expected `state: label ids`, got '0 0'");
  CHECK(sibling_error(".sta", "(x)\n0:(0)\n") == ": state 1 has no values (the .tra has 2 states)");
  CHECK(sibling_error(".sta", "(x)\n0:(0)\n0:(1)\n") == ": line 3: state 0 is listed twice");
  CHECK(sibling_error(".sta", "x\n") == ": line 1: expected the variables line `(x,y,...)`, got 'x'");
  CHECK(sibling_error(".srew", "3 1\n0 1\n") == ": line 1: the header says 3 states, the .tra has 2");
  CHECK(sibling_error(".srew", "2 1\n5 1\n") == ": line 2: state 5 is not in the model");
  CHECK(sibling_error(".srew", "2 1\n0 inf\n") == ": line 2: the reward must be finite, got 'inf'");
  CHECK(sibling_error(".trew", "2 2 1\n0 0 0 1\n") == ": line 2: state 0 choice 0 has no transition to 0");
  CHECK(sibling_error(".trew", "2 2 1\n0 3 1 1\n") == ": line 2: state 0 has no choice 3");
  CHECK(test::input_error_of([&] { read_prism_explicit(dir.path("missing.tra")); }).find(dir.path("missing.tra") + ": cannot open") == 0);
  // A directory is refused as such rather than read as an empty file.
  fs::create_directories(dir.path("folder.tra"));
  CHECK(test::input_error_of([&] { read_prism_explicit(dir.path("folder.tra")); }) ==
        dir.path("folder.tra") + ": cannot open: Is a directory");
  // A file that is not regular (a pipe, here /dev/null's character device) is read into a string.
  const FileText device("/dev/null");
  PrismTexts from_device;
  from_device.tra_path = "null.tra";
  from_device.tra = device.text();
  CHECK(test::input_error_of([&] { parse_prism_explicit(from_device); }) ==
        "null.tra: line 1: empty file, expected the header `states choices transitions`");
}

TEST_CASE("FileText gives a file's bytes exactly, below, at and above the 2 MiB of its huge-page buffer") {
  Scratch dir;
  std::mt19937_64 rng(5);
  for (const std::size_t size : {std::size_t{0}, std::size_t{1}, (std::size_t{2} << 20) - 1, std::size_t{2} << 20,
                                 (std::size_t{2} << 20) + 1, std::size_t{5} << 20}) {
    CAPTURE(size);
    std::string bytes(size, '\0');
    for (char& c : bytes) c = char(rng() & 0xff);
    const std::string path = dir.path(std::string("f").append(std::to_string(size)));
    std::ofstream(path, std::ios::binary) << bytes;
    FileText file(path);
    CHECK(file.text() == bytes);
    const FileText moved(std::move(file));
    CHECK(moved.text() == bytes);
  }
}

TEST_CASE("malformed DRN files get one error naming the file and the line") {
  const auto drn_error = [](const std::string& text) { return test::input_error_of([&] { parse_drn(text, "x.drn"); }); };
  const std::string head = "@type: MDP\n@parameters\n\n@reward_models\n\n@nr_states\n2\n@nr_choices\n2\n@model\n";
  CHECK(drn_error("@type: CTMC\n") == "x.drn: line 1: model type 'CTMC' is not supported (gdcbf reads DTMC and MDP)");
  CHECK(drn_error("@type: MDP\n@value_type: parametric\n") ==
        "x.drn: line 2: value type 'parametric' is not supported (gdcbf reads double and rational)");
  CHECK(drn_error("@type: MDP\n@parameters\np q\n") == "x.drn: line 3: parametric models are not supported (parameters 'p q')");
  CHECK(drn_error("@type: MDP\n@nr_states\n2\n@frobnicate\n") == "x.drn: line 4: unexpected line before @model: '@frobnicate'");
  CHECK(drn_error("@nr_states\n2\n@model\n") == "x.drn: line 3: @type must come before @model");
  CHECK(drn_error("@type: MDP\n@nr_states\n2\n") == "x.drn: line 3: no @model section");
  CHECK(drn_error(head + "state 1\n") == "x.drn: line 11: state ids must count up from 0 without gaps; expected 0, got 1");
  CHECK(drn_error(head + "state 0\n\t1 : 1\n") == "x.drn: line 12: a transition outside an action");
  CHECK(drn_error(head + "state 0\n\taction a\n\t1 = 1\n") == "x.drn: line 13: expected `target : probability`, got '1 = 1'");
  CHECK(drn_error(head + "state 0\n\taction a\n\t9 : 1\n") == "x.drn: line 13: successor 9 is not a state (there are 2)");
  CHECK(drn_error(head + "state 0\n\taction a\n\t1 : $7\n") == "x.drn: line 13: unknown placeholder '$7'");
  CHECK(drn_error(head + "state 0\n\taction a\n\t1 : 1\n\t0 : 0\n") == "x.drn: line 14: probability 0 is not in (0, 1]");
  CHECK(drn_error(head + "state 0\n\taction a\n\t1 : 0.7\n") ==
        "x.drn: line 12: the probabilities of this choice sum to 0.69999999999999996, not 1 (tolerance 1e-06)");
  CHECK(drn_error(head + "state 0\nstate 1\n") == "x.drn: line 12: state 0 has no action");
  CHECK(drn_error(head + "state 0 [1\n") == "x.drn: line 11: ']' missing after the rewards");
  CHECK(drn_error(head + "state 0\n\taction a\n\t\t1 : 1\n") == "x.drn: @nr_states says 2 states, the model lists 1");
  CHECK(drn_error(head + "state 0\n\taction a\n\t\t1 : 1\nstate 1\n\taction a\n\t\t1 : 1\n\taction b\n\t\t0 : 1\n") ==
        "x.drn: @nr_choices says 2 choices, the model lists 3");
  CHECK(drn_error(head + "state 0 !3\n") == "x.drn: line 11: exit rates belong to continuous-time models, which gdcbf does not read");
}

TEST_CASE("sizes that a header or spec claims beyond the index type or the memory limit are refused before allocating") {
  Scratch dir;
  const auto tra = dir.write("huge.tra", "1000000000000 1 1\n0 0 0 1\n");
  CHECK(test::input_error_of([&] { read_prism_explicit(tra); }) == tra + ": line 1: 1000000000000 states: at most 4294967294");
  const auto big = dir.write("big.tra", "100000000 100000000 4000000000\n0 0 0 1\n");
  setenv("GDCBF_MAX_MEMORY", "1G", 1);
  CHECK(test::input_error_of([&] { read_prism_explicit(big); }) ==
        big + ": line 1: a model of 100000000 states, 100000000 choices and 4000000000 transitions would need 104.3 GiB, "
              "more than the memory limit of 1.0 GiB (set GDCBF_MAX_MEMORY to change it)");
  const auto drn = dir.write("huge.drn", "@type: MDP\n@nr_states\n1000000000000\n@model\n");
  CHECK(test::input_error_of([&] { read_drn(drn); }) == drn + ": line 3: 1000000000000 states: at most 4294967294");
  CHECK(test::input_error_of([&] { generate("gen:grid:100000000x100000000"); }) ==
        "gen:grid:100000000x100000000: 100000000x100000000: the grid must have between 1 and 1e8 cells");
  CHECK(test::input_error_of([&] { generate("gen:grid:10000x10000"); }).find("more than the memory limit of 1.0 GiB") !=
        std::string::npos);
  CHECK(test::input_error_of([&] { generate("gen:random:4000000000:actions=1000"); }) ==
        "gen:random:4000000000:actions=1000: 4000000000: 4000000000000 choices: at most 4294967294");
  setenv("GDCBF_MAX_MEMORY", "lots", 1);
  CHECK(test::input_error_of([&] { generate("gen:grid:3x3"); }) ==
        "GDCBF_MAX_MEMORY: lots: expected a size in bytes, optionally with K, M, G or T (such as 4G)");
  unsetenv("GDCBF_MAX_MEMORY");
  CHECK(generate("gen:grid:3x3").num_states() == 9);
  CHECK(parse_memory_size("4G") == (std::uint64_t(4) << 30));
  CHECK(parse_memory_size("512") == 512);
  CHECK(parse_memory_size("1.5G") == 0);
  CHECK(parse_memory_size("99999999999999999999") == 0);
}

// The writers stream their rows now (core/block_output.hpp); the bytes must be those the earlier
// whole-string writers produced, kept in tests/tabular/golden/ (written by gdcbf convert before the change).
TEST_CASE("the PRISM, DRN and gdcbf-mdp/1 writers give byte for byte the committed files") {
  const std::string spec = "gen:random:30:actions=2:branching=3:unsafe=0.2:seed=5";
  const fs::path golden = fs::path(GDCBF_SOURCE_DIR) / "tests/tabular/golden";
  const auto bytes = [](const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const Model m = generate(spec);
  StateLabels labels;
  add_unsafe_label(m, labels, "unsafe");
  Scratch dir;
  write_prism_explicit(m, labels, "", dir.path("random30.tra"));
  for (const char* file : {"random30.tra", "random30.lab", "random30.trew"}) {
    CAPTURE(file);
    CHECK(bytes(dir.path(file)) == bytes(golden / file));
  }
  std::ostringstream drn;
  write_drn(m, labels, drn);
  CHECK(drn.str() == bytes(golden / "random30.drn"));
  write_mdp_json_file(m, dir.path("random30.json"));
  CHECK(bytes(dir.path("random30.json")) == bytes(golden / "random30.json"));
}

// The rows of files of 1 MiB and more are cut in two parts at a state's first row after their middle,
// each part parsed and built on its own thread (tra_rows.cpp): the model and the first error in file
// order must be those of the single pass that small files get.
TEST_CASE("a large .tra read in two parts gives the same model, and the first error in file order") {
  const Model original = gdcbf::test::large_random_model(2, 11);
  Scratch dir;
  StateLabels labels;
  add_unsafe_label(original, labels, "unsafe");
  write_prism_explicit(original, labels, "", dir.path("big.tra"));
  fs::remove(dir.path("big.trew"));  // the rewards' file is not what is tested here
  REQUIRE(fs::file_size(dir.path("big.tra")) > (1u << 20));
  const Model read = read_prism_explicit(dir.path("big.tra")).model;
  CHECK(read.choice_begin == original.choice_begin);
  CHECK(read.transition_begin == original.transition_begin);
  CHECK(read.successor == original.successor);
  CHECK(read.probability == original.probability);
  CHECK(read.choice_action == original.choice_action);

  std::vector<std::string> rows;
  {
    std::ifstream in(dir.path("big.tra"));
    for (std::string line; std::getline(in, line);) rows.push_back(line);
  }
  // Rewrites line `at` (1-based) of the file, and optionally a second one, then reads it.
  const auto error_with = [&](std::size_t at, const std::string& text, std::size_t at2 = 0, const std::string& text2 = "") {
    std::vector<std::string> edited = rows;
    edited[at - 1] = text;
    if (at2) edited[at2 - 1] = text2;
    std::ofstream(dir.path("bad.tra")) << fmt::format("{}\n", fmt::join(edited, "\n"));
    return test::input_error_of([&] { read_prism_explicit(dir.path("bad.tra")); });
  };
  const std::string bad = dir.path("bad.tra");
  const std::size_t late = rows.size() - 10, early = 100;
  // A field error (found by the parsing thread) far into the file.
  CHECK(error_with(late, "1 0 x 0.5") == bad + fmt::format(": line {}: expected the successor state (a non-negative integer), got 'x'", late));
  // Line `at` with its own state, choice and action, and another successor or probability.
  const auto row_with = [&](std::size_t at, const std::string& successor, const std::string& probability) {
    std::istringstream fields(rows[at - 1]);
    std::string src, k, dst, p, action;
    fields >> src >> k >> dst >> p >> action;
    return fmt::format("{} {} {} {} {}", src, k, successor.empty() ? dst : successor, probability.empty() ? p : probability, action);
  };
  // A probability out of range (found by the building thread).
  CHECK(error_with(late, row_with(late, "", "1.5")) == bad + fmt::format(": line {}: probability 1.5 is not in (0, 1]", late));
  // Two errors: the earlier one is reported, whichever thread finds it.
  CHECK(error_with(early, row_with(early, "999999", ""), late, "1 0 x 0.5") ==
        bad + fmt::format(": line {}: successor 999999 is not a state (there are 20000)", early));
  CHECK(error_with(early, row_with(early, "999999", ""), early + 5, "1 0 x 0.5") ==  // both in the first block of rows
        bad + fmt::format(": line {}: successor 999999 is not a state (there are 20000)", early));
  CHECK(error_with(early, "1 0 x 0.5", late, row_with(late, "999999", "")) ==
        bad + fmt::format(": line {}: expected the successor state (a non-negative integer), got 'x'", early));
  // Rows out of order, past the first block of rows the parser hands over.
  CHECK(error_with(late, "0 0 1 0.5 a0") == bad + fmt::format(": line {}: rows must be sorted by state, then choice", late));

  // The second part starts at the first state after the middle of the rows' text (its line numbers
  // are known only once the first part is parsed): errors on the lines around that seam, and in the
  // states on either side of it, name their own lines. Two states of 2 choices of up to 11 rows each
  // past the middle cover the seam.
  std::size_t middle = 0;  // the line holding the middle byte of the rows' text
  {
    const std::size_t header_bytes = rows[0].size() + 1;
    const std::size_t middle_byte = header_bytes + (fs::file_size(dir.path("big.tra")) - header_bytes) / 2;
    for (std::size_t bytes = 0; bytes <= middle_byte; ++middle) bytes += rows[middle].size() + 1;
  }
  // The first line of the choice that line `at` (1-based) belongs to: where a sum's error points.
  const auto choice_start = [&](std::size_t at) {
    const auto choice_of = [&](std::size_t line) {
      std::istringstream fields(rows[line - 1]);
      std::string src, k;
      fields >> src >> k;
      return src + " " + k;
    };
    std::size_t first = at;
    while (first > 2 && choice_of(first - 1) == choice_of(at)) --first;
    return first;
  };
  for (std::size_t at = middle - 3; at <= middle + 50; ++at) {
    CAPTURE(at);
    CHECK(error_with(at, "1 0 x 0.5") == bad + fmt::format(": line {}: expected the successor state (a non-negative integer), got 'x'", at));
    CHECK(error_with(at, row_with(at, "", "1.5")) == bad + fmt::format(": line {}: probability 1.5 is not in (0, 1]", at));
    CHECK(error_with(at, "0 0 1 0.5 a0") == bad + fmt::format(": line {}: rows must be sorted by state, then choice", at));
    CHECK(error_with(at, row_with(at, "", "1e-3")).starts_with(bad + fmt::format(": line {}: the probabilities of this choice sum to ", choice_start(at))));
  }
  // Where the second part starts: the first row after the middle whose state is not that of the first
  // row after the middle. A single pass reaching that row checks its place, then closes the choice
  // before it, then goes on: with errors at two of those steps, the earlier step's is reported.
  {
    const auto state_of = [&](std::size_t line) { return rows[line - 1].substr(0, rows[line - 1].find(' ')); };
    std::size_t cut = middle + 2;
    while (state_of(cut) == state_of(middle + 1)) ++cut;
    CAPTURE(cut);
    const std::string sum_error = bad + fmt::format(": line {}: the probabilities of this choice sum to ", choice_start(cut - 1));
    CHECK(error_with(cut - 1, row_with(cut - 1, "", "1e-3"), cut + 2, "1 0 x 0.5").starts_with(sum_error));
    CHECK(error_with(cut - 1, row_with(cut - 1, "", "1e-3"), cut, "0 0 1 0.5 a0") ==
          bad + fmt::format(": line {}: rows must be sorted by state, then choice", cut));
    CHECK(error_with(cut - 1, row_with(cut - 1, "", "1e-3"), cut, row_with(cut, "", "1.5")).starts_with(sum_error));
  }
  // Comments and empty lines in the second half shift the lines after them, there as everywhere.
  {
    std::vector<std::string> edited(rows.begin(), rows.begin() + long(middle + 5));
    edited.insert(edited.end(), {"# a comment", "", "  "});
    edited.insert(edited.end(), rows.begin() + long(middle + 5), rows.end());
    std::ofstream(dir.path("commented.tra")) << fmt::format("{}\n", fmt::join(edited, "\n"));
    const Model commented = read_prism_explicit(dir.path("commented.tra")).model;
    CHECK(commented.successor == original.successor);
    CHECK(commented.probability == original.probability);
    edited[late + 3 - 1] = "1 0 x 0.5";
    std::ofstream(dir.path("commented.tra")) << fmt::format("{}\n", fmt::join(edited, "\n"));
    CHECK(test::input_error_of([&] { read_prism_explicit(dir.path("commented.tra")); }) ==
          dir.path("commented.tra") + fmt::format(": line {}: expected the successor state (a non-negative integer), got 'x'", late + 3));
  }
}

// The readers convert unsigned fields with from_chars_unsigned (text_lines.hpp), which takes numbers
// of up to 7 digits eight bytes at a time: whatever the text, its value, end and error must be those
// of std::from_chars. Random runs of digits (none to 12, leading zeros now and then) followed by any
// byte or by the text's end, with the text cut anywhere after the digits.
TEST_CASE("unsigned fields convert as std::from_chars converts them") {
  const std::uint64_t seed = 20261221;
  test::Draw draw(seed);
  test::Cases cases("from_chars_unsigned against std::from_chars", seed);
  const auto compare = [&](std::size_t i, const std::string& text, auto zero) {
    using Unsigned = decltype(zero);
    Unsigned fast = 7, library = 7;
    const auto a = from_chars_unsigned(text.data(), text.data() + text.size(), fast);
    const auto b = std::from_chars(text.data(), text.data() + text.size(), library);
    cases.expect(a.ptr == b.ptr && a.ec == b.ec && (a.ec != std::errc{} || fast == library), i, "'{}' ({} bytes): {} against {}",
                 text, sizeof(Unsigned), fast, library);
  };
  for (std::size_t i = 0; i < 20000; ++i) {
    std::string text;
    if (draw.index(10) == 0) text += std::string(1 + draw.index(3), '0');
    for (std::size_t d = draw.index(13); d > 0; --d) text += char('0' + draw.index(10));
    if (draw.coin()) text += char(draw.index(256));
    for (std::size_t more = draw.index(10); more > 0; --more) text += char(draw.coin() ? '0' + draw.index(10) : draw.index(256));
    text.resize(std::min(text.size(), draw.index(text.size() + 1) + draw.index(12)));
    compare(i, text, std::uint32_t{});
    compare(i, text, std::uint64_t{});
  }
  CHECK(cases.failures() == 0);
}

// The .tra reader's fast path for plain rows (tra_row.hpp) must give what the checked line reader
// gives for the row, or decline it. Random rows: numbers of 1 to 10 digits (leading zeros, a stray
// sign or letter now and then), runs of blanks and tabs (none now and then, merging two fields),
// probabilities in every form the reader meets (and some it refuses: signs, inf, rationals), an
// action or none, blanks after it, '\r', then more lines or the text's end; with and without the
// choice column. The path must also take a fair share of them, or the test says nothing.
TEST_CASE("plain .tra rows parsed straight from the text read as the checked reader reads them") {
  const std::uint64_t seed = 20261221;
  test::Draw draw(seed);
  test::Cases cases("fast paths for .tra rows against the checked reader", seed);
  const std::vector<std::string> probabilities = {"0.5", "0.25", "1", "1e-3", "5e-1", "0.3333333333333333", ".5", "0.5x",
                                                  "-0.5", "inf", "nan", "1/2", "0x1p-1", "1.0000001", "2"};
  const std::vector<std::string> actions = {"a0", "go_3", "act\x01", "x\ry", "#x", "0"};
  const auto number = [&] {
    std::string n = draw.index(8) == 0 ? "0" : "";
    for (std::size_t d = 1 + draw.index(draw.coin() ? 7 : 10); d > 0; --d) n += char('0' + draw.index(10));
    if (draw.index(30) == 0) n.insert(draw.index(n.size() + 1), 1, "+-x"[draw.index(3)]);
    return n;
  };
  const auto blanks = [&] {
    if (draw.index(40) == 0) return std::string();
    std::string b;
    for (std::size_t k = 1 + draw.index(3) * draw.index(2); k > 0; --k) b += draw.coin() ? ' ' : '\t';
    return b;
  };
  // The checked reader on the text's first line: its fields, or nothing where it refuses the row.
  const auto checked = [](std::string_view text, bool nondeterministic) -> std::optional<detail::PlainRow> {
    TextLines lines(text, "r.tra");
    std::string_view line;
    if (!lines.next(line) || line.empty() || line.starts_with('#')) return std::nullopt;
    detail::PlainRow row;
    try {
      row = detail::take_checked_row(lines, line, nondeterministic);
    } catch (const InputError&) {
      return std::nullopt;
    }
    row.line_end = text.data() + std::min(text.find('\n'), text.size());
    return row;
  };
  const auto same = [](const detail::PlainRow& a, const detail::PlainRow& b) {
    return a.src == b.src && a.choice == b.choice && a.dst == b.dst && a.probability == b.probability && a.action == b.action &&
           a.line_end == b.line_end;
  };
  RepeatedProbability probability;  // kept across rows, as the reader keeps it
  std::size_t taken = 0;
  constexpr std::size_t rows = 30000;
  for (std::size_t i = 0; i < rows; ++i) {
    const bool nondeterministic = draw.coin();
    std::string text = draw.index(20) == 0 ? blanks() : "";
    text += number() + blanks();
    if (nondeterministic) text += (draw.coin() ? "0" : number()) + blanks();
    text += number() + blanks() + probabilities[draw.index(probabilities.size())];
    if (draw.coin()) text += blanks() + actions[draw.index(actions.size())];
    if (draw.index(6) == 0) text += blanks();
    if (draw.index(10) == 0) text += '\r';
    if (draw.index(10) != 0) text += '\n';
    for (std::size_t more = draw.index(40); more > 0; --more) text += "0123456789 \t\n#a."[draw.index(16)];
    CAPTURE(text);
    const std::optional<detail::PlainRow> expected = checked(text, nondeterministic);
    const char* const begin = text.data();
    detail::PlainRow row;
    if (detail::take_plain_row(begin, begin + text.size(), nondeterministic, probability, row)) {
      ++taken;
      cases.expect(expected && same(row, *expected), i, "the fast path took '{}' as {} {} {} {} '{}'", text, row.src, row.choice,
                   row.dst, row.probability, row.action);
    }
  }
  CHECK(cases.failures() == 0);
  CHECK(taken > rows / 5);
}

// A large DRN file's body is cut in two parts at the first state line after its middle (drn.cpp).
// A single pass reaching that line closes the choice before it, then checks the line's id, then
// whether the state before it had an action: with errors at two of those steps, the earlier step's
// is reported, and an error after the cut names its own line.
TEST_CASE("a large DRN file read in two parts reports the first error in file order at the seam") {
  const Model original = gdcbf::test::large_random_model(2, 11);
  Scratch dir;
  std::ostringstream written;
  write_drn(original, StateLabels{}, written);
  std::vector<std::string> lines;
  {
    std::istringstream in(written.str());
    for (std::string line; std::getline(in, line);) lines.push_back(line);
  }
  REQUIRE(written.str().size() > (1u << 20));
  const std::string path = dir.path("big.drn");
  const auto read_with = [&](const std::vector<std::pair<std::size_t, std::string>>& edits) {
    std::vector<std::string> edited = lines;
    for (const auto& [at, text] : edits) edited[at - 1] = text;
    std::ofstream(path, std::ios::binary) << fmt::format("{}\n", fmt::join(edited, "\n"));
    return test::input_error_of([&] { read_drn(path); });
  };
  CHECK(read_with({}) == "no error");
  // The cut: the first state line after the line holding the body's middle byte (1-based numbers).
  std::size_t body_line = 1, bytes = 0;
  while (lines[body_line - 1] != "@model") bytes += lines[body_line++ - 1].size() + 1;
  bytes += lines[body_line - 1].size() + 1;
  const std::size_t middle_byte = bytes + (written.str().size() - bytes) / 2;
  std::size_t cut = body_line + 1;
  for (std::size_t at = bytes; at + lines[cut - 1].size() < middle_byte;) at += lines[cut++ - 1].size() + 1;
  ++cut;
  while (!lines[cut - 1].starts_with("state ")) ++cut;
  CAPTURE(cut);
  const std::size_t last_transition = cut - 1;  // the last transition line of the choice the cut closes
  std::size_t choice_line = last_transition;
  while (!lines[choice_line - 1].starts_with("\taction")) --choice_line;
  const auto with_probability = [&](std::size_t at, const char* p) {
    return lines[at - 1].substr(0, lines[at - 1].find(':') + 1) + " " + p;
  };
  const std::string sum_error = path + fmt::format(": line {}: the probabilities of this choice sum to ", choice_line);
  const std::string id = lines[cut - 1].substr(6, lines[cut - 1].find(' ', 6) - 6);
  const std::string wrong_id = path + fmt::format(": line {}: state ids must count up from 0 without gaps; expected {}, got 3", cut, id);
  CHECK(read_with({{last_transition, with_probability(last_transition, "1e-3")}}).starts_with(sum_error));
  CHECK(read_with({{cut, "state 3"}}) == wrong_id);
  CHECK(read_with({{last_transition, with_probability(last_transition, "1e-3")}, {cut, "state 3"}}).starts_with(sum_error));
  CHECK(read_with({{cut, "state 3"}, {cut + 3, "\t\t1 : x"}}) == wrong_id);
  CHECK(read_with({{cut + 3, "\t\t1 : x"}}) == path + fmt::format(": line {}: expected the probability (a number), got 'x'", cut + 3));
  CHECK(read_with({{last_transition, with_probability(last_transition, "1e-3")}, {cut + 3, "\t\t1 : x"}}).starts_with(sum_error));
}

namespace {

// What the random-layout tests below draw: small random MDPs, runs of blanks and tabs, and a
// probability's text as the writers print it or with 17 significant digits in exponent form.
Model small_random_model(test::Draw& draw) {
  RandomMdpSpec spec;
  spec.states = 1 + Index(draw.index(12));
  spec.actions = 1 + Index(draw.index(3));
  spec.branching = 1 + Index(draw.index(std::min<std::size_t>(3, spec.states)));
  spec.seed = draw.engine()();
  return random_mdp(spec);
}
std::string random_blanks(test::Draw& draw, std::size_t at_least) {
  std::string b;
  for (std::size_t n = at_least + draw.index(3) * draw.index(2); n > 0; --n) b += draw.coin() ? ' ' : '\t';
  return b;
}
std::string random_probability_text(test::Draw& draw, double p) {
  return draw.coin() ? fmt::format("{}", p) : fmt::format("{:.16e}", p);
}
bool same_transitions(const Model& a, const Model& b) {
  return a.choice_begin == b.choice_begin && a.transition_begin == b.transition_begin && a.successor == b.successor &&
         a.probability == b.probability;
}

// A .tra of `m` with every row laid out at random (as described below); `expected_action` gets the
// name each choice reads back as.
std::string random_layout_tra(test::Draw& draw, const Model& m, std::vector<std::string>& expected_action) {
  const auto blanks = [&] { return random_blanks(draw, 1); };
  const auto maybe_blanks = [&] { return draw.index(4) == 0 ? blanks() : std::string(); };
  std::string text = fmt::format("{} {} {}\n", m.num_states(), m.num_choices(), m.num_transitions());
  expected_action.assign(m.num_choices(), "");
  for (Index s = 0; s < m.num_states(); ++s)
    for (Index c = m.first_choice(s); c < m.end_choice(s); ++c) {
      const Index k = c - m.first_choice(s);
      const bool named = draw.coin();
      expected_action[c] = named ? fmt::format("go_{}", m.choice_action[c]) : unnamed_action(k);
      for (Index t = m.first_transition(c); t < m.end_transition(c); ++t) {
        if (draw.index(8) == 0) text += draw.coin() ? "# a comment\n" : maybe_blanks() + "\n";
        const double p = m.probability[t];
        const std::string probability = random_probability_text(draw, p);
        const bool written = named || (t > m.first_transition(c) && draw.coin());
        const std::string action = written ? blanks() + expected_action[c] : std::string();
        text += fmt::format("{}{}{}{}{}{}{}{}{}{}{}", maybe_blanks(), s, blanks(), c - m.first_choice(s), blanks(),
                            m.successor[t], blanks(), probability, action, maybe_blanks(), draw.index(5) == 0 ? "\r\n" : "\n");
      }
    }
  if (draw.coin()) text.pop_back();  // no newline after the last row
  return text;
}

}  // namespace

// The parser reads plain rows straight from the text and hands every other line to the checked line
// reader; both must give the same model. Random models, each row laid out at random: blanks or tabs,
// one or several, leading and trailing; `\r\n` endings; comment and empty lines between rows; choices
// named on every row, or left unnamed (the reader names choice k a<k>; later rows may then repeat
// that name or leave it out); probabilities as the writer prints them or with 17 significant digits
// in exponent form.
TEST_CASE("PRISM rows in any layout the format allows read as the same model") {
  const std::uint64_t seed = 20261218;
  test::Draw draw(seed);
  test::Cases cases("PRISM rows in random layouts", seed);
  for (std::size_t i = 0; i < 200; ++i) {
    const Model m = small_random_model(draw);
    std::vector<std::string> expected_action;
    const std::string text = random_layout_tra(draw, m, expected_action);
    LabelledModel read;
    try {
      read = parse_prism_explicit(PrismTexts{"r.tra", text, {}, {}, {}, {}});
    } catch (const InputError& e) {
      cases.expect(false, i, "refused: {}\n{}", e.what(), text);
      continue;
    }
    const Model& r = read.model;
    bool same = same_transitions(r, m);
    for (Index c = 0; same && c < m.num_choices(); ++c) same = r.action_name(c) == expected_action[c];
    cases.expect(same, i, "a different model from\n{}", text);
  }
}

// Large .tra files are parsed as they are read, in pieces that end at line ends, in two parts: from
// the rows' first line, and from the first state after their middle (tra_rows.cpp). Whatever the
// piece size (down to a byte, so that every line outgrows its piece), the model, and the first error
// of a damaged file with its line, must be those of the whole text parsed at once in one part. Random
// layouts as above, a third of them with one line damaged at random; half with a .sta, read in pieces
// too.
TEST_CASE("a .tra read in pieces of any size and in two parts reads as the whole text does") {
  const std::uint64_t seed = 20261220;
  test::Draw draw(seed);
  test::Cases cases("PRISM .tra in random pieces", seed);
  Scratch dir;
  const std::string path = dir.path("pieces.tra"), sta_path = dir.path("pieces.sta");
  const auto outcome = [](const auto& read) {
    try {
      const Model m = read().model;
      if (std::string refused = refused_by_validate(m); !refused.empty()) return refused;
      std::vector<std::string> actions, names;
      for (Index c = 0; c < m.num_choices(); ++c) actions.push_back(m.action_name(c));
      for (Index s = 0; s < m.num_states(); ++s) names.push_back(m.state_names[s]);
      return fmt::format("{} | {} | {} | {} | {} | {}", fmt::join(m.choice_begin, " "), fmt::join(m.transition_begin, " "),
                         fmt::join(m.successor, " "), fmt::join(m.probability, " "), fmt::join(actions, " "),
                         fmt::join(names, " "));
    } catch (const InputError& e) {
      return std::string("error: ") + e.what();
    }
  };
  // A damage is one of these lines, or a copy of another line of the file (a row repeated, or out of
  // order: a choice's sum, or the rows' order, broken where a part starts or ends).
  const std::vector<std::string> damages = {"1 0 x 0.5", "0 0 1 1.5", "0 0 1 0.5 a b", "", "# late comment", "7 0 0 0.25", "copy"};
  for (std::size_t i = 0; i < 400; ++i) {
    const Model m = small_random_model(draw);
    std::vector<std::string> expected_action;
    std::string text = random_layout_tra(draw, m, expected_action);
    if (draw.index(3) == 0) {  // one line (not the header) replaced
      std::vector<std::string> lines;
      for (std::size_t at = 0; at <= text.size();) {
        const std::size_t end = std::min(text.find('\n', at), text.size());
        lines.push_back(text.substr(at, end - at));
        at = end + 1;
      }
      if (lines.size() > 1) {
        const std::string& damage = damages[draw.index(damages.size())];
        lines[1 + draw.index(lines.size() - 1)] = damage == "copy" ? lines[1 + draw.index(lines.size() - 1)] : damage;
      }
      text = fmt::format("{}", fmt::join(lines, "\n"));
    }
    { std::ofstream(path, std::ios::binary) << text; }
    // Half the models come with a .sta, its states in random order, now and then one listed twice,
    // left out or without values.
    std::optional<std::string> sta;
    if (draw.coin()) {
      std::vector<Index> order(m.num_states());
      std::iota(order.begin(), order.end(), Index(0));
      std::shuffle(order.begin(), order.end(), draw.engine());
      sta = "(x,k)\n";
      for (const Index s : order) *sta += draw.index(30) == 0 ? "" : fmt::format("{}:({},{})\n", s, s, draw.index(9));
      if (draw.index(10) == 0) *sta += fmt::format("{}:\n", order.front());
    }
    if (sta) std::ofstream(sta_path, std::ios::binary) << *sta;
    else fs::remove(sta_path);
    const auto sta_text = sta ? std::optional<std::string_view>(*sta) : std::nullopt;
    const std::string whole = outcome([&] { return parse_prism_explicit(PrismTexts{path, text, sta_text, {}, {}, {}}); });
    const std::size_t piece = draw.coin() ? 1 + draw.index(8) : 1 + draw.index(200);
    const std::string pieces = outcome([&] { return detail::read_prism_explicit(path, piece, 0); });
    cases.expect(pieces == whole, i, "pieces of {} bytes: {}\nwhole text: {}\nfrom\n{}", piece, pieces, whole, text);
    cases.expect(!whole.starts_with(refused_by_validate_prefix), i, "{}\nfrom\n{}", whole, text);
  }
}

// The DRN reader parses plain transition lines (`target : probability`) straight from the text and
// hands every other layout to the checked path; both must give the same model. Random models written
// by write_drn, each transition line then laid out at random: blanks or tabs around the colon or none,
// indentation of any width, trailing blanks, `\r\n`, probabilities as written or in exponent form.
TEST_CASE("DRN transition lines in any layout read as the same model") {
  const std::uint64_t seed = 20261218;
  test::Draw draw(seed);
  test::Cases cases("DRN transitions in random layouts", seed);
  for (std::size_t i = 0; i < 200; ++i) {
    const Model m = small_random_model(draw);
    std::ostringstream written;
    write_drn(m, StateLabels{}, written);
    const auto blanks = [&](std::size_t at_least) { return random_blanks(draw, at_least); };
    std::string text;
    std::istringstream in(written.str());
    for (std::string line; std::getline(in, line);) {
      const auto colon = line.find(" : ");
      if (colon != std::string::npos && line.starts_with("\t\t")) {
        const std::string target = line.substr(2, colon - 2);
        double p = 0.0;
        std::from_chars(line.data() + colon + 3, line.data() + line.size(), p);
        const std::string probability = random_probability_text(draw, p);
        line = fmt::format("{}{}{}:{}{}{}", blanks(0), target, blanks(0), blanks(0), probability, draw.index(4) == 0 ? blanks(1) : "");
      }
      text += line + (draw.index(5) == 0 ? "\r\n" : "\n");
    }
    LabelledModel read;
    try {
      read = parse_drn(text, "r.drn");
    } catch (const InputError& e) {
      cases.expect(false, i, "refused: {}\n{}", e.what(), text);
      continue;
    }
    cases.expect(same_transitions(read.model, m), i, "a different model from\n{}", text);
  }
}

// A DRN file of 1 MiB or more is parsed as it is read, in pieces of whole lines, its body in two parts
// from the first state line after its middle (drn.cpp). Whatever the piece size, the model (names
// from valuations, labels, their states and rewards included), and the first error of a damaged file
// with its line, must be those of the whole text parsed at once in one part. Random models as
// write_drn writes them, with a valuation under most state lines and labels on some, a third of them
// with one line damaged.
TEST_CASE("a DRN file read in pieces of any size and in two parts reads as the whole text does") {
  const std::uint64_t seed = 20261220;
  test::Draw draw(seed);
  test::Cases cases("DRN in random pieces", seed);
  Scratch dir;
  const std::string path = dir.path("pieces.drn");
  const auto outcome = [](const auto& read) {
    try {
      const LabelledModel loaded = read();
      const Model& m = loaded.model;
      if (std::string refused = refused_by_validate(m); !refused.empty()) return refused;
      std::vector<std::string> actions, names;
      for (Index c = 0; c < m.num_choices(); ++c) actions.push_back(m.action_name(c));
      for (Index s = 0; s < m.num_states(); ++s) names.push_back(m.state_names[s]);
      std::string label_states;
      for (const auto& members : loaded.labels.states) label_states += fmt::format("[{}]", fmt::join(members, " "));
      return fmt::format("{} | {} | {} | {} | {} | {} | {} | {} | {} | {}", fmt::join(m.choice_begin, " "),
                         fmt::join(m.transition_begin, " "), fmt::join(m.successor, " "), fmt::join(m.probability, " "),
                         fmt::join(m.reward, " "), fmt::join(actions, " "), fmt::join(names, " "),
                         fmt::join(loaded.labels.names, " "), label_states, fmt::join(m.initial, " "));
    } catch (const InputError& e) {
      return std::string("error: ") + e.what();
    }
  };
  // A damage is one of these lines or a copy of another line of the file (a state line repeated or out
  // of order, a transition added to a choice, an action moved: the seam between the parts broken).
  const std::vector<std::string> damages = {"\t\t1 : x", "\t\t9 : 0.5", "state 7", "\taction", "// late", "", "@model", "copy"};
  for (std::size_t i = 0; i < 400; ++i) {
    const Model m = small_random_model(draw);
    StateLabels labels;
    add_unsafe_label(m, labels, "unsafe");
    std::ostringstream written;
    write_drn(m, labels, written);
    const bool all_valued = draw.coin();
    std::vector<std::string> lines;
    {
      std::istringstream in(written.str());
      for (std::string line; std::getline(in, line);) {
        lines.push_back(line);
        if (line.starts_with("state ") && (all_valued || draw.index(10) != 0))
          lines.push_back(fmt::format("//[x={}]", line.substr(6, line.find(' ', 6) - 6)));
      }
    }
    if (draw.index(3) == 0) {
      const std::string& damage = damages[draw.index(damages.size())];
      lines[draw.index(lines.size())] = damage == "copy" ? lines[draw.index(lines.size())] : damage;
    }
    // Labels on some states, one of them quoted, so that the parts meet labels of their own.
    for (std::string& line : lines)
      if (line.starts_with("state ") && draw.index(4) == 0) line += draw.coin() ? " goal" : " \"far away\"";
    std::string text;
    for (const std::string& line : lines) text += line + (draw.index(6) == 0 ? "\r\n" : "\n");
    if (draw.coin()) text.pop_back();
    { std::ofstream(path, std::ios::binary) << text; }
    const std::string whole = outcome([&] { return parse_drn(text, path); });
    const std::size_t piece = draw.coin() ? 1 + draw.index(8) : 1 + draw.index(300);
    const std::string pieces = outcome([&] { return detail::read_drn(path, piece, 0); });
    cases.expect(pieces == whole, i, "pieces of {} bytes: {}\nwhole text: {}\nfrom\n{}", piece, pieces, whole, text);
    cases.expect(!whole.starts_with(refused_by_validate_prefix), i, "{}\nfrom\n{}", whole, text);
  }
}
