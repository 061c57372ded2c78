#include "swarmcare/services/runtime.h"

#include <spdlog/spdlog.h>

#include <csignal>
#include <ctime>
#include <stdexcept>

#include "swarmcare/transport/cyclone_config.h"

namespace swarmcare::services {

namespace {
std::atomic<bool> g_stop{false};
extern "C" void OnStopSignal(int) { g_stop.store(true); }
}  // namespace

void AddCommonOptions(CLI::App* app, CommonOptions* o) {
  app->add_option("--domain", o->domain_id, "DDS domain id (0-230)")->check(CLI::Range(0, 230));
  app->add_option("--dds-config", o->dds_config,
                  "Cyclone DDS configuration (file path, file:// URI or XML); default: "
                  "CYCLONEDDS_URI, else deploy/cyclonedds/loopback.xml (loopback only)");
  app->add_option("--log-level", o->log_level, "trace, debug, info, warn, error, critical, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
}

void SetUpLogging(const std::string& process_name, const std::string& level) {
  const auto parsed = spdlog::level::from_str(level);
  if (parsed == spdlog::level::off && level != "off")
    throw std::invalid_argument("unknown log level '" + level + "'");
  spdlog::set_level(parsed);
  spdlog::set_pattern("[%H:%M:%S.%e] [" + process_name + "] [%^%l%$] %v");
}

void InstallStopSignals() {
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
}

bool StopRequested() { return g_stop.load(); }

std::unique_ptr<transport::DdsBus> CreateDdsBus(const CommonOptions& o, const std::string& name) {
  const transport::CycloneConfigChoice choice = transport::SelectCycloneConfig(
      o.dds_config.empty() ? std::nullopt : std::optional<std::string>(o.dds_config));
  spdlog::info("DDS domain {}, configuration {}", o.domain_id, choice.Describe());
  transport::DdsBusOptions options;
  options.domain_id = o.domain_id;
  options.cyclone_config = choice.config;
  options.participant_name = name;
  return std::make_unique<transport::DdsBus>(options);
}

std::int64_t RealtimeNowNs() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

RateLimitedLog::RateLimitedLog(std::chrono::milliseconds period) : period_(period) {}

void RateLimitedLog::Warn(const std::string& key, const std::string& message) {
  Entry& e = entries_[key];
  const auto now = std::chrono::steady_clock::now();
  if (now - e.last < period_) {
    ++e.suppressed;
    return;
  }
  if (e.suppressed > 0)
    spdlog::warn("{} ({} more like it in the last {} ms)", message, e.suppressed, period_.count());
  else
    spdlog::warn("{}", message);
  e.last = now;
  e.suppressed = 0;
}

}  // namespace swarmcare::services
