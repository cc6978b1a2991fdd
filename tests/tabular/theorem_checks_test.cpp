// The verdicts of proofs/README.md, asserted: every counterexample file reproduces its failure, every
// statement marked as holding holds on seeded generated models for each mixing function, every derived
// condition is never met where its statement fails, and the checks do catch planted failures.
#include "support/property.hpp"

#include "gdcbf/tabular/audit.hpp"
#include "gdcbf/tabular/generators.hpp"
#include "gdcbf/core/input_error.hpp"
#include "gdcbf/tabular/model_builder.hpp"
#include "gdcbf/tabular/mdp_json.hpp"
#include "gdcbf/tabular/theorem_checks.hpp"

#include <doctest/doctest.h>
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>

using namespace gdcbf;
using namespace gdcbf::tabular;

namespace {

const Check& find(const std::vector<Check>& checks, std::string_view id) {
  for (const auto& c : checks)
    if (c.id == id) return c;
  FAIL("no check " << id);
  return checks.front();
}

Verdict verdict_of(const Model& m, const BuiltinPsi& psi, std::string_view id, const VerifyOptions& options = {}) {
  return find(verify_psi(m, psi, options), id).verdict;
}

BuiltinPsi psi_named(const std::string& name, double gamma) { return make_builtin_psi(*parse_psi_kind(name), gamma); }

// Statements that hold for every built-in mixing function, and those that hold for some (proofs/README.md).
const std::set<std::string> holds_for_all{"a", "b", "c", "d2", "g2", "g3", "h2", "i1", "i2"};
const std::map<std::string, std::set<std::string>> holds_for{
    {"maximum", {"d", "e", "f1", "f2", "h3", "i3"}}, {"smooth", {"d"}}, {"additive", {}}};

}  // namespace

TEST_CASE("every counterexample in proofs/counterexamples reproduces its failure") {
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(GDCBF_SOURCE_DIR "/proofs/counterexamples")) {
    const std::string stem = entry.path().stem().string();
    const auto dash = stem.find('-');
    REQUIRE(dash != std::string::npos);
    const std::string id = stem.substr(0, dash), psi = stem.substr(dash + 1);
    const Model m = read_mdp_json(entry.path().string());
    const Check check = find(verify_psi(m, psi_named(psi, m.gamma), {}), id);
    INFO(entry.path().string() << ": " << check.measure << " / " << check.witness);
    CHECK(check.verdict == Verdict::fails);
    CHECK_FALSE(check.witness.empty());
    ++files;
  }
  CHECK(files >= 10);
}

TEST_CASE("the statements marked as holding hold on 300 generated models for every mixing function") {
  const std::uint64_t seed = 20261212;
  test::Cases cases("verdicts of proofs/README.md", seed);
  for (std::size_t i = 0; i < 300; ++i) {
    const AuditCase c = make_audit_case(seed, i);
    for (const char* name : {"maximum", "smooth", "additive"}) {
      for (const Check& check : verify_psi(c.model, psi_named(name, c.model.gamma), AuditOptions::audit_verify_options())) {
        const bool marked = holds_for_all.count(check.id) > 0 || holds_for.at(name).count(check.id) > 0;
        if (marked)
          cases.expect(check.verdict == Verdict::holds || check.verdict == Verdict::not_applicable, i,
                       "{} {} on {}: {} ({}; {})", check.id, name, c.spec, to_string(check.verdict), check.measure, check.witness);
        // A derived condition is sufficient: met means the statement holds.
        if (check.condition && *check.condition)
          cases.expect(check.verdict != Verdict::fails, i, "{} {} on {}: condition '{}' met but the statement fails ({})",
                       check.id, name, c.spec, check.condition_text, check.witness);
        cases.expect(check.verdict != Verdict::undecided, i, "{} {} on {}: undecided ({})", check.id, name, c.spec,
                     check.witness);
      }
    }
  }
  CHECK(cases.failures() == 0);
}

// The chute of n cells, gamma 0.9, M = 1: the pair (c0, forward) is n-1 steps from an unavoidable
// violation, and smooth sees a violation coming only while 0.9^k * 2 > 1, i.e. k <= 6:
//   c0 <-> stay,  c0 -forward-> c1 -> c2 -> ... -> c(n-1) = hazard (absorbing)
TEST_CASE("smooth maximality on the chute fails exactly beyond its horizon log 2 / log(1/0.9) = 6.6 steps") {
  for (std::uint32_t n = 2; n <= 12; ++n) {
    const Model m = chute(n, 0.9);
    const bool beyond = n - 1 >= 7;
    INFO("chute of " << n << " cells");
    CHECK((verdict_of(m, Smooth{0.9}, "f1") == Verdict::fails) == beyond);
    // With the hazard absorbing, the additive Q* is -(1 - g^k)/(1 - g) + g^k M/(1 - g): the same horizon.
    CHECK((verdict_of(m, Additive{0.9}, "f1") == Verdict::fails) == beyond);
    CHECK(verdict_of(m, Maximum{0.9}, "f1") == Verdict::holds);
  }
}

