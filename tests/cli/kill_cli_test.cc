// Killed mid-run (docs/faults.md): `oms push --log` leaves a log that reads up to its last complete record, and
// `oms explore --save` a knowledge base with every row committed before.
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "cli/cli_run.h"
#include "oms/knowledge/estimate_store.h"
#include "oms/sim/log_reader.h"

namespace {

using oms::testing::Scratch;

TEST(KillCli, AKilledPushLeavesALogReadableUpToItsLastCompleteRecord) {
  const std::string log = Scratch("killed_push.jsonl");
  std::filesystem::remove(log);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    // the child: the main job with a log (about 6 MB, written through the push's ~1 s of computing)
    execl(OMS_CLI, OMS_CLI, "push", "ice-tea", "--from", "0.96,-0.28,0", "--to", "0.7,-0.12,0", "--log", log.c_str(),
          "--json", static_cast<char*>(nullptr));
    _exit(127);
  }
  // kill it once the log holds 200 kB, a few per cent of the whole: it is mid-write
  std::error_code ec;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < deadline) {
    const auto size = std::filesystem::file_size(log, ec);
    if (!ec && size >= 200000) break;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the push ended before it was killed: the test did not test anything";
  EXPECT_EQ(WTERMSIG(status), SIGKILL);
  // the log reads: the header and every complete record, at most the last line torn
  const oms::sim::SimLog read = oms::sim::ReadSimLogFile(log);
  std::ifstream in(log, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  ASSERT_GE(bytes.size(), 200000u);
  const bool ends_with_newline = bytes.back() == '\n';
  // a torn last line is dropped (unless the cut fell just before its newline, where the line is whole)
  if (ends_with_newline) {
    EXPECT_FALSE(read.truncated_last_line);
  }
  EXPECT_GT(read.force.size() + read.finger.size() + read.camera.size(), 100u);
  EXPECT_EQ(read.header.String("object"), "ice-tea");
}

// A killed `oms explore --save` keeps every row committed before: the store opens, passes its integrity check and
// holds the earlier measurement; nothing half-written is left
TEST(KillCli, AKilledExploreKeepsEveryCommittedRow) {
  const std::string db = Scratch("killed_explore.sqlite");
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(db + suffix);
  {
    auto store = oms::knowledge::EstimateStore::Open(db);
    oms::knowledge::StoredEstimate row;
    row.instance = "ice-tea";
    row.parameter = "mass_kg";
    row.value = 0.42;
    row.method = "tilt";
    store.Save({row});
  }
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl(OMS_CLI, OMS_CLI, "explore", "ice-tea", "--save", "--db", db.c_str(), "--json",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // the exploration takes about 17 s of computing: kill it 1 s in, amid the measurements
  std::this_thread::sleep_for(std::chrono::seconds(1));
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the exploration ended before it was killed";
  auto store = oms::knowledge::EstimateStore::Open(db);
  EXPECT_EQ(store.QuickCheck(), "ok");
  const auto rows = store.All("ice-tea");
  ASSERT_GE(rows.size(), 1u);
  EXPECT_EQ(rows.front().parameter, "mass_kg");
  EXPECT_DOUBLE_EQ(rows.front().value, 0.42);
}

}  // namespace
