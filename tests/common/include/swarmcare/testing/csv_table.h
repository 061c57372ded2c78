// A numeric CSV file with a header row, by column name: the simulator's robots.csv and
// people.csv ground truth as the tests read it (every field parsed with strtod; a non-numeric field
// reads as 0).
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <istream>
#include <sstream>
#include <string>
#include <vector>

namespace swarmcare::testing {

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;

  // The column's index; a missing column is a test failure (and index 0).
  int Col(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    ADD_FAILURE() << "no column " << name;
    return 0;
  }

  static CsvTable Parse(std::istream& in) {
    CsvTable csv;
    std::string line;
    std::getline(in, line);
    std::stringstream h(line);
    for (std::string f; std::getline(h, f, ',');) csv.header.push_back(f);
    while (std::getline(in, line)) {
      std::vector<double> row;
      std::stringstream r(line);
      for (std::string f; std::getline(r, f, ',');) row.push_back(std::strtod(f.c_str(), nullptr));
      csv.rows.push_back(row);
    }
    return csv;
  }
  static CsvTable Read(const std::filesystem::path& path) {
    std::ifstream in(path);
    return Parse(in);
  }
};

}  // namespace swarmcare::testing
