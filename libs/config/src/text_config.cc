#include "swarmcare/config/text_config.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "swarmcare/config/field_rules.pb.h"

namespace swarmcare::config {

namespace {

std::string JoinLines(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& line : lines) {
    if (!out.empty()) out += '\n';
    out += line;
  }
  return out;
}

class CollectingErrorCollector : public google::protobuf::io::ErrorCollector {
 public:
  CollectingErrorCollector(std::string origin, const std::string& text)
      : origin_(std::move(origin)) {
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines_.push_back(line);
  }
  // Quotes the offending line so the message names the field even for syntax errors.
  void AddError(int line, google::protobuf::io::ColumnNumber column,
                const std::string& message) override {
    std::string problem = origin_ + ":" + std::to_string(line + 1) + ":" +
                          std::to_string(column + 1) + ": " + message;
    if (line >= 0 && static_cast<std::size_t>(line) < lines_.size()) {
      std::string quoted = lines_[static_cast<std::size_t>(line)];
      quoted.erase(0, quoted.find_first_not_of(" \t"));
      problem += " (in: `" + quoted + "`)";
    }
    problems_.push_back(problem);
  }
  void AddWarning(int line, google::protobuf::io::ColumnNumber column,
                  const std::string& message) override {
    AddError(line, column, message);
  }
  std::vector<std::string> problems_;

