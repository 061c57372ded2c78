// Exceptions of the transport layer. No DDS header: services catch these without seeing Cyclone.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace swarmcare::transport {

// A Cyclone DDS call failed. what() reads "<call> failed: <dds_strretcode text> (<code>)".
class DdsError : public std::runtime_error {
 public:
  DdsError(std::string call, int return_code, const std::string& return_code_text)
      : std::runtime_error(call + " failed: " + return_code_text + " (" +
                           std::to_string(return_code) + ")"),
        call_(std::move(call)),
        return_code_(return_code),
        return_code_text_(return_code_text) {}

  // The C API function that failed, e.g. "dds_create_topic".
  const std::string& call() const { return call_; }
  // Its dds_return_t (negative, DDS_RETCODE_* negated by the API).
  int return_code() const { return return_code_; }
  // dds_strretcode(return_code).
  const std::string& return_code_text() const { return return_code_text_; }

 private:
  std::string call_;
  int return_code_;
  std::string return_code_text_;
};

// No usable Cyclone configuration was found (SelectCycloneConfig).
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace swarmcare::transport
