// Which Cyclone DDS configuration a process uses.
//
// Precedence: an explicit value (a service's --dds-config flag) > the CYCLONEDDS_URI environment
// variable > deploy/cyclonedds/loopback.xml. The default therefore never touches a real network
// interface. The shipped file is looked for next to the executable's install tree
// (<prefix>/share/swarmcare/cyclonedds/loopback.xml for <prefix>/bin/<exe>) and in the source tree
// this library was built from; if neither exists, ConfigError is thrown instead of letting
// Cyclone fall back to its own default (which picks a real interface).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace swarmcare::transport {

struct CycloneConfigChoice {
  enum class Source { kExplicit, kEnvironment, kDefaultLoopback };
  // What dds_create_domain receives: "file://<path>", or the XML / URI list given verbatim.
  std::string config;
  Source source = Source::kDefaultLoopback;
  // One line for the log, e.g. "CYCLONEDDS_URI: file:///etc/swarmcare/lan-unicast.xml".
  std::string Describe() const;
};

// The pure rule, for tests: explicit > environment > first existing default candidate.
// An explicit or environment value that is a plain path (no "<", no "://") gets "file://".
// Throws ConfigError when it falls through to the default and no candidate file exists.
CycloneConfigChoice SelectCycloneConfig(const std::optional<std::string>& explicit_value,
                                        const std::optional<std::string>& environment_value,
                                        const std::vector<std::string>& default_candidates);

// The rule applied to this process: reads CYCLONEDDS_URI (empty counts as unset) and looks for
// loopback.xml as described above.
CycloneConfigChoice SelectCycloneConfig(const std::optional<std::string>& explicit_value = {});

// Where this build looks for loopback.xml, in order.
std::vector<std::string> DefaultLoopbackConfigCandidates();

}  // namespace swarmcare::transport
