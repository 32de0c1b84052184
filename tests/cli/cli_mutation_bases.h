#pragma once

// The valid command lines whose mutants tests/cli/cli_mutation*_test.cc run, one per subcommand and use, with the
// files they read made in a scratch directory.

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <ostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli/cli_mutation.h"
#include "cli/cli_run.h"

namespace oms::testing {

struct MutationBase {
  std::string name;
  std::vector<std::string> args;
  bool simulates = false;  ///< runs a simulation when valid (seconds rather than milliseconds)
};

/// gtest names a parameter in its test's name by this
inline void PrintTo(const MutationBase& base, std::ostream* os) { *os << base.name; }

inline std::vector<MutationBase> MutationBases() {
  return {
      {"objects", {"objects", "--json"}},
      {"describe", {"describe", "ice-tea", "--json"}},
      {"describe_yaml", {"describe", "bar.yaml", "--json"}},
      {"predict_static",
       {"predict-static", "ice-tea", "--face", "-x", "--height", "0.1", "--force", "1", "--offset", "0.01", "--json"}},
      {"plan_height", {"plan-height", "ice-tea", "--mode", "topple", "--finger-diameter", "0.02", "--face", "+y",
                       "--json"}},
      {"limit_surface", {"limit-surface", "ice-tea", "--grid", "8", "--samples", "50", "--json"}},
      {"quasi_static_push", {"push", "ice-tea", "--offset", "0.01", "--speed", "0.05", "--duration", "1", "--json"}},
      {"parse", {"parse", "push the cereal box 10 cm left and turn it 30 degrees", "--json"}},
      {"reach", {"reach", "0.6,-0.4,0.9", "--obstacle", "0.68,-0.3,0.95,0.03", "--json"}},
      {"predict_h5", {"predict", "rec.h5", "--json"}},
      {"predict_log", {"predict", "log.jsonl", "--json"}},
      {"replay", {"replay", "log.jsonl", "--html", "out.html", "--max-samples", "100", "--json"}},
      {"identify", {"identify", "log.jsonl", "--json"}},
      {"topple", {"topple", "ice-tea", "--world", "mujoco", "--seed", "2", "--json"}, true},
      {"slide", {"slide", "ice-tea", "--distance", "0.05", "--seed", "2", "--json"}, true},
      {"calibrate_camera", {"calibrate-camera", "--at", "0.75,-0.25,0", "--seed", "2", "--json"}, true},
      {"simulate", {"simulate", "scenario.yaml", "--world", "ellipsoid", "--seed", "2", "--log", "out.jsonl", "--json"},
       true},
      {"controlled_push",
       {"push", "ice-tea", "--from", "0.9,-0.2,0", "--to", "0.7,-0.1,0", "--world", "ellipsoid", "--seed", "3",
        "--mismatch", "0.1", "--camera-calibration", "none", "--workspace", "0,1.6,-1.2,1.2", "--db", "kb.db",
        "--log", "out.jsonl", "--json"},
       true},
      {"do",
       {"do", "slide the ice tea box 15 cm to the front", "--world", "ellipsoid", "--seed", "2", "--camera-calibration",
        "none", "--json"},
       true},
      {"bench_control",
       {"bench", "control", "--object", "ice-tea", "--trials", "1", "--threads", "1", "--world", "ellipsoid", "--seed",
        "2", "--camera-calibration", "none", "--json"},
       true},
      {"bench_faults",
       {"bench", "faults", "--object", "ice-tea", "--trials", "1", "--faults", "camera_dropout", "--threads", "1",
        "--world", "ellipsoid", "--json"},
       true},
      {"bench_fusion",
       {"bench", "fusion", "--object", "ice-tea", "--trials", "1", "--threads", "1", "--world", "ellipsoid", "--seed",
        "2", "--plot", "plot.svg", "--json"},
       true},
      {"bench_monitor",
       {"bench-monitor", "--object", "ice-tea", "--trials", "1", "--threads", "1", "--seed", "2", "--perturbations",
        "1", "--mismatch", "0.1", "--model-error", "0.1", "--false-alarm", "0.001", "--json"},
       true},
      {"explore", {"explore", "ice-tea", "--repeat", "1", "--seed", "2", "--save", "--db", "kb.db", "--json"}, true},
  };
}

/// The files a base command line reads, made in a scratch directory: an object, a scenario and a recording (copies),
/// and only if the line names them a log and a knowledge base (each a simulated run: seconds under the sanitizers).
class MutationFiles {
 public:
  explicit MutationFiles(const std::vector<std::string>& base) {
    namespace fs = std::filesystem;
    dir = Scratch("mutation");
    fs::create_directories(dir);
    const fs::path src(OMS_SOURCE_DIR);
    fs::copy_file(src / "examples/objects/bar.yaml", fs::path(dir) / "bar.yaml", fs::copy_options::overwrite_existing);
    fs::copy_file(src / "examples/scenarios/push_ellipsoid.yaml", fs::path(dir) / "scenario.yaml",
                  fs::copy_options::overwrite_existing);
    fs::copy_file(src / "fuzz/corpus/mit_push/with_wrench.h5", fs::path(dir) / "rec.h5",
                  fs::copy_options::overwrite_existing);
    for (const char* f : {"bar.yaml", "scenario.yaml", "rec.h5"}) inputs.push_back(dir + "/" + f);
    const auto names = [&](const char* file) { return std::find(base.begin(), base.end(), file) != base.end(); };
    if (names("log.jsonl")) {
      const ArgvRun log = RunOmsArgv({"push", "ice-tea", "--from", "0.9,-0.2,0", "--to", "0.7,-0.1,0", "--world",
                                      "ellipsoid", "--camera-calibration", "none", "--log", "log.jsonl", "--json"},
                                     dir, 600);
      EXPECT_EQ(log.status, 0) << log.err;
      inputs.push_back(dir + "/log.jsonl");
    }
    if (names("kb.db")) {
      fs::remove(fs::path(dir) / "kb.db");
      const ArgvRun kb =
          RunOmsArgv({"explore", "ice-tea", "--repeat", "1", "--save", "--db", "kb.db", "--json"}, dir, 600);
      EXPECT_EQ(kb.status, 0) << kb.err;
    }
  }
  std::string dir;
  std::vector<std::string> inputs;  ///< the files no mutant may change
};

/// Runs every mutant and checks the rules, then that no input file changed.
inline void RunMutants(const std::vector<std::string>& base, const std::vector<Mutant>& mutants, double timeout_s) {
  const MutationFiles files(base);
  std::vector<std::string> before;
  for (const auto& f : files.inputs) before.push_back(FileBytes(f));
  int refused = 0;
  for (const auto& m : mutants) {
    const ArgvRun r = RunOmsArgv(m.args, files.dir, timeout_s);
    CheckMutant(m, r);
    refused += r.status != 0;
    if (::testing::Test::HasFatalFailure()) return;
  }
  std::cout << mutants.size() << " mutants: " << refused << " refused in one line, " << mutants.size() - refused
            << " ran to a sound report\n";
  for (size_t k = 0; k < files.inputs.size(); ++k)
    EXPECT_EQ(FileBytes(files.inputs[k]), before[k]) << files.inputs[k] << " changed";
  // most mutants are bad command lines: a rule that let them all through would show here
  EXPECT_GT(refused, static_cast<int>(mutants.size()) / 2);
}

}  // namespace oms::testing
