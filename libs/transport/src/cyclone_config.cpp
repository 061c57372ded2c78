// Cyclone configuration selection (cyclone_config.h).
#include "swarmcare/transport/cyclone_config.h"

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "swarmcare/transport/errors.h"

namespace swarmcare::transport {

namespace {

// A bare path becomes a file URI; XML fragments and URIs pass unchanged.
std::string AsConfigUri(const std::string& value) {
  if (value.find('<') != std::string::npos || value.find("://") != std::string::npos) {
    return value;
  }
  return "file://" + std::filesystem::absolute(value).string();
}

}  // namespace

std::string CycloneConfigChoice::Describe() const {
  switch (source) {
    case Source::kExplicit: return "explicit DDS config: " + config;
    case Source::kEnvironment: return "CYCLONEDDS_URI: " + config;
    case Source::kDefaultLoopback: return "default loopback DDS config: " + config;
  }
  return config;
}

CycloneConfigChoice SelectCycloneConfig(const std::optional<std::string>& explicit_value,
                                        const std::optional<std::string>& environment_value,
                                        const std::vector<std::string>& default_candidates) {
  if (explicit_value && !explicit_value->empty()) {
    return {AsConfigUri(*explicit_value), CycloneConfigChoice::Source::kExplicit};
  }
  if (environment_value && !environment_value->empty()) {
    return {AsConfigUri(*environment_value), CycloneConfigChoice::Source::kEnvironment};
  }
  for (const std::string& candidate : default_candidates) {
    std::error_code error;
    if (std::filesystem::is_regular_file(candidate, error)) {
      return {"file://" + std::filesystem::absolute(candidate).lexically_normal().string(),
              CycloneConfigChoice::Source::kDefaultLoopback};
    }
  }
  std::string tried;
  for (const std::string& candidate : default_candidates) tried += " " + candidate;
  throw ConfigError("no Cyclone DDS configuration: no explicit value, CYCLONEDDS_URI unset, and "
                    "loopback.xml not found at:" + tried);
}

std::vector<std::string> DefaultLoopbackConfigCandidates() {
  std::vector<std::string> candidates;
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    candidates.push_back(
        (exe.parent_path().parent_path() / "share/swarmcare/cyclonedds/loopback.xml").string());
  }
  candidates.push_back(SWARMCARE_TRANSPORT_DEFAULT_CONFIG);  // compile definition: source tree
  return candidates;
}

CycloneConfigChoice SelectCycloneConfig(const std::optional<std::string>& explicit_value) {
  std::optional<std::string> environment;
  if (const char* uri = std::getenv("CYCLONEDDS_URI")) environment = std::string(uri);
  return SelectCycloneConfig(explicit_value, environment, DefaultLoopbackConfigCandidates());
}

}  // namespace swarmcare::transport
