// SIGINT and SIGTERM as a request to stop. While an InterruptScope is alive the two signals set a
// flag instead of ending the process; long loops (the design optimiser) poll InterruptRequested()
// and stop at the next safe point, so that a command can finish its outputs (or write none)
// instead of leaving a partial file behind.
#pragma once

namespace adaptune {

class InterruptScope {
 public:
  // `reraise`: when the outermost scope ends and a signal arrived, the previous handlers are
  // restored and the signal is raised again (the process ends as it would have, but after the
  // scope's work, e.g. renaming every staged output into place). Without it the signal is left to
  // the caller (InterruptSignal()). The outermost scope clears the flag when it starts.
  explicit InterruptScope(bool reraise = false);
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

 private:
  bool reraise_;
};

// True once SIGINT or SIGTERM arrived within a scope.
bool InterruptRequested();
// The signal that arrived (SIGINT, SIGTERM), 0 for none.
int InterruptSignal();

}  // namespace adaptune
