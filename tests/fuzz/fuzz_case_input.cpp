// Fuzz target for hostile input: the bytes are read as a TOML case file and, line by line, as
// --set key=value arguments. Each must be taken or refused with a one-line InputError (exit
// code 2 on the command line); any other exception, a crash, a hang or a sanitizer report is a
// bug. Built as a libFuzzer target with -DSPHFSI_FUZZ=ON (clang), and run over a bounded
// corpus with deterministic mutations by fuzz_corpus in the test suite.
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>

#include "cases/common.hpp"
#include "app/runner.hpp"
#include "src/io/case_file.hpp"
#include "src/scene/geometry.hpp"

namespace {

using namespace sphfsi;

void expect_one_line(const InputError& e) {
  if (std::string(e.what()).find('\n') != std::string::npos) {
    std::cerr << "multi-line error message: " << e.what() << "\n";
    std::abort();
  }
}

/// Builds the scene of accepted parameters when its size is bounded (every spacing at least
/// 4 mm, at most 20000 particles a block, else an InputError), so each input stays fast; the
/// checks a run makes before it starts all run here.
void build_if_small(const CaseInfo& info, const Parameters& p) {
  for (const auto& e : p.entries())
    if (e.name.starts_with("dx") && e.text != "auto" && e.number < 0.004) return;
  max_block_particles() = 2e4;
  check_run_size(p);
  const long dim = read_settings<RunSettings>(p).dim;
  if (dim == 2) check_inside_domain(info.build_2d(p));
  else if (dim == 3 && info.build_3d && read_settings<SphSettings>(p).dx >= 0.02) check_inside_domain(info.build_3d(p));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const CaseFile file = parse_case_text(text, "fuzz.toml");
    const CaseInfo& info = find_case(file.case_name);
    Parameters p = case_parameters(info);
    for (const auto& [key, value] : file.settings) p.set(key, value, "fuzz.toml");
    build_if_small(info, p);
  } catch (const InputError& e) {
    expect_one_line(e);
  }
  try {
    const CaseInfo& info = find_case("elastic-gate");
    Parameters p = case_parameters(info);
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);) {
      const auto [key, value] = parse_setting(line);
      p.set(key, value, "--set");
    }
    build_if_small(info, p);
  } catch (const InputError& e) {
    expect_one_line(e);
  }
  return 0;
}
