#include "gdcbf/tabular/generators.hpp"

#include "gdcbf/core/input_error.hpp"
#include "gdcbf/tabular/model_builder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <charconv>
#include <limits>
#include <map>
#include <random>
#include <string_view>

namespace gdcbf::tabular {
namespace {

constexpr Index no_state = std::numeric_limits<Index>::max();

// "gen:NAME[:POSITIONAL][:key=value]..."
struct Spec {
  std::string text;
  std::string generator;
  std::vector<std::string> positional;
  std::map<std::string, std::string> parameters;

  explicit Spec(const std::string& spec_text) : text(spec_text) {
    std::string_view rest(text);
    rest.remove_prefix(4);
    bool first = true;
    while (true) {
      const auto colon = rest.find(':');
      const std::string_view piece = rest.substr(0, colon);
      const auto eq = piece.find('=');
      if (first) {
        generator = std::string(piece);
      } else if (eq == std::string_view::npos && parameters.empty()) {
        positional.emplace_back(piece);
      } else {
        if (eq == 0 || eq == std::string_view::npos)
          throw InputError(text, std::string(piece), "expected key=value after the positional fields");
        parameters[std::string(piece.substr(0, eq))] = std::string(piece.substr(eq + 1));
      }
      first = false;
      if (colon == std::string_view::npos) break;
      rest.remove_prefix(colon + 1);
    }
  }

  template <class T>
  T parse_number(const std::string& where, const std::string& s) const {
    T value{};
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (ec != std::errc() || end != s.data() + s.size())
      throw InputError(text, where, fmt::format("expected a number, got \"{}\"", s));
    return value;
  }

  template <class T>
  T take(const std::string& key, T fallback) {
    const auto it = parameters.find(key);
    if (it == parameters.end()) return fallback;
    const T value = parse_number<T>(key, it->second);
    parameters.erase(it);
    return value;
  }

  double take_probability(const std::string& key, double fallback) {
    const double p = take<double>(key, fallback);
    if (!(p >= 0 && p <= 1)) throw InputError(text, key, fmt::format("must lie in [0, 1], got {}", p));
    return p;
  }

  double take_gamma() {
    const double g = take<double>("gamma", 0.99);
    if (!(g > 0 && g < 1)) throw InputError(text, "gamma", fmt::format("must lie in (0, 1), got {}", g));
    return g;
  }

  void expect_positional(std::size_t count, const char* usage) const {
    if (positional.size() != count) throw InputError(text, "", fmt::format("expected gen:{}", usage));
  }

