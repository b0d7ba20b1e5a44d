#include "tune_signals.hpp"

#include <csignal>
#include <cstdlib>
#include <string>

#include "armtune/config/error.hpp"

namespace armtune::cli {

namespace {

volatile std::sig_atomic_t g_signal = 0;

// Only a store of a sig_atomic_t: async-signal-safe. The first signal wins, later ones are noted
// by nobody (the command is already on its way out).
extern "C" void note_signal(int s) {
  if (g_signal == 0) g_signal = s;
}

struct sigaction g_old_int, g_old_term;

std::size_t env_count(const char* name) {
  const char* v = std::getenv(name);
  if (v == nullptr || *v == '\0') return 0;
  char* end = nullptr;
  const unsigned long long n = std::strtoull(v, &end, 10);
  if (*end != '\0' || n == 0 || v[0] == '-')
    throw ConfigError(std::string(name) + " = " + v + ": must be an integer >= 1 (a test hook, docs/cli.md)");
  return static_cast<std::size_t>(n);
}

}  // namespace

InterruptGuard::InterruptGuard() {
  g_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = note_signal;
  sigemptyset(&sa.sa_mask);
  // SA_RESTART: a write in progress when a signal arrives completes instead of failing with EINTR.
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, &g_old_int);
  sigaction(SIGTERM, &sa, &g_old_term);
}

InterruptGuard::~InterruptGuard() {
  sigaction(SIGINT, &g_old_int, nullptr);
  sigaction(SIGTERM, &g_old_term, nullptr);
}

int InterruptGuard::signal() { return g_signal; }

const char* signal_name(int s) {
  if (s == SIGINT) return "SIGINT";
  if (s == SIGTERM) return "SIGTERM";
  return "a signal";
}

FaultHooks FaultHooks::from_environment() {
  FaultHooks h;
  h.interrupt_after = env_count("ARMTUNE_FAULT_INTERRUPT_AFTER");
  h.kill_after = env_count("ARMTUNE_FAULT_KILL_AFTER");
  const char* sig = std::getenv("ARMTUNE_FAULT_SIGNAL");
  const std::string s = sig ? sig : "INT";
  if (s != "INT" && s != "TERM")
    throw ConfigError("ARMTUNE_FAULT_SIGNAL = " + s + ": must be INT or TERM (a test hook, docs/cli.md)");
  h.interrupt_signal = s == "TERM" ? SIGTERM : SIGINT;
  return h;
}

void FaultHooks::maybe_interrupt(std::size_t evaluations) {
  if (interrupt_after == 0 || interrupted_ || evaluations < interrupt_after) return;
  interrupted_ = true;
  std::raise(interrupt_signal);
}

void FaultHooks::maybe_kill(std::size_t evaluations) const {
  if (kill_after > 0 && evaluations >= kill_after) std::raise(SIGKILL);
}

}  // namespace armtune::cli
