#include "data/interrupt.h"

#include <csignal>

namespace adaptune {
namespace {

volatile std::sig_atomic_t g_signal = 0;
int g_depth = 0;  // scopes alive (the command line runs one command at a time, on one thread)
struct sigaction g_previous_int, g_previous_term;

extern "C" void RecordSignal(int signal) { g_signal = signal; }

}  // namespace

InterruptScope::InterruptScope(bool reraise) : reraise_(reraise) {
  if (g_depth++ > 0) return;
  g_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = RecordSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, &g_previous_int);
  sigaction(SIGTERM, &sa, &g_previous_term);
}

InterruptScope::~InterruptScope() {
  if (--g_depth > 0) return;
  sigaction(SIGINT, &g_previous_int, nullptr);
  sigaction(SIGTERM, &g_previous_term, nullptr);
  if (reraise_ && g_signal != 0) std::raise(g_signal);
}

bool InterruptRequested() { return g_signal != 0; }
int InterruptSignal() { return g_signal; }

}  // namespace adaptune