TEST_CASE("the additive maximality condition is sufficient: met with a large cost scale, and then it holds") {
  // One violation, then safety for ever: the unsafe pair has Q* = M - g/(1-g) for additive.
  ModelBuilder b("one-violation", 0.9);
  b.add_state("s0", true);
  b.add_choice("risky", 0.0, 1.0);
  b.add_successor(1, 1.0);
  b.add_choice("careful", 0.0, 0.0);
  b.add_successor(1, 1.0);
  b.add_state("s1");
  b.add_choice("stay", 0.0, 0.0);
  b.add_successor(1, 1.0);
  const Model base = b.finish();
  // h+ = M, h- = -1, K = 0: condition M + 1 > 1/(1-g) = 10, i.e. M > 9.
  for (const double m : {1.0, 8.0, 8.9, 9.1, 10.0, 25.0}) {
    const Model model = with_cost_scale(base, m);
    const Check check = find(verify_psi(model, Additive{0.9}, {}), "f1");
    INFO("M = " << m << ": " << check.measure << "; " << check.condition_text);
    CHECK(check.condition == (m > 9.0));
    CHECK((check.verdict == Verdict::holds) == (m > 9.0));
  }
}

TEST_CASE("A.4: the undiscounted closed form is wrong for the maximum, its sign is right, the discounted form is exact") {
  const Model m = chute(10, 0.9);
  const auto checks = verify_psi(m, Maximum{0.9}, {});
  CHECK(find(checks, "h1").verdict == Verdict::fails);
  CHECK(find(checks, "h2").verdict == Verdict::holds);
  CHECK(find(checks, "h3").verdict == Verdict::holds);
  CHECK(find(verify_psi(m, Smooth{0.9}, {}), "h1").verdict == Verdict::not_applicable);
}

TEST_CASE("the checks catch the public code's undiscounted maximum: no contraction, many fixed points") {
  const Model m = random_mdp({.states = 6, .actions = 2, .branching = 2, .unsafe = 0.3, .seed = 3, .gamma = 0.99});
  VerifyOptions options;
  options.public_code = true;
  const auto checks = verify_psi(m, make_public_code_psi(PsiKind::maximum, 0.99), options);
  CHECK(find(checks, "a").verdict == Verdict::fails);
  CHECK(find(checks, "a").value == doctest::Approx(1.0).epsilon(1e-9));
  CHECK(find(checks, "b").verdict == Verdict::fails);
  // Its maximality survives: positive h stays positive without the discount too.
  CHECK(find(checks, "f1").verdict == Verdict::holds);
}

TEST_CASE("the lambda set of Eq. 6 is all of (0, 1] for the maximum and an interval or nothing otherwise") {
  const Model m = with_cost_scale(grid_world({{"S..", ".H.", "..G"}, 0.2, 0.9}), 1.0);
  const Check maximum = find(verify_psi(m, Maximum{0.9}, {}), "e");
  CHECK(maximum.verdict == Verdict::holds);
  CHECK(maximum.value == 0.0);  // 0 stands for "every lambda"
  for (const Check& c : {find(verify_psi(m, Smooth{0.9}, {}), "e"), find(verify_psi(m, Additive{0.9}, {}), "e")}) {
    INFO(c.psi << ": " << c.measure);
    if (c.verdict == Verdict::holds) CHECK((c.value >= 0.0 && c.value <= 1.0));
    else CHECK(std::isnan(c.value));
  }
}

TEST_CASE("verify is deterministic and the audit does not depend on the thread count") {
  const Model m = random_mdp({.states = 8, .actions = 2, .branching = 3, .unsafe = 0.3, .seed = 11, .gamma = 0.9});
  const auto first = verify_model(m), second = verify_model(m);
  REQUIRE(first.size() == second.size());
  for (std::size_t k = 0; k < first.size(); ++k) {
    CHECK(first[k].measure == second[k].measure);
    CHECK(first[k].witness == second[k].witness);
  }
  AuditOptions options;
  options.cases = 60;
  options.threads = 1;
  const AuditResult one = run_audit(options);
  options.threads = 2;
  const AuditResult two = run_audit(options);
  REQUIRE(one.cells.size() == two.cells.size());
  for (std::size_t k = 0; k < one.cells.size(); ++k) {
    CHECK(one.cells[k].holds == two.cells[k].holds);
    CHECK(one.cells[k].fails == two.cells[k].fails);
    CHECK((one.cells[k].smallest ? one.cells[k].smallest->index : 0) == (two.cells[k].smallest ? two.cells[k].smallest->index : 0));
  }
}

TEST_CASE("verify rejects a gamma outside (0, 1)") {
  VerifyOptions options;
  options.gammas = {1.0};
  CHECK_THROWS_WITH_AS(verify_model(chute(3), options), doctest::Contains("gamma must be in (0, 1)"), InputError);
}
