// The plumbing every service's main shares: the common command-line options (DDS domain and
// configuration, log level), spdlog set-up, SIGINT/SIGTERM handling, creating the process's one
// DDS participant, and rate-limited logging of dropped inputs.
#pragma once

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "swarmcare/transport/dds_bus.h"

namespace swarmcare::services {

struct CommonOptions {
  std::uint32_t domain_id = 0;
  std::string dds_config;  // empty: CYCLONEDDS_URI, else deploy/cyclonedds/loopback.xml
  std::string log_level = "info";
};

void AddCommonOptions(CLI::App* app, CommonOptions* options);

// Sets the spdlog level and pattern (with the process name). Throws CLI::ValidationError-like
// std::invalid_argument on an unknown level.
void SetUpLogging(const std::string& process_name, const std::string& level);

// Installs SIGINT/SIGTERM handlers that set the flag returned by StopRequested().
void InstallStopSignals();
bool StopRequested();

// The process's DDS participant, on the chosen configuration (logged).
std::unique_ptr<transport::DdsBus> CreateDdsBus(const CommonOptions& options,
                                                const std::string& participant_name);

// CLOCK_REALTIME in ns: the stamp clock of real-time mode (comparable across processes of a host).
std::int64_t RealtimeNowNs();

// Logs at most one message per key per period, with the number suppressed since.
class RateLimitedLog {
 public:
  explicit RateLimitedLog(std::chrono::milliseconds period = std::chrono::seconds(1));
  void Warn(const std::string& key, const std::string& message);

 private:
  struct Entry {
    std::chrono::steady_clock::time_point last{};
    std::uint64_t suppressed = 0;
  };
  std::chrono::milliseconds period_;
  std::map<std::string, Entry> entries_;
};

}  // namespace swarmcare::services
