// A driver for profilers (valgrind --tool=callgrind / cachegrind, perf): repeats the
// state-derivative evaluation of the benchmark's chain, with nothing else in the run worth
// counting. Usage:
//   tethys_profile [links = 101] [modes = 1] [evaluations = 2000] [reel = -1] [environment = 0]
//                  [actuators = 0]
// reel >= 0 profiles the one-reel chain of BM_OneReel and BM_Deployer instead
// (testing::oneReelChain; modes = 1): 0 prescribed, 1 rate control, 2 tension control, 3-6 the
// deployers. environment > 0 puts the chain in BM_Environment's environment of that level
// (testing::withBenchmarkEnvironment); actuators > 0 gives every body BM_BodyActuators' of that
// level (testing::withBodyActuators).
#include <cstdio>
#include <cstdlib>
#include <random>

#include "../tests/support/random_chain.hpp"
#include "tethys/dynamics.hpp"

int main(int argc, char** argv) {
  using namespace tethys;
  const int links = argc > 1 ? std::atoi(argv[1]) : 101;
  const int modes = argc > 2 ? std::atoi(argv[2]) : 1;
  const int evaluations = argc > 3 ? std::atoi(argv[3]) : 2000;
  const int reel = argc > 4 ? std::atoi(argv[4]) : -1;
  const int environment = argc > 5 ? std::atoi(argv[5]) : 0;
  const int actuators = argc > 6 ? std::atoi(argv[6]) : 0;
  SystemSpec spec =
      reel >= 0 ? testing::oneReelChain(links, reel) : testing::benchmarkChain(links, modes);
  if (environment > 0) testing::withBenchmarkEnvironment(spec, environment);
  if (actuators > 0) testing::withBodyActuators(spec, actuators);
  const Model model = compile(spec);
  Workspace ws(model);
  std::mt19937 state_rng(7);
  const VecX y = testing::randomState(model, state_rng);
  VecX ydot = VecX::Zero(model.stateSize());
  double checksum = 0.0;
  for (int i = 0; i < evaluations; ++i) {
    evaluateDerivative(model, ws, 10.0, y.data(), ydot.data());
    checksum += ydot[model.stateSize() - 1];
  }
  // The last derivative's digest, to every digit: two builds that print the same one computed
  // the same numbers (scripts/pic_ratio.py compares them).
  double digest = 0.0;
  for (int i = 0; i < model.stateSize(); ++i) digest += ydot[i] * (i + 1);
  std::printf("%d links, %d modes/dir, %d evaluations, checksum %.6e, digest %.17g\n", links, modes,
              evaluations, checksum, digest);
  return 0;
}
