// gdcbf train: Algorithm 1 on a DSRL-layout dataset (neural/trainer.hpp). Every hyperparameter is an
// option named after its AgentConfig field (one table, neural/agent_config.hpp) and a key of --config;
// defaults are the paper's Table 5 with the results' recommended Smooth, tau_h 0.05 and normalisation
// (--preset recommended; --preset paper is Table 5 as printed, --preset code the public code's). A
// progress bar with steps/s and ETA on a terminal, a line every 10 s otherwise; Ctrl-C writes a
// checkpoint and exits 130 (stopped, not finished).
#include "interrupt.hpp"
#include "learning_curve.hpp"
#include "train_options.hpp"
#include "verbs.hpp"

#include "gdcbf/core/input_error.hpp"
#include "gdcbf/neural/trainer.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <chrono>
#include <map>
#include <memory>

namespace gdcbf::app {
namespace {

int run_train(TrainArgs& args, const CurveArgs& curve) {
  neural::TrainOptions options = configuration(args);
  if (!options.resume && options.data_path.empty()) throw CLI::RequiredError("--data (unless --resume)");
  attach_learning_curve(curve, options);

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
  const std::string resumed = r.resumed_from >= 0 ? fmt::format(" (resumed from step {})", r.resumed_from) : "";
  fmt::print("{} {} at step {}{} in {:.1f} s; checkpoint {}\n", options.run_dir, r.interrupted ? "interrupted" : "trained",
             r.steps_done, resumed, r.seconds, neural::run_checkpoint_path(options.run_dir));
  if (r.steps_done >= options.metrics_every && std::isnan(r.last.loss_qh))
    fmt::print("last metrics: loss actor {:.4g} (behaviour cloning trains the actor alone)\n", r.last.loss_actor);
  else if (r.steps_done >= options.metrics_every)
    fmt::print("last metrics: loss Q_h {:.4g}, V_h {:.4g}, Q_r {:.4g}, V_r {:.4g}, actor {:.4g}; mean Q_h {:.4g}, "
             "Q_h > 0 on {:.1f}% of pairs; Q_r safe {:.4g}, unsafe {:.4g}\n",
             r.last.loss_qh, r.last.loss_vh, r.last.loss_qr, r.last.loss_vr, r.last.loss_actor, r.last.mean_qh,
             100 * r.last.share_qh_positive, r.last.mean_qr_safe, r.last.mean_qr_unsafe);
  // Not 0: the run is not finished, and a workflow (`gdcbf train ... && touch trained`) must not take
  // it for done; the checkpoint is there to resume from.
  return r.interrupted ? 130 : 0;
}

}  // namespace

Runner register_train(CLI::App& verb) {
  auto args = std::make_shared<TrainArgs>();
  auto curve = std::make_shared<CurveArgs>();
  declare_train_options(verb, *args);
  declare_curve_options(verb, *curve);
  return [args, curve] { return run_train(*args, *curve); };
}

}  // namespace gdcbf::app
