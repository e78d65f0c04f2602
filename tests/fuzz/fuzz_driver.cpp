// Stand-alone driver for the fuzz targets when they are not built with libFuzzer (GCC, the
// host and asan presets): runs every input named on the command line (files, or folders of
// files), then --runs seeded mutations of them (tests/testing/mutate.h), through the same
// LLVMFuzzerTestOneInput. In CI under ASan + UBSan this is the regression floor; the `fuzz`
// preset (clang, libFuzzer) explores coverage-guided from the same corpus.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "testing/mutate.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

void Run(const std::string& s) {
  LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
}

bool Load(const std::filesystem::path& p, std::vector<std::string>& out) {
  std::ifstream f(p, std::ios::binary);
  if (!f) return false;
  std::stringstream ss;
  ss << f.rdbuf();
  out.push_back(ss.str());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  long runs = 1000;
  unsigned seed = 1;
  std::vector<std::string> inputs;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc) {
      runs = std::strtol(argv[++i], nullptr, 10);
    } else if (a == "--seed" && i + 1 < argc) {
      seed = static_cast<unsigned>(std::strtoul(argv[++i], nullptr, 10));
    } else if (a == "--help" || a == "-h") {
      std::printf("usage: %s [--runs N] [--seed S] FILE|DIR...\n", argv[0]);
      return 0;
    } else if (std::filesystem::is_directory(a)) {
      std::vector<std::filesystem::path> files;
      for (const auto& e : std::filesystem::recursive_directory_iterator(a))
        if (e.is_regular_file()) files.push_back(e.path());
      std::sort(files.begin(), files.end());
      for (const auto& f : files) Load(f, inputs);
    } else if (!Load(a, inputs)) {
      std::fprintf(stderr, "%s: cannot read %s\n", argv[0], a.c_str());
      return 2;
    }
  }
  inputs.push_back("");  // the empty input is always a case
  for (const std::string& s : inputs) Run(s);
  std::mt19937 rng(seed);
  for (long r = 0; r < runs; ++r) {
    std::string m = inputs[rng() % inputs.size()];
    const int rounds = 1 + static_cast<int>(rng() % 3);
    for (int k = 0; k < rounds; ++k) m = gw::testing::Mutate(m, rng);
    Run(m);
  }
  std::printf("%s: %zu corpus inputs + %ld mutations (seed %u): no crash\n", argv[0], inputs.size(), runs, seed);
  return 0;
}
