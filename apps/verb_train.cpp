// gdcbf train: Algorithm 1 on a DSRL-layout dataset (neural/trainer.hpp). Every hyperparameter is an
// option or a key of the --config file (CLI11's TOML/INI); defaults are the paper's Table 5, and
// --preset code switches to the public code's constants (DESIGN section 5). A progress bar with steps/s
// and ETA on a terminal, a line every 10 s otherwise; Ctrl-C writes a checkpoint and exits 0.
#include "interrupt.hpp"
#include "verbs.hpp"

#include "gdcbf/core/input_error.hpp"
#include "gdcbf/neural/trainer.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <chrono>
#include <memory>

namespace gdcbf::app {
namespace {

struct TrainArgs {
  neural::TrainOptions options;
  std::string preset = "paper";
  std::string psi = "maximum", qh_loss = "l1", reward_target = "safety-aware", action_rule = "argmin-qh";
  std::string activation = "relu";
  std::vector<int> hidden{256, 256};
  std::string config_file;
  // Options given on the command line or in the config file override the preset.
  CLI::App* verb = nullptr;
};

// Applies a TOML or INI file's keys (top level or a [train] section) to the options not given on the
// command line, which therefore wins. (CLI11's own set_config would only read it before the verb.)
void apply_config_file(CLI::App& verb, const std::string& path) {
  std::vector<CLI::ConfigItem> items;
  try {
    items = path.ends_with(".ini") ? CLI::ConfigINI().from_file(path) : CLI::ConfigTOML().from_file(path);
  } catch (const CLI::Error& e) {
    throw InputError(path, "", e.what());
  }
  for (const CLI::ConfigItem& item : items) {
    if (item.name == "++" || item.name == "--") continue;  // section markers
    if (!(item.parents.empty() || (item.parents.size() == 1 && item.parents[0] == "train")))
      throw InputError(path, item.fullname(), "only top-level keys or a [train] section");
    CLI::Option* option = verb.get_option_no_throw("--" + item.name);
    if (!option || item.name == "config") throw InputError(path, item.name, "not an option of gdcbf train");
    if (option->count() > 0) continue;
    option->add_result(item.inputs);
    try {
      option->run_callback();
    } catch (const CLI::Error& e) {
      throw InputError(path, item.name, e.what());
    }
  }
}

int run_train(TrainArgs& args) {
  if (!args.config_file.empty()) apply_config_file(*args.verb, args.config_file);
  neural::AgentConfig c = args.preset == "code" ? neural::AgentConfig::public_code() : neural::AgentConfig::paper();
  const neural::AgentConfig& given = args.options.config;
  const auto set = [&](const char* option, auto& field, const auto& value) {
    if (args.verb->count(option) > 0) field = value;
  };
  set("--hidden", c.hidden, args.hidden);
  set("--activation", c.activation, neural::parse_activation(args.activation));
  set("--ensemble", c.critic_ensemble, given.critic_ensemble);
  set("--batch-size", c.batch_size, given.batch_size);
  set("--lr", c.learning_rate, given.learning_rate);
  set("--weight-decay", c.weight_decay, given.weight_decay);
  set("--clip-grad", c.max_gradient_norm, given.max_gradient_norm);
  set("--gamma", c.gamma, given.gamma);
  set("--target-rate", c.target_rate, given.target_rate);
  set("--psi", c.psi, *parse_psi_kind(args.psi));
  set("--public-code-psi", c.public_code_psi, given.public_code_psi);
  set("--qh-loss", c.qh_loss, neural::parse_qh_loss(args.qh_loss));
  set("--qh-tau", c.qh_tau, given.qh_tau);
  set("--huber-delta", c.huber_delta, given.huber_delta);
  set("--tau-h", c.tau_h, given.tau_h);
  set("--cost-scale", c.cost_scale, given.cost_scale);
  set("--reward-target", c.reward_target, neural::parse_reward_target(args.reward_target));
  set("--r-min", c.r_min, given.r_min);
  set("--tau-r", c.tau_r, given.tau_r);
  set("--beta", c.beta, given.beta);
  set("--max-weight", c.max_weight, given.max_weight);
  set("--timeouts-end-episodes", c.timeouts_end_episodes, given.timeouts_end_episodes);
  set("--scale-rewards", c.scale_rewards, given.scale_rewards);
  set("--max-episode-steps", c.max_episode_steps, given.max_episode_steps);
  set("--normalize", c.normalize_observations, given.normalize_observations);
  set("--action-rule", c.action_rule, neural::parse_action_rule(args.action_rule));
  set("--eval-samples", c.eval_samples, given.eval_samples);
  set("--seed", c.seed, given.seed);
  neural::TrainOptions options = args.options;
  options.config = c;
  if (!options.resume && options.data_path.empty()) throw CLI::RequiredError("--data (unless --resume)");

  const bool terminal = isatty(STDERR_FILENO);
  const auto began = std::chrono::steady_clock::now();
  auto last = began;
  std::int64_t first_step = -1;
  options.on_step = [&](std::int64_t step, std::int64_t total) {
    if (first_step < 0) first_step = step - 1;
    const auto now = std::chrono::steady_clock::now();
    if (now - last >= std::chrono::milliseconds(terminal ? 250 : 10000) || step == total) {
      last = now;
      const double elapsed = std::chrono::duration<double>(now - began).count();
      const double rate = double(step - first_step) / std::max(elapsed, 1e-9);
      const double eta = double(total - step) / std::max(rate, 1e-9);
      if (terminal) {
        const int width = 30, filled = int(width * double(step) / double(total));
        fmt::print(stderr, "\r[{}{}] {}/{} steps, {:.0f} steps/s, ETA {:.0f} s   ", std::string(filled, '#'),
                   std::string(width - filled, '.'), step, total, rate, eta);
      } else {
        fmt::print(stderr, "train: {}/{} steps, {:.0f} steps/s, ETA {:.0f} s\n", step, total, rate, eta);
      }
    }
    return !interrupt_requested();
  };
  const neural::TrainResult r = neural::train(options);
  if (terminal) fmt::print(stderr, "\n");
  fmt::print("{} {} at step {} in {:.1f} s; checkpoint {}\n", options.run_dir, r.interrupted ? "interrupted" : "trained",
             r.steps_done, r.seconds, neural::run_checkpoint_path(options.run_dir));
  if (r.steps_done >= options.metrics_every)
    fmt::print("last metrics: loss Q_h {:.4g}, V_h {:.4g}, Q_r {:.4g}, V_r {:.4g}, actor {:.4g}; mean Q_h {:.4g}, "
             "Q_h > 0 on {:.1f}% of pairs; Q_r safe {:.4g}, unsafe {:.4g}\n",
             r.last.loss_qh, r.last.loss_vh, r.last.loss_qr, r.last.loss_vr, r.last.loss_actor, r.last.mean_qh,
             100 * r.last.share_qh_positive, r.last.mean_qr_safe, r.last.mean_qr_unsafe);
  return 0;
}

}  // namespace

Runner register_train(CLI::App& verb) {
  auto args = std::make_shared<TrainArgs>();
  args->verb = &verb;
  auto& o = args->options;
  auto& c = o.config;
  verb.footer("Example: gdcbf train --data data.h5 -o runs/first --steps 20000 --psi smooth\n"
              "         gdcbf train -o runs/first --resume --steps 40000      # continue bit for bit\n"
              "A run directory holds config.json, metrics.csv and checkpoint.h5. --config reads any option from\n"
              "a TOML or INI file (`psi = \"smooth\"`, `steps = 20000`).");
  verb.add_option("--config", args->config_file, "TOML or INI file with any of these options (the command line wins)")
      ->check(CLI::ExistingFile);
  verb.add_option("--data", o.data_path, "Dataset in the DSRL HDF5 layout")->check(CLI::ExistingFile);
  verb.add_option("-o,--out", o.run_dir, "Run directory")->required();
  verb.add_flag("--resume", o.resume, "Continue the run in --out from its checkpoint");
  verb.add_option("--steps", o.steps, "Total gradient steps (Table 5: 5e5)")->check(CLI::PositiveNumber)->capture_default_str();
  verb.add_option("--metrics-every", o.metrics_every, "Steps between metric rows")->check(CLI::PositiveNumber)->capture_default_str();
  verb.add_option("--checkpoint-every", o.checkpoint_every, "Steps between checkpoints")->check(CLI::PositiveNumber)->capture_default_str();
  verb.add_option("--threads", o.threads, "Threads (0: all cores)")->check(CLI::NonNegativeNumber);
  verb.add_option("--preset", args->preset, "paper (Table 5) or code (the public code, DESIGN 5)")
      ->check(CLI::IsMember({"paper", "code"}))->capture_default_str();
  verb.add_option("--hidden", args->hidden, "Hidden layer widths")->delimiter(',')->capture_default_str();
  verb.add_option("--activation", args->activation, "relu, tanh")->check(CLI::IsMember({"relu", "tanh"}))->capture_default_str();
  verb.add_option("--ensemble", c.critic_ensemble, "Members of each critic ensemble")->check(CLI::PositiveNumber)->capture_default_str();
  verb.add_option("--batch-size", c.batch_size, "Minibatch size")->check(CLI::PositiveNumber)->capture_default_str();
  verb.add_option("--lr", c.learning_rate, "Adam learning rate")->check(CLI::PositiveNumber)->capture_default_str();
  verb.add_option("--weight-decay", c.weight_decay, "Adam L2 weight decay")->check(CLI::NonNegativeNumber);
  verb.add_option("--clip-grad", c.max_gradient_norm, "Clip each network's gradient norm (0: off)")->check(CLI::NonNegativeNumber);
  verb.add_option("--gamma", c.gamma, "Discount")->check(CLI::Range(1e-6, 1.0 - 1e-9))->capture_default_str();
  verb.add_option("--target-rate", c.target_rate, "Soft target update rate (paper 0.001, code 0.005)")->check(CLI::Range(0.0, 1.0));
  verb.add_option("--psi", args->psi, "Mixing function")->check(CLI::IsMember({"maximum", "smooth", "additive"}))->capture_default_str();
  verb.add_flag("--public-code-psi", c.public_code_psi, "The public code's mixers (undiscounted maximum, offset additive)");
  verb.add_option("--qh-loss", args->qh_loss, "Q_h loss: l1 (deterministic), huber, pinball, expectile (robust)")
      ->check(CLI::IsMember({"l1", "huber", "pinball", "expectile"}))->capture_default_str();
  verb.add_option("--qh-tau", c.qh_tau, "tau of the pinball/expectile Q_h loss")->check(CLI::Range(0.0, 1.0))->capture_default_str();
  verb.add_option("--huber-delta", c.huber_delta, "Huber threshold")->check(CLI::PositiveNumber);
  verb.add_option("--tau-h", c.tau_h, "Expectile of V_h")->check(CLI::Range(0.0, 1.0))->capture_default_str();
  verb.add_option("--cost-scale", c.cost_scale, "M: h = M c where c > 0")->check(CLI::PositiveNumber)->capture_default_str();
  verb.add_option("--reward-target", args->reward_target, "safety-aware (Eq. 12), standard (IQL), extraction-only (FISOR-style)")
      ->check(CLI::IsMember({"safety-aware", "standard", "extraction-only"}))->capture_default_str();
  verb.add_option("--r-min", c.r_min, "Eq. 12's r_min (default: the dataset's smallest reward)");
  verb.add_option("--tau-r", c.tau_r, "Expectile of V_r")->check(CLI::Range(0.0, 1.0))->capture_default_str();
  verb.add_option("--beta", c.beta, "AWR temperature")->check(CLI::NonNegativeNumber)->capture_default_str();
  verb.add_option("--max-weight", c.max_weight, "AWR weight clip")->check(CLI::PositiveNumber)->capture_default_str();
  verb.add_flag("--timeouts-end-episodes", c.timeouts_end_episodes, "Mask V(s') at timeouts too (public code)");
  verb.add_flag("--scale-rewards", c.scale_rewards, "Scale rewards by max_episode_steps / return range (public code)");
  verb.add_option("--max-episode-steps", c.max_episode_steps, "For --scale-rewards")->check(CLI::PositiveNumber);
  verb.add_flag("--normalize", c.normalize_observations, "Normalise observations by the dataset's mean and std");
  verb.add_option("--action-rule", args->action_rule, "Evaluation: argmin-qh (paper), mean, safest-then-best")
      ->check(CLI::IsMember({"argmin-qh", "mean", "safest-then-best"}))->capture_default_str();
  verb.add_option("--eval-samples", c.eval_samples, "Actor samples per decision")->check(CLI::PositiveNumber)->capture_default_str();
  verb.add_option("--seed", c.seed, "Seed of initialisation and sampling")->capture_default_str();
  return [args] { return run_train(*args); };
}

}  // namespace gdcbf::app
