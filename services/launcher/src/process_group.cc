#include "swarmcare/launcher/process_group.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace swarmcare::launcher {

std::string ExitInfo::Describe() const {
  if (signaled) return "killed by signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
  return "exited with " + std::to_string(exit_code);
}

ProcessGroup::~ProcessGroup() { StopAll(std::chrono::seconds(2)); }

pid_t ProcessGroup::Start(const ChildSpec& spec) {
  if (spec.argv.empty()) throw std::invalid_argument("ChildSpec " + spec.name + ": empty argv");
  // Prepare everything the child needs before fork: after fork only async-signal-safe calls.
  std::vector<std::string> env_storage;
  for (char** e = environ; *e; ++e) {
    const std::string entry(*e);
    const auto eq = entry.find('=');
    if (eq != std::string::npos && spec.environment.count(entry.substr(0, eq))) continue;
    env_storage.push_back(entry);
  }
  for (const auto& [k, v] : spec.environment) env_storage.push_back(k + "=" + v);
  std::vector<char*> envp, argv;
  for (auto& e : env_storage) envp.push_back(e.data());
  envp.push_back(nullptr);
  std::vector<std::string> argv_storage = spec.argv;
  for (auto& a : argv_storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  int log_fd = -1;
  if (!spec.log_path.empty()) {
    log_fd = open(spec.log_path.c_str(),
                  O_WRONLY | O_CREAT | (spec.append_log ? O_APPEND : O_TRUNC) | O_CLOEXEC, 0644);
    if (log_fd < 0)
      throw std::runtime_error("cannot open " + spec.log_path + ": " + std::strerror(errno));
  }
  int error_pipe[2];
  if (pipe2(error_pipe, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));

  const pid_t pid = fork();
  if (pid < 0) {
    if (log_fd >= 0) close(log_fd);
    close(error_pipe[0]);
    close(error_pipe[1]);
    throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  }
  if (pid == 0) {
    setpgid(0, 0);
    // The child dies with the parent (a crashed launcher or test leaves nothing behind).
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() == 1) _exit(127);  // the parent died before prctl took effect
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    if (log_fd >= 0) {
      dup2(log_fd, STDOUT_FILENO);
      dup2(log_fd, STDERR_FILENO);
    }
    execve(argv[0], argv.data(), envp.data());
    const int err = errno;
    (void)!write(error_pipe[1], &err, sizeof err);
    _exit(127);
  }
  setpgid(pid, pid);  // also from the parent: no race with Signal()
  if (log_fd >= 0) close(log_fd);
  close(error_pipe[1]);
  int child_errno = 0;
  const ssize_t n = read(error_pipe[0], &child_errno, sizeof child_errno);
  close(error_pipe[0]);
  if (n == sizeof child_errno) {
    waitpid(pid, nullptr, 0);
    throw std::runtime_error("cannot start " + spec.name + " (" + spec.argv[0] +
                             "): " + std::strerror(child_errno));
  }
  running_[pid] = spec.name;
  return pid;
}

const std::string& ProcessGroup::NameOf(pid_t pid) const {
  static const std::string unknown = "?";
  const auto it = running_.find(pid);
  return it == running_.end() ? unknown : it->second;
}

std::optional<ExitInfo> ProcessGroup::Reap(pid_t pid, int flags) {
  int status = 0;
  const pid_t r = waitpid(pid, &status, flags);
  if (r <= 0) return std::nullopt;
  const auto it = running_.find(r);
  if (it == running_.end()) return std::nullopt;
  ExitInfo info;
  info.name = it->second;
  if (WIFSIGNALED(status)) {
    info.signaled = true;
    info.signal = WTERMSIG(status);
  } else {
    info.exit_code = WEXITSTATUS(status);
  }
  running_.erase(it);
  // Whatever the child left in its group goes too.
  kill(-r, SIGKILL);
  return info;
}

std::optional<ExitInfo> ProcessGroup::WaitAny(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!running_.empty()) {
    for (const auto& [pid, name] : running_) {
      if (auto info = Reap(pid, WNOHANG)) return info;
    }
    if (std::chrono::steady_clock::now() >= end) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return std::nullopt;
}

std::optional<ExitInfo> ProcessGroup::Wait(pid_t pid, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (running_.count(pid)) {
    if (auto info = Reap(pid, WNOHANG)) return info;
    if (std::chrono::steady_clock::now() >= end) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return std::nullopt;
}

void ProcessGroup::Signal(pid_t pid, int sig) {
  if (running_.count(pid)) kill(-pid, sig);
}

std::vector<ExitInfo> ProcessGroup::StopAll(std::chrono::milliseconds grace) {
  std::vector<ExitInfo> exits;
  for (const auto& [pid, name] : running_) {
    kill(-pid, SIGCONT);  // a stopped child cannot act on SIGTERM
    kill(-pid, SIGTERM);
  }
  const auto end = std::chrono::steady_clock::now() + grace;
  while (!running_.empty() && std::chrono::steady_clock::now() < end) {
    if (auto info = WaitAny(std::chrono::milliseconds(20))) exits.push_back(*info);
  }
  for (const auto& [pid, name] : running_) kill(-pid, SIGKILL);
  while (!running_.empty()) {
    if (auto info = WaitAny(std::chrono::milliseconds(100))) exits.push_back(*info);
  }
  return exits;
}

}  // namespace swarmcare::launcher
