// libFuzzer harness for the knowledge base (SQLite, docs/knowledge.md): any bytes, written to a file, either open as
// a store whose reads, whose measured objects and whose next save all work or fail with a std::runtime_error of one
// line — or are refused by Open with one line, the file left byte for byte as it was. Built and run by
// scripts/fuzz.sh.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include "fuzz_util.h"
#include "oms/knowledge/estimate_store.h"
#include "oms/models/object_catalog.h"

namespace {

std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void RemoveAll(const std::string& path) {
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) std::remove((path + suffix).c_str());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path =
      (std::filesystem::temp_directory_path() / ("oms_fuzz_kb_" + std::to_string(getpid()) + ".db")).string();
  static const oms::models::BoxParams catalog = *oms::models::FindCatalogObject("ice-tea");
  RemoveAll(path);
  {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) std::abort();
  }
  const std::string before(reinterpret_cast<const char*>(data), size);
  try {
    oms::knowledge::EstimateStore store = oms::knowledge::EstimateStore::Open(path);
    try {
      for (const std::string& instance : store.Instances()) {
        const auto latest = store.Latest(instance);
        std::vector<oms::knowledge::ParamSource> sources;
        const oms::models::BoxParams b = oms::knowledge::ApplyMeasured(catalog, latest, &sources);
        b.Validate();  // whatever the file holds, the object the robot believes is a valid one
        if (sources.size() < 7) std::abort();
        (void)store.All(instance);
      }
      (void)store.QuickCheck();
      oms::knowledge::StoredEstimate row;
      row.instance = "fuzz";
      row.parameter = "mass_kg";
      row.value = 0.5;
      row.method = "tilt";
      const std::vector<std::int64_t> ids = store.SaveReturningIds({row});
      bool found = false;  // a committed row reads back
      for (const auto& r : store.All("fuzz")) found = found || (r.id == ids.at(0) && r.value == 0.5);
      if (!found) std::abort();
    } catch (const std::runtime_error& e) {
      oms::fuzz::RequireOneLine(e.what());
    }
  } catch (const std::runtime_error& e) {
    oms::fuzz::RequireOneLine(e.what());
    if (Bytes(path) != before) std::abort();  // a refused file is left untouched
  }
  RemoveAll(path);
  return 0;
}
