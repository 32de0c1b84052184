// libFuzzer harness for recorded pushes (HDF5 files of the MIT push dataset, docs/prediction.md): any bytes, written
// to a file, give three N×4 streams or a std::runtime_error with one line naming the file; the streams then give a
// cleaned stream or a std::invalid_argument. The reader reads in a child process (libhdf5 dies on some damaged
// files), so coverage does not guide these mutations: this is a seeded mutation test of what callers get, with the
// sanitizers on the parent's side (the answer's decoding, the cleaning). Built and run by scripts/fuzz.sh.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include "fuzz_util.h"
#include "oms/prediction/mit_push_file.h"

namespace {

void Clean(const oms::prediction::RecordedStream& s, const char* what) {
  try {
    const auto c = oms::prediction::CleanStream(s, what);
    if (c.rows.rows() + c.dropped_nonfinite + c.dropped_out_of_order != s.rows()) std::abort();
    if (!c.rows.allFinite()) std::abort();
  } catch (const std::invalid_argument& e) {
    oms::fuzz::RequireOneLine(e.what());
  }
}

}  // namespace

// libhdf5 asks malloc for whatever a damaged size field says (172 GB, 230 TB): the reading child must see malloc
// refuse, as it does without the sanitizers, not ASan report it, which runs libFuzzer's death callback in the child
// and saves the input as a crash of the fuzzer's own (the child's death is already the answer: an error line)
extern "C" const char* __asan_default_options() { return "allocator_may_return_null=1"; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path =
      (std::filesystem::temp_directory_path() / ("oms_fuzz_mit_" + std::to_string(getpid()) + ".h5")).string();
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  try {
    const oms::prediction::MitPushFile m = oms::prediction::ReadMitPushFile(path);
    Clean(m.tip_pose, "tip_pose");
    Clean(m.object_pose, "object_pose");
    if (m.ft_wrench.rows() > 0) Clean(m.ft_wrench, "ft_wrench");
  } catch (const std::runtime_error& e) {
    oms::fuzz::RequireOneLine(e.what());
  }
  return 0;
}