 private:
  std::string origin_;
  std::vector<std::string> lines_;
};

std::string FormatNumber(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string RangeText(const FieldRule& rule) {
  if (!rule.has_min() && !rule.has_max()) return "any finite value";
  std::string text;
  if (rule.has_min() && rule.has_max()) {
    text = (rule.min_exclusive() ? "(" : "[") + FormatNumber(rule.min()) + ", " +
           FormatNumber(rule.max()) + (rule.max_exclusive() ? ")" : "]");
  } else if (rule.has_min()) {
    text = (rule.min_exclusive() ? "> " : ">= ") + FormatNumber(rule.min());
  } else {
    text = (rule.max_exclusive() ? "< " : "<= ") + FormatNumber(rule.max());
  }
  return text;
}

bool InRange(double value, const FieldRule& rule) {
  if (rule.has_min() && (rule.min_exclusive() ? !(value > rule.min()) : !(value >= rule.min())))
    return false;
  if (rule.has_max() && (rule.max_exclusive() ? !(value < rule.max()) : !(value <= rule.max())))
    return false;
  return true;
}

double NumericValue(const google::protobuf::Message& message,
                    const google::protobuf::FieldDescriptor* field, int index) {
  using FD = google::protobuf::FieldDescriptor;
  const auto* reflection = message.GetReflection();
  const bool repeated = field->is_repeated();
  switch (field->cpp_type()) {
    case FD::CPPTYPE_DOUBLE:
      return repeated ? reflection->GetRepeatedDouble(message, field, index)
                      : reflection->GetDouble(message, field);
    case FD::CPPTYPE_FLOAT:
      return repeated ? reflection->GetRepeatedFloat(message, field, index)
                      : reflection->GetFloat(message, field);
    case FD::CPPTYPE_INT32:
      return repeated ? reflection->GetRepeatedInt32(message, field, index)
                      : reflection->GetInt32(message, field);
    case FD::CPPTYPE_INT64:
      return static_cast<double>(repeated ? reflection->GetRepeatedInt64(message, field, index)
                                          : reflection->GetInt64(message, field));
    case FD::CPPTYPE_UINT32:
      return repeated ? reflection->GetRepeatedUInt32(message, field, index)
                      : reflection->GetUInt32(message, field);
    case FD::CPPTYPE_UINT64:
      return static_cast<double>(repeated ? reflection->GetRepeatedUInt64(message, field, index)
                                          : reflection->GetUInt64(message, field));
    default:
      return 0.0;
  }
}

bool IsNumeric(const google::protobuf::FieldDescriptor* field) {
  using FD = google::protobuf::FieldDescriptor;
  switch (field->cpp_type()) {
    case FD::CPPTYPE_DOUBLE:
    case FD::CPPTYPE_FLOAT:
    case FD::CPPTYPE_INT32:
    case FD::CPPTYPE_INT64:
    case FD::CPPTYPE_UINT32:
    case FD::CPPTYPE_UINT64:
      return true;
    default:
      return false;
  }
}

void CheckMessage(const google::protobuf::Message& message, const std::string& origin,
                  const std::string& prefix, std::vector<std::string>* problems) {
  using FD = google::protobuf::FieldDescriptor;
  const auto* descriptor = message.GetDescriptor();
  const auto* reflection = message.GetReflection();
  for (int i = 0; i < descriptor->field_count(); ++i) {
    const FD* field = descriptor->field(i);
    const std::string path = prefix.empty() ? field->name() : prefix + "." + field->name();
    const FieldRule& rule = field->options().GetExtension(swarmcare::config::rule);

    if (field->is_repeated()) {
      const int count = reflection->FieldSize(message, field);
      if ((rule.has_min_count() && count < rule.min_count()) ||
          (rule.has_max_count() && count > rule.max_count())) {
        std::string allowed = rule.has_min_count() && rule.has_max_count() &&
                                      rule.min_count() == rule.max_count()
                                  ? "exactly " + std::to_string(rule.min_count())
                                  : std::to_string(rule.has_min_count() ? rule.min_count() : 0) +
                                        " to " +
                                        (rule.has_max_count() ? std::to_string(rule.max_count())
                                                              : std::string("any number"));
        problems->push_back(Problem(origin, path,
                                    "has " + std::to_string(count) + " entries (allowed: " +
                                        allowed + ")"));
      }
      for (int k = 0; k < count; ++k) {
        const std::string element = path + "[" + std::to_string(k) + "]";
        if (field->cpp_type() == FD::CPPTYPE_MESSAGE) {
          CheckMessage(reflection->GetRepeatedMessage(message, field, k), origin, element,
                       problems);
        } else if (IsNumeric(field)) {
          const double value = NumericValue(message, field, k);
          if (!std::isfinite(value) || !InRange(value, rule))
            problems->push_back(Problem(origin, element,
                                        "value " + FormatNumber(value) + " out of range (allowed: " +
                                            RangeText(rule) + ")"));
        }
      }
      continue;
    }

    const bool present = reflection->HasField(message, field);
    if (!present) {
      if (rule.required()) {
        problems->push_back(Problem(origin, path,
                                    "missing required value" +
                                        (IsNumeric(field) ? " (allowed: " + RangeText(rule) + ")"
                                                          : std::string())));
      }
      continue;
    }
    if (field->cpp_type() == FD::CPPTYPE_MESSAGE) {
      CheckMessage(reflection->GetMessage(message, field), origin, path, problems);
    } else if (IsNumeric(field)) {
      const double value = NumericValue(message, field, 0);
      if (!std::isfinite(value)) {
        problems->push_back(Problem(origin, path,
                                    "value " + FormatNumber(value) +
                                        " is not a finite number (allowed: " + RangeText(rule) +
                                        ")"));
      } else if (!InRange(value, rule)) {
        problems->push_back(Problem(origin, path,
                                    "value " + FormatNumber(value) +
                                        " out of range (allowed: " + RangeText(rule) + ")"));
      }
    }
  }
}

}  // namespace

ConfigError::ConfigError(std::vector<std::string> problems)
    : std::runtime_error(JoinLines(problems)), problems_(std::move(problems)) {}

std::string Problem(const std::string& origin, const std::string& field_path,
                    const std::string& what) {
  return origin + ": " + field_path + ": " + what;
}

void ParseText(const std::string& text, const std::string& origin,
               google::protobuf::Message* message) {
  CollectingErrorCollector collector(origin, text);
  google::protobuf::TextFormat::Parser parser;
  parser.RecordErrorsTo(&collector);
  parser.AllowUnknownField(false);
  parser.AllowUnknownExtension(false);
  parser.AllowPartialMessage(true);  // presence is checked by the FieldRule pass
  if (!parser.ParseFromString(text, message)) {
    if (collector.problems_.empty()) collector.problems_.push_back(origin + ": cannot parse");
    throw ConfigError(collector.problems_);
  }
}

std::string ReadTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError({path + ": cannot open file"});
  // In chunks, up to the cap: /dev/zero or a runaway pipe must not take all the memory.
  std::string text;
  std::vector<char> chunk(1 << 16);
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    text.append(chunk.data(), static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxTextFileBytes)
      throw ConfigError({path + ": larger than " + std::to_string(kMaxTextFileBytes >> 20) +
                         " MiB: not a configuration file"});
  }
  if (in.bad()) throw ConfigError({path + ": cannot read file"});
  return text;
}

void ParseTextFile(const std::string& path, google::protobuf::Message* message) {
  ParseText(ReadTextFile(path), path, message);
}

std::vector<std::string> CheckFieldRules(const google::protobuf::Message& message,
                                         const std::string& origin) {
  std::vector<std::string> problems;
  CheckMessage(message, origin, "", &problems);
  return problems;
}

}  // namespace swarmcare::config
