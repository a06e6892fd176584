#pragma once
// Runs a built-in case in-process, as `sphfsi run` would, and returns its run.json.
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "src/app/runner.hpp"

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

}  // namespace sphfsi::testing
