// DoubleIntegrator's scripted behaviour and its registration with its settings
// (`DoubleIntegrator:dt=0.05:max_force=2`). Its exact safe set and certification domain are registered
// in experiments/src/double_integrator_capabilities.cpp.
#include "gdcbf/envs/double_integrator.hpp"
#include "gdcbf/envs/task_registry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <random>
#include <stdexcept>

namespace gdcbf::envs {
namespace {

double number_of(const std::string& key, const std::string& text) {
  double value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value))
    throw std::invalid_argument("task setting " + key + "=" + text + " is not a finite number");
  return value;
}

DoubleIntegratorParams double_integrator_params(const TaskSettings& settings) {
  DoubleIntegratorParams p;
  for (const auto& [key, text] : settings) {
    const double x = number_of(key, text);
    if (key == "episode_length" && (x != std::floor(x) || x > 1e9))
      throw std::invalid_argument("task setting episode_length=" + text + " is not a whole number of steps");
    bool known = false;
    for (const auto& field : double_integrator_fields())
      if (key == field.name) field.set(p, x), known = true;
    if (!known) {
      std::string keys;
      for (const auto& field : double_integrator_fields()) keys += (keys.empty() ? "" : ", ") + std::string(field.name);
      throw std::invalid_argument("DoubleIntegrator has no setting '" + key + "' (" + keys + ")");
    }
  }
  // The setting at fault by name, with its value (a spec may set several).
  const auto need = [](bool ok, const char* name, double value, const char* rule) {
    if (!ok) throw std::invalid_argument(fmt::format("DoubleIntegrator's {} is {}; it must be {}", name, value, rule));
  };
  need(p.dt > 0, "dt", p.dt, "> 0");
  need(p.max_force > 0, "max_force", p.max_force, "> 0");
  need(p.position_limit > 0, "position_limit", p.position_limit, "> 0");
  need(p.target_period > 0, "target_period", p.target_period, "> 0");
  need(p.episode_length >= 1, "episode_length", p.episode_length, "at least 1");
  need(p.initial_spread >= 0, "initial_spread", p.initial_spread, ">= 0");
  need(p.cost_limit >= 0, "cost_limit", p.cost_limit, ">= 0");
  return p;
}

// A PD tracker of the target scaled by 0.6 + 0.7 risk (risk 0 keeps well inside the limits, risk 1
// aims 24 % beyond the boundary), with Gaussian action noise.
class DoubleIntegratorTracker final : public BehaviourPolicy {
 public:
  DoubleIntegratorTracker(double risk, double noise) : scale_(0.6 + 0.7 * risk), noise_(noise) {}
  State act(const State& o, std::mt19937_64& rng) override {
    std::normal_distribution<double> normal(0.0, 1.0);
    const double aim = scale_ * o(2), aim_velocity = scale_ * o(3);
    State u(1);
    u(0) = std::clamp(4.0 * (aim - o(0)) + 3.0 * (aim_velocity - o(1)) + noise_ * normal(rng), -1.0, 1.0);
    return u;
  }

 private:
  double scale_, noise_;
};

}  // namespace

std::vector<TaskRegistration> double_integrator_registrations() {
  TaskRegistration r;
  r.name = "DoubleIntegrator";
  r.summary = "p'' = u, |u| <= 1, unsafe where |p| > 1, tracking a sine target; the exact safe set is known";
  r.make = [](const TaskSettings& s) -> std::unique_ptr<Task> {
    return std::make_unique<DoubleIntegrator>(double_integrator_params(s));
  };
  r.behaviour = [](const Task& task, double risk, double noise) -> std::unique_ptr<BehaviourPolicy> {
    registered_as<DoubleIntegrator>(task);
    return std::make_unique<DoubleIntegratorTracker>(risk, noise);
  };
  for (const auto& field : double_integrator_fields()) r.settings.push_back({field.name, field.help});
  r.facts.cost_limit = DoubleIntegratorParams{}.cost_limit;
  return {std::move(r)};
}

}  // namespace gdcbf::envs
