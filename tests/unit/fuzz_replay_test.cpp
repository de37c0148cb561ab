// Replays the fuzz corpus (fuzz/corpus/, the shipped scenarios) and every crash the fuzzer found
// (fuzz/crashes/) through the fuzz target's function: each input must be accepted or refused
// with a located error, never an unexpected exception (exit 1 without a location), and, in the
// sanitizer build, without a memory or undefined-behaviour report.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "../../fuzz/fuzz_input.hpp"

namespace fs = std::filesystem;

namespace tethys {
namespace {

TEST(FuzzReplay, CorpusAndCrashesAreAcceptedOrRefused) {
  int inputs = 0, refused = 0;
  for (const char* dir : {"fuzz/corpus", "fuzz/crashes", "scenarios"}) {
    const fs::path d = fs::path(TETHYS_SOURCE_DIR) / dir;
    if (!fs::exists(d)) continue;
    for (const auto& entry : fs::directory_iterator(d)) {
      if (!entry.is_regular_file() || entry.path().filename() == "README.md") continue;
      std::ifstream f(entry.path(), std::ios::binary);
      std::stringstream ss;
      ss << f.rdbuf();
      const std::string data = ss.str();
      std::string what;
      const fuzz::Outcome o =
          fuzz::runInput(reinterpret_cast<const uint8_t*>(data.data()), data.size(), &what);
      EXPECT_NE(o, fuzz::Outcome::kUnexpected) << entry.path() << ": " << what;
      // (the seed of the state file's path: a run's state.json, continued)
      if (entry.path().filename() == "continue-from-state.txt")
        EXPECT_EQ(o, fuzz::Outcome::kAccepted) << what;
      if (o == fuzz::Outcome::kRefused) ++refused;
      ++inputs;
    }
  }
  std::printf("%d inputs replayed, %d refused with a location\n", inputs, refused);
  EXPECT_GE(inputs, 19);  // 13 seeds and 6 scenarios at least
}

}  // namespace
}  // namespace tethys
