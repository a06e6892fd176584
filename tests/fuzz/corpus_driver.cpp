// A bounded, repeatable stand-in for a fuzzing campaign in the test suite: runs the fuzz target
// (fuzz_case_input.cpp) over every file of a corpus folder and over deterministic mutations of
// each: bytes flipped, dropped or repeated, values replaced by hostile ones, seeds spliced.
//   fuzz_corpus CORPUS_DIR [MUTATIONS_PER_SEED]
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

void run(const std::string& input) {
  LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(input.data()), input.size());
}

std::string mutate(std::string s, const std::vector<std::string>& seeds, std::mt19937_64& rng) {
  static const std::vector<std::string> hostile = {
      "0", "-1", "-0", "1e308", "1e-308", "1e999", "nan", "inf", "-inf", "\"auto\"", "auto", "true", "\"\"",
      "[]", "{}", "[1, [2]]", "0x7fffffffffffffff", "-9223372036854775808", "\"a\\nb\"", "=", "\n", "\"",
      "'''", "[[x]]", "[case]", "\xff\xfe", "1e-9", "3e7", "2", "erk:ARKODE_NOPE", "\"erk:\"", "\"pc\""};
  auto pick = [&](std::size_t n) { return std::size_t(rng() % std::max<std::size_t>(n, 1)); };
  const int edits = 1 + int(rng() % 4);
  for (int e = 0; e < edits; ++e) {
    const std::size_t at = pick(s.size() + 1);
    switch (rng() % 6) {
      case 0:  // flip a bit
        if (!s.empty()) s[pick(s.size())] ^= char(1u << (rng() % 8));
        break;
      case 1:  // drop a run of bytes
        s.erase(std::min(at, s.size()), pick(16));
        break;
      case 2:  // repeat a run of bytes
        s.insert(std::min(at, s.size()), s.substr(std::min(at, s.size()), pick(32)));
        break;
      case 3: {  // replace the value after an '=' by a hostile one
        const auto eq = s.find('=', at);
        if (eq == std::string::npos) break;
        const auto end = s.find('\n', eq);
        s.replace(eq + 1, (end == std::string::npos ? s.size() : end) - eq - 1, " " + hostile[pick(hostile.size())]);
        break;
      }
      case 4:  // insert a hostile token anywhere
        s.insert(std::min(at, s.size()), hostile[pick(hostile.size())]);
        break;
      case 5: {  // splice in a piece of another seed
        const std::string& other = seeds[pick(seeds.size())];
        const std::size_t from = pick(other.size() + 1);
        s.insert(std::min(at, s.size()), other.substr(from, pick(64)));
        break;
      }
    }
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: fuzz_corpus CORPUS_DIR [MUTATIONS_PER_SEED]\n";
    return 2;
  }
  const long mutations = argc > 2 ? std::stol(argv[2]) : 200;
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(argv[1])) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  std::vector<std::string> seeds;
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    seeds.push_back(text.str());
  }
  std::mt19937_64 rng(20261213);
  long inputs = 0;
  for (const auto& seed : seeds) {
    run(seed);
    ++inputs;
    for (long k = 0; k < mutations; ++k, ++inputs) run(mutate(seed, seeds, rng));
  }
  std::cout << "fuzz_corpus: " << inputs << " inputs from " << seeds.size() << " seeds, no failure\n";
  return 0;
}
