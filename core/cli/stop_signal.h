#pragma once
// SIGINT and SIGTERM as a request to stop: the long-running commands (vehicle, record,
// pilot) poll stopRequested() and finish cleanly. The previous handlers come back when the
// guard goes out of scope.

#include <csignal>

namespace tankside::cli {

class StopSignalGuard {
 public:
  StopSignalGuard();
  ~StopSignalGuard();
  StopSignalGuard(const StopSignalGuard&) = delete;
  StopSignalGuard& operator=(const StopSignalGuard&) = delete;

  static bool stopRequested();
  // The signal that asked to stop, 0 when none did.
  static int signalNumber();

 private:
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
};

}  // namespace tankside::cli
