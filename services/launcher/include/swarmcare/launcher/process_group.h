// Child processes of a multi-process run: start, watch, stop — always. Every child gets its own
// process group (so a child's own children die with it), stdout/stderr go to a log file per child,
// and the destructor stops whatever still runs (SIGTERM, then SIGKILL after a grace period), so a
// test or a launcher that fails or throws never leaves a process behind.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace swarmcare::launcher {

struct ChildSpec {
  std::string name;                // for reports, e.g. "robot-node-2"
  std::vector<std::string> argv;   // argv[0]: the executable path
  std::map<std::string, std::string> environment;  // added to the parent's environment
  std::string log_path;            // stdout+stderr; empty: inherit the parent's
  bool append_log = false;         // a restarted child keeps its first life's log
};

struct ExitInfo {
  std::string name;
  int exit_code = -1;    // valid when !signaled
  int signal = 0;        // the signal that ended it, if any
  bool signaled = false;
  std::string Describe() const;  // "exited with 0", "killed by signal 9 (Killed)"
};

class ProcessGroup {
 public:
  ProcessGroup() = default;
  ~ProcessGroup();
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;

  // Starts a child; throws std::runtime_error (with errno text) if it cannot be started.
  pid_t Start(const ChildSpec& spec);

  // Waits up to `timeout` for any child to end; returns its exit, or nothing on timeout.
  std::optional<ExitInfo> WaitAny(std::chrono::milliseconds timeout);
  // Waits up to `timeout` for this child to end.
  std::optional<ExitInfo> Wait(pid_t pid, std::chrono::milliseconds timeout);

  // Sends `signal` to a child's process group (e.g. SIGSTOP/SIGCONT/SIGKILL in tests).
  void Signal(pid_t pid, int signal);

  // SIGTERM to every running child, SIGKILL to those still running after `grace`; returns the
  // exits of the children stopped now.
  std::vector<ExitInfo> StopAll(std::chrono::milliseconds grace = std::chrono::seconds(3));

  bool Running(pid_t pid) const { return running_.count(pid) != 0; }
  std::size_t running_count() const { return running_.size(); }
  const std::string& NameOf(pid_t pid) const;

 private:
  std::optional<ExitInfo> Reap(pid_t pid, int flags);
  std::map<pid_t, std::string> running_;
};

}  // namespace swarmcare::launcher