  void finish() const {
    if (!parameters.empty())
      throw InputError(text, parameters.begin()->first, fmt::format("unknown parameter of gen:{}", generator));
  }
};

}  // namespace

Model leakage_example(double gamma) {
  ModelBuilder b("leakage", gamma);
  constexpr Index safe_region = 1, risky_region = 2;
  b.add_state("s0", true);
  b.add_choice("a_s", 0.5, 0.0);
  b.add_successor(safe_region, 1.0);
  b.add_choice("a_u", 1.0, 0.0);
  b.add_successor(risky_region, 1.0);
  b.add_state("safe_region");
  b.add_choice("stay", 0.5, 0.0);
  b.add_successor(safe_region, 1.0);
  b.add_state("risky_region");
  b.add_choice("stay", 2.0, 1.0);
  b.add_successor(risky_region, 1.0);
  return b.finish("gen:leakage");
}

GridSpec parse_grid_map(const std::string& text, const std::string& source) {
  GridSpec spec;
  std::size_t line = 0, start = 0;
  while (start <= text.size()) {
    auto end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string row = text.substr(start, end - start);
    if (!row.empty() && row.back() == '\r') row.pop_back();
    ++line;
    start = end + 1;
    if (row.empty()) continue;
    // Settings before the map: `slip = P`, `gamma = G`.
    if (const auto eq = row.find('='); eq != std::string::npos && spec.rows.empty()) {
      const auto trim = [](std::string t) {
        t.erase(0, t.find_first_not_of(" \t"));
        t.erase(t.find_last_not_of(" \t") + 1);
        return t;
      };
      const std::string key = trim(row.substr(0, eq)), text_value = trim(row.substr(eq + 1));
      double value = 0;
      const auto [ptr, ec] = std::from_chars(text_value.data(), text_value.data() + text_value.size(), value);
      if (ec != std::errc() || ptr != text_value.data() + text_value.size())
        throw InputError(source, fmt::format("line {}", line), fmt::format("'{}' is not a number", text_value));
      if (key == "slip" && value >= 0 && value <= 1) spec.slip = value;
      else if (key == "gamma" && value > 0 && value < 1) spec.gamma = value;
      else throw InputError(source, fmt::format("line {}", line),
                            fmt::format("unknown setting '{}' or value out of range (slip in [0, 1], gamma in (0, 1))", key));
      continue;
    }
    for (std::size_t col = 0; col < row.size(); ++col)
      if (std::string_view("#HGS.").find(row[col]) == std::string_view::npos)
        throw InputError(source, fmt::format("line {}, column {}", line, col + 1),
                         fmt::format("unknown map character '{}' (expected # H G S .)", row[col]));
    if (!spec.rows.empty() && row.size() != spec.rows.front().size())
      throw InputError(source, fmt::format("line {}", line),
                       fmt::format("row has {} cells, the first row {}", row.size(), spec.rows.front().size()));
    spec.rows.push_back(std::move(row));
  }
  if (spec.rows.empty()) throw InputError(source, "", "the map is empty");
  return spec;
}

GridSpec random_grid_spec(std::uint32_t width, std::uint32_t height, double hazards, double walls, std::uint64_t seed) {
  GridSpec spec;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  spec.rows.assign(height, std::string(width, '.'));
  for (std::uint32_t y = 0; y < height; ++y)
    for (std::uint32_t x = 0; x < width; ++x) {
      const double a = u(rng), b = u(rng);
      spec.rows[y][x] = a < walls ? '#' : (b < hazards ? 'H' : '.');
    }
  spec.rows[0][0] = 'S';
  spec.rows[height - 1][width - 1] = 'G';
  return spec;
}

Model grid_world(const GridSpec& spec) {
  const std::size_t height = spec.rows.size(), width = height ? spec.rows[0].size() : 0;
  std::vector<Index> state_of_cell(width * height, no_state);
  Index n = 0;
  for (std::size_t y = 0; y < height; ++y)
    for (std::size_t x = 0; x < width; ++x)
      if (spec.rows[y][x] != '#') state_of_cell[y * width + x] = n++;
  if (n == 0) throw InputError(spec.name, "", "the map has no free cells");
  ModelBuilder b(spec.name, spec.gamma);
  b.reserve(n, std::size_t(n) * 4, std::size_t(n) * 16);
  static constexpr int dx[4] = {0, 0, -1, 1}, dy[4] = {-1, 1, 0, 0};
  static constexpr const char* names[4] = {"up", "down", "left", "right"};
  std::vector<std::array<float, 2>> position;
  position.reserve(n);
  for (std::size_t y = 0; y < height; ++y)
    for (std::size_t x = 0; x < width; ++x) {
      const char cell = spec.rows[y][x];
      if (cell == '#') continue;
      const Index s = state_of_cell[y * width + x];
      b.add_state(fmt::format("x{}y{}", x, y), cell == 'S');
      position.push_back({float(x), float(y)});
      if (cell == 'G') {
        b.add_choice("stay", 1.0, 0.0);
        b.add_successor(s, 1.0);
        continue;
      }
      const double cost = cell == 'H' ? 1.0 : 0.0;
      const auto target = [&](int d) {
        const long nx = long(x) + dx[d], ny = long(y) + dy[d];
        if (nx < 0 || ny < 0 || nx >= long(width) || ny >= long(height)) return s;
        const Index t = state_of_cell[std::size_t(ny) * width + std::size_t(nx)];
        return t == no_state ? s : t;
      };
      for (int a = 0; a < 4; ++a) {
        b.add_choice(names[a], 0.0, cost);
        // Merge equal outcomes so each successor appears once, in a fixed order.
        std::array<std::pair<Index, double>, 4> outcomes{};
        int k = 0;
        for (int d = 0; d < 4; ++d) {
          const double p = d == a ? 1.0 - spec.slip : spec.slip / 3.0;
          if (p <= 0.0) continue;
          const Index t = target(d);
          int j = 0;
          while (j < k && outcomes[j].first != t) ++j;
          if (j == k) outcomes[k++] = {t, 0.0};
          outcomes[j].second += p;
        }
        for (int j = 0; j < k; ++j) b.add_successor(outcomes[j].first, outcomes[j].second);
      }
    }
  Model m = b.finish(spec.name);
  m.position = std::move(position);
  return m;
}

namespace {

// Cells c0 .. c(n-1) in a row, the last an absorbing hazard (cost 1); `moves(builder, i)` adds the
// choices of every other cell.
template <class Moves>
Model row_of_cells(const char* generator, std::string name, std::uint32_t n, double gamma, Moves&& moves) {
  if (n < 2) throw InputError(generator, "", "needs at least 2 cells");
  ModelBuilder b(std::move(name), gamma);
  for (Index i = 0; i < n; ++i) {
    b.add_state(fmt::format("c{}", i), i == 0);
    if (i + 1 == n) {
      b.add_choice("stay", 0.0, 1.0);
      b.add_successor(i, 1.0);
    } else {
      moves(b, i);
    }
  }
  Model m = b.finish(generator);
  for (Index i = 0; i < n; ++i) m.position.push_back({float(i), 0.0f});
  return m;
}

}  // namespace

Model corridor(std::uint32_t n, double slip, double gamma) {
  return row_of_cells("gen:corridor", fmt::format("corridor{}", n), n, gamma, [slip](ModelBuilder& b, Index i) {
    const Index left = i == 0 ? 0 : i - 1, right = i + 1;
    b.add_choice("left", 0.0, 0.0);
    if (slip > 0 && left != i) b.add_successor(i, slip);
    b.add_successor(left, left == i ? 1.0 : 1.0 - slip);
    // Moving right earns a little, so a reward critic is drawn toward the hazard.
    b.add_choice("right", 1.0, 0.0);
    if (slip > 0) b.add_successor(i, slip);
    b.add_successor(right, 1.0 - slip);
  });
}

Model chute(std::uint32_t n, double gamma) {
  return row_of_cells("gen:chute", fmt::format("chute{}", n), n, gamma, [](ModelBuilder& b, Index i) {
    if (i == 0) {
      b.add_choice("stay", 0.0, 0.0);
      b.add_successor(0, 1.0);
    }
    b.add_choice("forward", 1.0, 0.0);
    b.add_successor(i + 1, 1.0);
  });
}

Model random_mdp(const RandomMdpSpec& spec) {
  if (spec.states == 0 || spec.actions == 0 || spec.branching == 0 || spec.branching > spec.states)
    throw InputError("gen:random", "", "need states >= 1, actions >= 1 and 1 <= branching <= states");
  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<Index> pick(0, spec.states - 1);
  ModelBuilder b(fmt::format("random{}", spec.states), spec.gamma);
  b.reserve(spec.states, std::size_t(spec.states) * spec.actions, std::size_t(spec.states) * spec.actions * spec.branching);
  std::vector<Index> targets;
  std::vector<double> weights;
  for (Index s = 0; s < spec.states; ++s) {
    b.add_state("", s == 0);
    for (Index a = 0; a < spec.actions; ++a) {
      const double cost = u(rng) < spec.unsafe ? 1.0 : 0.0;
      b.add_choice(fmt::format("a{}", a), u(rng), cost);
      targets.clear();
      while (targets.size() < spec.branching) {
        const Index t = pick(rng);
        if (std::find(targets.begin(), targets.end(), t) == targets.end()) targets.push_back(t);
      }
      weights.resize(targets.size());
      double total = 0;
      // skew > 0 draws weights u^skew, so that some successors are rare (probabilities down to ~1e-4).
      for (double& w : weights) total += (w = spec.skew > 0 ? 1e-4 + std::pow(u(rng), spec.skew) : 0.05 + u(rng));
      for (std::size_t k = 0; k < targets.size(); ++k) b.add_successor(targets[k], weights[k] / total);
    }
  }
  return b.finish("gen:random");
}

bool is_generator_spec(const std::string& text) { return text.rfind("gen:", 0) == 0; }

std::vector<std::string> generator_names() { return {"leakage", "grid", "corridor", "chute", "double-integrator", "random"}; }

Model generate(const std::string& text) {
  Spec spec(text);
  if (spec.generator == "leakage") {
    spec.expect_positional(0, "leakage[:gamma=G]");
    const double gamma = spec.take_gamma();
    spec.finish();
    return leakage_example(gamma);
  }
  if (spec.generator == "grid") {
    spec.expect_positional(1, "grid:WxH[:slip=P][:hazards=F][:walls=F][:seed=S][:gamma=G]");
    const std::string& size = spec.positional[0];
    const auto x = size.find('x');
    if (x == std::string::npos) throw InputError(text, size, "expected WIDTHxHEIGHT, e.g. 10x10");
    const auto width = spec.parse_number<std::uint32_t>(size, size.substr(0, x));
    const auto height = spec.parse_number<std::uint32_t>(size, size.substr(x + 1));
    if (width == 0 || height == 0 || std::uint64_t(width) * height > 100'000'000ull)
      throw InputError(text, size, "the grid must have between 1 and 1e8 cells");
    const double slip = spec.take_probability("slip", 0.0);
    const double hazards = spec.take_probability("hazards", 0.1);
    const double walls = spec.take_probability("walls", 0.0);
    const auto seed = spec.take<std::uint64_t>("seed", 1);
    const double gamma = spec.take_gamma();
    spec.finish();
    const double cells = double(width) * height;
    check_model_size(cells, 4 * cells, (slip > 0 ? 16 : 4) * cells, text, size);
    GridSpec grid = random_grid_spec(width, height, hazards, walls, seed);
    grid.slip = slip;
    grid.gamma = gamma;
    grid.name = fmt::format("grid{}x{}", width, height);
    return grid_world(grid);
  }
  if (spec.generator == "corridor") {
    spec.expect_positional(1, "corridor:N[:slip=P][:gamma=G]");
    const auto n = spec.parse_number<std::uint32_t>("N", spec.positional[0]);
    const double slip = spec.take_probability("slip", 0.0);
    const double gamma = spec.take_gamma();
    spec.finish();
    check_model_size(double(n) + 2, 3 * (double(n) + 2), 9 * (double(n) + 2), text, "N");
    return corridor(n, slip, gamma);
  }
  if (spec.generator == "chute") {
    spec.expect_positional(1, "chute:N[:gamma=G]");
    const auto n = spec.parse_number<std::uint32_t>("N", spec.positional[0]);
    const double gamma = spec.take_gamma();
    spec.finish();
    check_model_size(double(n) + 2, 2 * (double(n) + 2), 2 * (double(n) + 2), text, "N");
    return chute(n, gamma);
  }
  if (spec.generator == "double-integrator") {
    spec.expect_positional(1, "double-integrator:PxV[:dt=D][:force=F][:limit=L][:gamma=G]");
    const std::string& size = spec.positional[0];
    const auto x = size.find('x');
    if (x == std::string::npos) throw InputError(text, size, "expected PxV cells, e.g. 81x81");
    DoubleIntegratorGridSpec g;
    g.p_cells = spec.parse_number<std::uint32_t>(size, size.substr(0, x));
    g.v_cells = spec.parse_number<std::uint32_t>(size, size.substr(x + 1));
    if (std::uint64_t(g.p_cells) * g.v_cells > 10'000'000ull) throw InputError(text, size, "at most 1e7 cells");
    g.dynamics.dt = spec.take<double>("dt", g.dynamics.dt);
    g.dynamics.max_force = spec.take<double>("force", g.dynamics.max_force);
    g.dynamics.position_limit = spec.take<double>("limit", g.dynamics.position_limit);
    g.gamma = spec.take_gamma();
    spec.finish();
    const double cells = double(g.p_cells) * g.v_cells + 1;
    check_model_size(cells, 3 * cells, 3 * 6 * cells, text, size);
    return double_integrator_grid(g);
  }
  if (spec.generator == "dubins") {
    spec.expect_positional(1, "dubins:XxY[:bins=B][:speed=V][:dt=D][:room=R][:radius=P][:gamma=G]");
    const std::string& size = spec.positional[0];
    const auto x = size.find('x');
    if (x == std::string::npos) throw InputError(text, size, "expected XxY cells, e.g. 64x64");
    DubinsGridSpec g;
    g.x_cells = spec.parse_number<std::uint32_t>(size, size.substr(0, x));
    g.y_cells = spec.parse_number<std::uint32_t>(size, size.substr(x + 1));
    g.dynamics.heading_bins = spec.take<int>("bins", g.dynamics.heading_bins);
    g.dynamics.speed = spec.take<double>("speed", g.dynamics.speed);
    g.dynamics.dt = spec.take<double>("dt", g.dynamics.dt);
    g.dynamics.room = spec.take<double>("room", g.dynamics.room);
    g.dynamics.pillar_radius = spec.take<double>("radius", g.dynamics.pillar_radius);
    g.gamma = spec.take_gamma();
    spec.finish();
    if (g.dynamics.heading_bins < 3 || g.dynamics.heading_bins > 4096) throw InputError(text, "bins", "3 to 4096 heading bins");
    if (double(g.x_cells) * g.y_cells * g.dynamics.heading_bins > 1e7) throw InputError(text, size, "at most 1e7 cells");
    const double cells = double(g.cells()) + 1;
    check_model_size(cells, 3 * cells, 3 * 9 * cells, text, size);
    return dubins_grid(g);
  }
  if (spec.generator == "random") {
    spec.expect_positional(1, "random:N[:actions=A][:branching=B][:unsafe=F][:skew=K][:seed=S][:gamma=G]");
    RandomMdpSpec r;
    r.states = spec.parse_number<std::uint32_t>("N", spec.positional[0]);
    r.actions = spec.take<std::uint32_t>("actions", 2);
    r.branching = spec.take<std::uint32_t>("branching", 2);
    r.unsafe = spec.take_probability("unsafe", 0.1);
    r.seed = spec.take<std::uint64_t>("seed", 1);
    r.skew = spec.take<double>("skew", 0.0);
    if (!(r.skew >= 0 && r.skew <= 64)) throw InputError(text, "skew", "must be in [0, 64]");
    r.gamma = spec.take_gamma();
    spec.finish();
    check_model_size(double(r.states), double(r.states) * r.actions, double(r.states) * r.actions * r.branching, text,
                     spec.positional[0]);
    return random_mdp(r);
  }
  throw InputError(text, "", fmt::format("unknown generator \"{}\" (known: leakage, grid, corridor, random)", spec.generator));
}

}  // namespace gdcbf::tabular
