#pragma once
// Runs a built-in case in-process, as `sphfsi run` would, and returns its run.json.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "app/runner.hpp"

namespace sphfsi::testing {

inline std::string run_folder(const std::string& tag) {
  const auto dir = std::filesystem::temp_directory_path() / "sphfsi-tests" / tag;
  std::filesystem::create_directories(dir.parent_path());
  return dir.string();
}

inline nlohmann::json run_case(const std::string& name, std::vector<std::pair<std::string, std::string>> sets,
                               const std::string& tag, int threads = 0, int* exit_code = nullptr) {
  RunOptions o;
  o.case_or_file = name;
  o.out_dir = run_folder(tag);
  o.sets = std::move(sets);
  o.threads = threads;
  o.quiet = true;
  o.overwrite = true;
  o.plot = false;
  const int code = run_command(o);
  if (exit_code) *exit_code = code;
  std::ifstream in(o.out_dir + "/run.json");
  return nlohmann::json::parse(in);
}

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// One column of a run's probes.csv.
inline std::vector<double> probe_column(const std::string& tag, const std::string& name) {
  std::ifstream in(run_folder(tag) + "/probes.csv");
  std::string line, cell;
  std::getline(in, line);
  std::size_t index = 0, k = 0;
  bool found = false;
  for (std::stringstream header(line); std::getline(header, cell, ','); ++k)
    if (cell == name) index = k, found = true;
  if (!found) throw std::runtime_error("no probe column " + name);
  std::vector<double> values;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    for (k = 0; std::getline(row, cell, ','); ++k)
      if (k == index) values.push_back(std::stod(cell));
  }
  return values;
}

}  // namespace sphfsi::testing
