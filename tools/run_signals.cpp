#include "tools/run_signals.h"

#include <atomic>
#include <csignal>

namespace jali::cli {

namespace {

std::atomic<bool> g_interrupted{false};
std::atomic<bool> g_statistics_requested{false};

void on_interrupt(int) { g_interrupted.store(true, std::memory_order_relaxed); }
void on_usr1(int) { g_statistics_requested.store(true, std::memory_order_relaxed); }

}  // namespace

RunSignals::RunSignals(bool statistics_on_usr1) : statistics_on_usr1_(statistics_on_usr1) {
  if (statistics_on_usr1_) std::signal(SIGUSR1, on_usr1);
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
}

RunSignals::~RunSignals() { restore(); }

void RunSignals::restore() noexcept {
  if (!installed_) return;
  installed_ = false;
  if (statistics_on_usr1_) std::signal(SIGUSR1, SIG_DFL);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}

bool RunSignals::interrupted() const noexcept { return g_interrupted.load(); }

bool RunSignals::take_statistics_request() noexcept { return g_statistics_requested.exchange(false); }

}  // namespace jali::cli
