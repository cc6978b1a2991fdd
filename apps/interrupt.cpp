#include "interrupt.hpp"

#include <atomic>
#include <csignal>

namespace gdcbf::app {
namespace {

volatile std::sig_atomic_t requested = 0;

// Ctrl-C (SIGINT), and SIGTERM, which kill, Slurm at a job's time limit and Snakemake when it is stopped
// send: the first asks the run to stop at the next step with a checkpoint; a second one ends it at once.
extern "C" void on_interrupt(int signal) {
  if (requested) {
    std::signal(signal, SIG_DFL);
    std::raise(signal);
  }
  requested = 1;
}

}  // namespace

void install_interrupt_handler() {
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
}
bool interrupt_requested() { return requested != 0; }

}  // namespace gdcbf::app
