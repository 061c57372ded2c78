// A corpus of broken configuration files for a loader: every *.pbtxt in a folder names on its
// first line ("# expect: <text>") a part of the message its rejection must contain. The check is
// the same for every schema (robot configuration, scenarios, ...); the loader is the parameter.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "swarmcare/config/text_config.h"

namespace swarmcare::testing {

// Loads every file with `load` and expects a ConfigError whose message contains the expected text
// and whose every problem line names the file. Returns the number of files checked.
inline int ExpectEveryFileRejected(const std::filesystem::path& folder,
                                   const std::function<void(const std::string&)>& load) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().extension() != ".pbtxt") continue;
    ++files;
    std::ifstream in(entry.path());
    std::string first;
    std::getline(in, first);
    const std::string prefix = "# expect: ";
    if (first.rfind(prefix, 0) != 0) {
      ADD_FAILURE() << entry.path() << " has no '# expect:' line";
      continue;
    }
    const std::string expected = first.substr(prefix.size());
    try {
      load(entry.path().string());
      ADD_FAILURE() << entry.path() << " was accepted";
    } catch (const config::ConfigError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(expected), std::string::npos)
          << entry.path() << "\n  expected to contain: " << expected << "\n  got: " << message;
      for (const std::string& line : e.problems())  // every problem names the file
        EXPECT_EQ(line.rfind(entry.path().string(), 0), 0u) << line;
    }
  }
  return files;
}

}  // namespace swarmcare::testing
