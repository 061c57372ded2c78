// Loading and validating Protobuf text-format configuration files (.pbtxt).
//
// Every configuration message in swarmcare goes through here: the text is parsed strictly
// (unknown fields and syntax errors are errors, with line and column), then the FieldRule options
// of the schema (field_rules.proto: required, numeric ranges, element counts) are checked for every
// field, NaN and Inf are rejected everywhere, and the caller adds cross-field checks. All problems
// are collected; ConfigError carries them, each naming the file, the field path and the allowed
// range.
#pragma once

#include <google/protobuf/message.h>

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace swarmcare::config {

// A configuration that cannot be used. what() lists every problem, one per line.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(std::vector<std::string> problems);
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::vector<std::string> problems_;
};

// Parses `text` (named `origin` in messages) into `message`. Throws ConfigError.
void ParseText(const std::string& text, const std::string& origin,
               google::protobuf::Message* message);

// A configuration or scenario file's text. Throws ConfigError if it cannot be opened or read, or
// is larger than kMaxTextFileBytes (the largest shipped file is a few kB).
inline constexpr std::size_t kMaxTextFileBytes = std::size_t{64} << 20;
std::string ReadTextFile(const std::string& path);

// Reads and parses a file. Throws ConfigError (also when the file cannot be read).
void ParseTextFile(const std::string& path, google::protobuf::Message* message);

// Checks the schema's FieldRule options and finiteness of every numeric field, recursively.
// Returns one message per problem: "<origin>: <field.path>: <problem> (allowed: <range>)".
std::vector<std::string> CheckFieldRules(const google::protobuf::Message& message,
                                         const std::string& origin);

// Formats one problem in the common style.
std::string Problem(const std::string& origin, const std::string& field_path,
                    const std::string& what);

}  // namespace swarmcare::config
