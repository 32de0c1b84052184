#include "oms/knowledge/estimate_store.h"

#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_util.h"

namespace oms::knowledge {
namespace {

namespace fs = std::filesystem;
using oms::testing::ThrownMessage;

// a fresh directory per test, removed at its end
class EstimateStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(::testing::TempDir()) /
           ("oms_store_" + std::to_string(getpid()) + "_" + info->test_suite_name() + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string File(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

StoredEstimate Row(std::string instance, std::string parameter, double value, double std = 0.01,
                   std::string method = "tilt", std::string time_utc = "", std::uint64_t seed = 7) {
  StoredEstimate e;
  e.instance = std::move(instance);
  e.parameter = std::move(parameter);
  e.value = value;
  e.std = std;
  e.method = std::move(method);
  e.time_utc = std::move(time_utc);
  e.seed = seed;
  return e;
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// the message of the std::runtime_error f() throws, or "<no exception>"
template <typename F>
std::string RuntimeMessage(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return std::string("<invalid_argument> ") + e.what();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "<no exception>";
}

// a real knowledge base with `n` rows, closed (its WAL checkpointed into the file)
void MakeDatabase(const std::string& path, int n) {
  auto store = EstimateStore::Open(path);
  std::vector<StoredEstimate> rows;
  for (int i = 0; i < n; ++i) {
    rows.push_back(Row("instance-" + std::to_string(i % 7), "mass_kg", 0.1 * i, 0.01, "tilt",
                       "2026-12-15T05:00:00.000Z", static_cast<std::uint64_t>(i)));
  }
  store.Save(rows);
}

// reads from `fd` until `count` whole int64 values arrived or the writer closed the pipe; `pending` keeps the
// bytes of a value not yet complete
void ReadIds(int fd, std::vector<std::int64_t>* ids, std::size_t count, std::string* pending) {
  char buffer[512];
  while (ids->size() < count) {
    const ssize_t got = read(fd, buffer, sizeof buffer);
    if (got <= 0) break;
    pending->append(buffer, static_cast<std::size_t>(got));
    while (pending->size() >= sizeof(std::int64_t)) {
      std::int64_t id = 0;
      std::memcpy(&id, pending->data(), sizeof id);
      ids->push_back(id);
      pending->erase(0, sizeof id);
    }
  }
}

TEST_F(EstimateStoreTest, RoundTripKeepsEveryField) {
  const std::string db = File("kb.sqlite");
  std::vector<std::int64_t> ids;
  {
    auto store = EstimateStore::Open(db);
    EXPECT_EQ(store.path(), db);
    EXPECT_TRUE(store.All("ice-tea").empty());
    ids = store.SaveReturningIds({Row("ice-tea", "mass_kg", 0.4231, 0.0123, "tilt", "2026-12-15T05:04:16.123Z", 42),
                                  Row("ice-tea", "mu_table_static", 0.3125, 0.02, "slide", "", 0xFFFFFFFFFFFFFFF0ULL),
                                  Row("coffee", "c_m", -1.5e-300, 0.0, "identify", "2026-01-01T00:00:00Z", 0)});
  }
  ASSERT_EQ(ids.size(), 3u);
  EXPECT_EQ(ids[1], ids[0] + 1);
  EXPECT_EQ(ids[2], ids[1] + 1);

  auto store = EstimateStore::Open(db);  // reopened: the rows are on disk
  const auto tea = store.All("ice-tea");
  ASSERT_EQ(tea.size(), 2u);
  EXPECT_EQ(tea[0].id, ids[0]);
  EXPECT_EQ(tea[0].instance, "ice-tea");
  EXPECT_EQ(tea[0].parameter, "mass_kg");
  EXPECT_EQ(tea[0].value, 0.4231);  // bit-exact: SQLite REAL is an IEEE double
  EXPECT_EQ(tea[0].std, 0.0123);
  EXPECT_EQ(tea[0].method, "tilt");
  EXPECT_EQ(tea[0].time_utc, "2026-12-15T05:04:16.123Z");
  EXPECT_EQ(tea[0].seed, 42u);
  EXPECT_EQ(tea[1].id, ids[1]);
  EXPECT_EQ(tea[1].value, 0.3125);
  EXPECT_EQ(tea[1].seed, 0xFFFFFFFFFFFFFFF0ULL);  // above INT64_MAX: stored by its bits
  EXPECT_TRUE(IsIsoUtc(tea[1].time_utc)) << tea[1].time_utc;  // set by Save
  EXPECT_EQ(tea[1].time_utc.size(), 24u);
  const auto coffee = store.All("coffee");
  ASSERT_EQ(coffee.size(), 1u);
  EXPECT_EQ(coffee[0].value, -1.5e-300);
  EXPECT_EQ(coffee[0].time_utc, "2026-01-01T00:00:00Z");
  EXPECT_EQ(store.Instances(), (std::vector<std::string>{"coffee", "ice-tea"}));
  EXPECT_EQ(store.QuickCheck(), "ok");
  EXPECT_TRUE(store.All("cereal").empty());
}

TEST_F(EstimateStoreTest, AllIsOldestFirstAndLatestPicksTheNewestPerParameter) {
  auto store = EstimateStore::Open(File("kb.sqlite"));
  // inserted out of time order; equal times are ordered by id; "…:16Z" is older than "…:16.5Z"
  store.Save({Row("tea", "mass_kg", 1.0, 0.1, "tilt", "2026-12-15T06:00:00Z"),
              Row("tea", "mass_kg", 2.0, 0.1, "tilt", "2026-12-15T05:00:00Z"),
              Row("tea", "mu_table_static", 0.30, 0.1, "slide", "2026-12-15T05:00:16.5Z"),
              Row("tea", "mu_table_static", 0.31, 0.1, "slide", "2026-12-15T05:00:16Z"),
              Row("tea", "c_m", 0.02, 0.0, "identify", "2026-12-15T05:00:00Z"),
              Row("tea", "c_m", 0.03, 0.0, "identify", "2026-12-15T05:00:00Z"),
              Row("other", "mass_kg", 9.0, 0.1, "tilt", "2027-01-01T00:00:00Z")});
  const auto all = store.All("tea");
  ASSERT_EQ(all.size(), 6u);
  std::vector<double> order;
  for (const auto& r : all) order.push_back(r.value);
  EXPECT_EQ(order, (std::vector<double>{2.0, 0.02, 0.03, 0.31, 0.30, 1.0}));

  const auto latest = store.Latest("tea");
  ASSERT_EQ(latest.size(), 3u);
  EXPECT_EQ(latest[0].parameter, "c_m");
  EXPECT_EQ(latest[0].value, 0.03);  // same time: the larger id
  EXPECT_EQ(latest[1].parameter, "mass_kg");
  EXPECT_EQ(latest[1].value, 1.0);  // newest by time although saved first
  EXPECT_EQ(latest[2].parameter, "mu_table_static");
  EXPECT_EQ(latest[2].value, 0.30);

  // a later Save with the current time supersedes
  store.Save({Row("tea", "mass_kg", 3.0, 0.1, "tilt", "2026-12-15T07:00:00.000000001Z")});
  EXPECT_EQ(store.Latest("tea")[1].value, 3.0);
  EXPECT_TRUE(store.Latest("nobody").empty());
}

TEST_F(EstimateStoreTest, SaveIsAllOrNone) {
  const std::string db = File("kb.sqlite");
  auto store = EstimateStore::Open(db);
  store.Save({Row("tea", "mass_kg", 0.5)});
  // one bad row among good ones: nothing is written, and the message names the row and the value
  const auto bad = [&](StoredEstimate r) {
    return ThrownMessage([&] { store.Save({Row("tea", "mass_kg", 0.6), Row("tea", "mu_table_static", 0.3), r}); });
  };
  EXPECT_EQ(bad(Row("tea", "mu_table_kinetic", 0.2, -0.01)),
            "estimate row 2 (tea mu_table_kinetic): std must be finite and >= 0, got -0.01");
  EXPECT_EQ(bad(Row("", "mass_kg", 0.2)), "estimate row 2 ( mass_kg): instance is empty");
  EXPECT_EQ(bad(Row("tea", "", 0.2)), "estimate row 2 (tea ): parameter is empty");
  EXPECT_EQ(bad(Row("tea", "mass_kg", std::nan(""))), "estimate row 2 (tea mass_kg): value must be finite, got nan");
  EXPECT_EQ(bad(Row("tea", "mass_kg", 0.2, INFINITY)),
            "estimate row 2 (tea mass_kg): std must be finite and >= 0, got inf");
  EXPECT_EQ(bad(Row("tea", "mass_kg", 0.2, 0.0, "tilt", "2026-12-15 05:04:16")),
            "estimate row 2 (tea mass_kg): time_utc must be ISO 8601 UTC like 2026-12-15T05:04:16.123Z, got "
            "'2026-12-15 05:04:16'");
  ASSERT_EQ(store.All("tea").size(), 1u);

  // a write that fails inside the transaction (the file is locked by another writer) leaves nothing either
  auto other = EstimateStore::Open(db);
  other.HoldWriteLockForTesting();
  const std::string msg = RuntimeMessage([&] { store.Save({Row("tea", "mass_kg", 0.7), Row("tea", "c_m", 0.1)}); });
  EXPECT_EQ(msg, "knowledge base '" + db + "': is locked by another writer (gave up after 1000 ms)");
  other.ReleaseWriteLockForTesting();
  EXPECT_EQ(store.All("tea").size(), 1u);
  store.Save({Row("tea", "mass_kg", 0.7), Row("tea", "c_m", 0.1)});  // and works once the lock is gone
  EXPECT_EQ(store.All("tea").size(), 3u);
  EXPECT_EQ(other.All("tea").size(), 3u);
  store.Save({});  // nothing to do
  EXPECT_EQ(store.All("tea").size(), 3u);
}

TEST_F(EstimateStoreTest, IsoUtcTimes) {
  EXPECT_TRUE(IsIsoUtc("2026-12-15T05:04:16Z"));
  EXPECT_TRUE(IsIsoUtc("2026-12-15T05:04:16.1Z"));
  EXPECT_TRUE(IsIsoUtc("2026-12-15T23:59:60.123456789Z"));
  EXPECT_FALSE(IsIsoUtc("2026-12-15T05:04:16"));
  EXPECT_FALSE(IsIsoUtc("2026-12-15T05:04:16+00:00"));
  EXPECT_FALSE(IsIsoUtc("2026-13-15T05:04:16Z"));
  EXPECT_FALSE(IsIsoUtc("2026-12-15T24:04:16Z"));
  EXPECT_FALSE(IsIsoUtc("2026-12-15T05:04:16.Z"));
  EXPECT_FALSE(IsIsoUtc("2026-12-15T05:04:16.1234567890Z"));
  EXPECT_FALSE(IsIsoUtc("26-12-15T05:04:16Z"));
  const std::string now = CurrentTimeUtc();
  EXPECT_TRUE(IsIsoUtc(now)) << now;
  EXPECT_GE(now, std::string("2024-01-01T00:00:00.000Z"));
}

TEST_F(EstimateStoreTest, NonDatabaseAndCorruptFilesAreRefusedAndLeftByteIdentical) {
  std::mt19937_64 rng(20261215);
  std::string random(8192, '\0');
  for (char& c : random) c = static_cast<char>(rng() & 0xff);

  MakeDatabase(File("real.sqlite"), 400);
  const std::string real = ReadBytes(File("real.sqlite"));
  ASSERT_GE(real.size(), 4u * 4096u);  // several pages
  ASSERT_EQ(real.substr(0, 16), std::string("SQLite format 3\0", 16));
  std::string scribbled = real;  // a valid header over pages of noise
  for (std::size_t i = 4096; i < scribbled.size(); ++i) scribbled[i] = static_cast<char>(rng() & 0xff);

  const struct {
    const char* name;
    std::string bytes;
    const char* problem;
  } cases[] = {
      {"random.sqlite", random, "is not an SQLite database (file left unchanged)"},
      {"notes.txt", "mass_kg: 0.42\nmu_table_static: 0.3\n", "is not an SQLite database (file left unchanged)"},
      {"short.txt", "hi\n", "is not an SQLite database (file left unchanged)"},
      {"half.sqlite", real.substr(0, real.size() / 2), "is corrupt"},
      {"two_pages.sqlite", real.substr(0, 2 * 4096), "is corrupt"},
      {"header_only.sqlite", real.substr(0, 100), "is corrupt"},
      {"scribbled.sqlite", scribbled, "is corrupt"},
      // the fuzzer's finds: the check answers on several lines, and the message stays one; an index that disagrees
      // with its table, which quick_check does not see (a committed row did not read back)
      {"found_quick_check_lines.db",
       ReadBytes(std::string(OMS_SOURCE_DIR) + "/fuzz/corpus/estimate_store/found_quick_check_lines.db"),
       "is corrupt: integrity_check says *** in database main ***\\n"},
      {"found_index_disagrees.db",
       ReadBytes(std::string(OMS_SOURCE_DIR) + "/fuzz/corpus/estimate_store/found_index_disagrees.db"),
       "is corrupt: integrity_check says"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = File(c.name);
    WriteBytes(path, c.bytes);
    const std::string msg = RuntimeMessage([&] { EstimateStore::Open(path); });
    EXPECT_EQ(msg.rfind("knowledge base '" + path + "': " + c.problem, 0), 0u) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    EXPECT_EQ(ReadBytes(path), c.bytes);  // byte for byte
    EXPECT_FALSE(fs::exists(path + "-wal"));
    EXPECT_FALSE(fs::exists(path + "-journal"));
  }
  // the original, intact, still opens
  auto store = EstimateStore::Open(File("real.sqlite"));
  EXPECT_EQ(store.All("instance-3").size(), 57u);
}

TEST_F(EstimateStoreTest, ForeignOrNewerOrAlteredSchemasAreRefused) {
  MakeDatabase(File("real.sqlite"), 3);
  const std::string real = ReadBytes(File("real.sqlite"));
  const auto refused = [&](const std::string& name, const std::string& bytes) {
    const std::string path = File(name);
    WriteBytes(path, bytes);
    const std::string msg = RuntimeMessage([&] { EstimateStore::Open(path); });
    EXPECT_EQ(ReadBytes(path), bytes) << name;
    const std::string prefix = "knowledge base '" + path + "': ";
    return msg.rfind(prefix, 0) == 0 ? msg.substr(prefix.size()) : msg;
  };
  // the header's user_version (offset 60) and application_id (offset 68), big-endian
  std::string newer = real;
  newer[63] = 2;
  EXPECT_EQ(refused("newer.sqlite", newer), "has schema version 2, newer than the version 1 this program knows");
  std::string older = real;
  older[63] = 0;
  EXPECT_EQ(refused("older.sqlite", older), "has unknown schema version 0");
  std::string foreign = real;
  foreign[68] = 0;
  foreign[69] = 0;
  foreign[70] = 0;
  foreign[71] = 1;
  EXPECT_EQ(refused("foreign.sqlite", foreign),
            "is an SQLite database but not an oms knowledge base (application_id 1, 3 schema objects)");
  // a column renamed in the stored CREATE TABLE text (same length, so the file stays a valid database)
  std::string altered = real;
  const std::size_t at = altered.find("method TEXT");
  ASSERT_NE(at, std::string::npos);
  ASSERT_EQ(altered.find("method TEXT", at + 1), std::string::npos);
  altered.replace(at, 6, "methxd");
  EXPECT_EQ(refused("altered.sqlite", altered), "table estimate: column 5 is 'methxd TEXT', expected 'method TEXT'");
}

TEST_F(EstimateStoreTest, OpenFailuresNameTheFileAndLeaveNothingBehind) {
  const std::string missing_dir = File("no/such/dir/kb.sqlite");
  const std::string msg = RuntimeMessage([&] { EstimateStore::Open(missing_dir); });
  EXPECT_EQ(msg.rfind("knowledge base '" + missing_dir + "': cannot be opened: ", 0), 0u) << msg;
  EXPECT_FALSE(fs::exists(File("no")));

  EXPECT_EQ(RuntimeMessage([&] { EstimateStore::Open(dir_.string()); }),
            "knowledge base '" + dir_.string() + "': is a directory, not a database file");
  EXPECT_EQ(RuntimeMessage([&] { EstimateStore::Open(""); }), "<invalid_argument> knowledge base path is empty");

  // a fresh create that fails half-way (its WAL cannot be made: a directory has that name) leaves no file
  const std::string blocked = File("blocked.sqlite");
  fs::create_directory(blocked + "-wal");
  const std::string msg2 = RuntimeMessage([&] { EstimateStore::Open(blocked); });
  EXPECT_EQ(msg2, "knowledge base '" + blocked + "': cannot be read or written: disk I/O error");
  EXPECT_FALSE(fs::exists(blocked));
  EXPECT_TRUE(fs::is_directory(blocked + "-wal"));  // not ours: left alone

  // an existing empty file is an empty database: it gets the schema
  const std::string empty = File("empty.sqlite");
  WriteBytes(empty, "");
  auto store = EstimateStore::Open(empty);
  store.Save({Row("tea", "mass_kg", 0.4)});
  EXPECT_EQ(EstimateStore::Open(empty).All("tea").size(), 1u);
}

TEST_F(EstimateStoreTest, MovedStoreKeepsItsConnection) {
  auto a = EstimateStore::Open(File("kb.sqlite"));
  EstimateStore b = std::move(a);
  b.Save({Row("tea", "mass_kg", 0.4)});
  EXPECT_EQ(b.path(), File("kb.sqlite"));
  EXPECT_EQ(a.path(), "");  // NOLINT(bugprone-use-after-move): the documented moved-from state
  EXPECT_THROW(a.All("tea"), std::logic_error);
  auto c = EstimateStore::Open(File("other.sqlite"));
  c = std::move(b);
  EXPECT_EQ(c.All("tea").size(), 1u);
}

TEST_F(EstimateStoreTest, OpenReportsALockHeldByAnotherConnection) {
  const std::string db = File("kb.sqlite");
  auto holder = EstimateStore::Open(db);
  holder.Save({Row("tea", "mass_kg", 0.4)});
  holder.HoldWriteLockForTesting();
  EXPECT_EQ(RuntimeMessage([&] { EstimateStore::Open(db); }),
            "knowledge base '" + db + "': is locked by another writer (gave up after 1000 ms)");
  holder.ReleaseWriteLockForTesting();
  auto store = EstimateStore::Open(db);
  EXPECT_EQ(store.All("tea").size(), 1u);
}

TEST_F(EstimateStoreTest, OpenReportsALockHeldByAnotherProcess) {
  const std::string db = File("kb.sqlite");
  MakeDatabase(db, 5);
  int locked[2], release[2];
  ASSERT_EQ(pipe(locked), 0);
  ASSERT_EQ(pipe(release), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // the child takes the write lock, says so, and holds it until told to let go
    close(locked[0]);
    close(release[1]);
    char byte = 0;
    try {
      auto store = EstimateStore::Open(db);
      store.HoldWriteLockForTesting();
      if (write(locked[1], "L", 1) != 1) _exit(3);
      if (read(release[0], &byte, 1) != 1) _exit(4);
      store.ReleaseWriteLockForTesting();
    } catch (...) {
      _exit(2);
    }
    _exit(0);
  }
  close(locked[1]);
  close(release[0]);
  char byte = 0;
  ASSERT_EQ(read(locked[0], &byte, 1), 1);
  EXPECT_EQ(RuntimeMessage([&] { EstimateStore::Open(db); }),
            "knowledge base '" + db + "': is locked by another writer (gave up after 1000 ms)");
  EXPECT_EQ(write(release[1], "R", 1), 1);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  close(locked[0]);
  close(release[1]);
  EXPECT_EQ(EstimateStore::Open(db).All("instance-0").size(), 1u);
}

// a child saves in a loop and reports each committed id; it is SIGKILLed mid-stream
struct KillRun {
  std::vector<std::int64_t> reported;
  int status = 0;
};

KillRun SaveUntilKilled(const std::string& db, std::size_t rows_per_save, std::size_t kill_after) {
  EstimateStore::Open(db);  // created before the fork: no connection crosses it
  int fds[2];
  KillRun run;
  if (pipe(fds) != 0) return run;
  const pid_t child = fork();
  if (child < 0) return run;
  if (child == 0) {
    close(fds[0]);
    try {
      auto store = EstimateStore::Open(db);
      for (std::uint64_t save = 0; save < 1000000; ++save) {
        std::vector<StoredEstimate> rows;
        for (std::size_t k = 0; k < rows_per_save; ++k) {
          rows.push_back(Row("killed", "mass_kg", static_cast<double>(save), 0.0, "tilt", "", save));
        }
        const std::int64_t last = store.SaveReturningIds(rows).back();
        if (write(fds[1], &last, sizeof last) != sizeof last) _exit(3);
      }
    } catch (...) {
      _exit(2);
    }
    _exit(0);
  }
  close(fds[1]);
  std::string pending;
  ReadIds(fds[0], &run.reported, kill_after, &pending);
  kill(child, SIGKILL);
  waitpid(child, &run.status, 0);
  ReadIds(fds[0], &run.reported, SIZE_MAX, &pending);  // what it wrote before dying
  close(fds[0]);
  return run;
}

TEST_F(EstimateStoreTest, SigkillMidWriteKeepsEveryCommittedRow) {
  const std::string db = File("kb.sqlite");
  const KillRun run = SaveUntilKilled(db, 1, 50);
  EXPECT_TRUE(WIFSIGNALED(run.status) && WTERMSIG(run.status) == SIGKILL) << run.status;
  ASSERT_GE(run.reported.size(), 50u);

  auto store = EstimateStore::Open(db);  // recovers the WAL; Open runs quick_check too
  EXPECT_EQ(store.QuickCheck(), "ok");
  const auto rows = store.All("killed");
  std::set<std::int64_t> present;
  for (const auto& r : rows) present.insert(r.id);
  for (std::int64_t id : run.reported) EXPECT_TRUE(present.count(id)) << "committed id " << id << " lost";
  EXPECT_GE(rows.size(), run.reported.size());
  EXPECT_LE(rows.size(), run.reported.size() + 1);  // at most the commit it was killed before reporting
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].id, static_cast<std::int64_t>(i + 1));
    EXPECT_EQ(rows[i].seed, i);
    EXPECT_EQ(rows[i].value, static_cast<double>(i));
  }
  store.Save({Row("killed", "c_m", 0.02)});  // and the file takes new rows
  EXPECT_EQ(store.All("killed").size(), rows.size() + 1);
}

TEST_F(EstimateStoreTest, SigkillMidWriteLeavesEachSaveWholeOrAbsent) {
  const std::string db = File("kb.sqlite");
  constexpr std::size_t kRows = 25;
  const KillRun run = SaveUntilKilled(db, kRows, 30);
  ASSERT_GE(run.reported.size(), 30u);
  auto store = EstimateStore::Open(db);
  EXPECT_EQ(store.QuickCheck(), "ok");
  std::map<std::uint64_t, std::size_t> rows_per_save;
  for (const auto& r : store.All("killed")) ++rows_per_save[r.seed];
  EXPECT_GE(rows_per_save.size(), run.reported.size());
  for (const auto& [save, n] : rows_per_save) EXPECT_EQ(n, kRows) << "save " << save << " is partial";
  std::set<std::int64_t> present;
  for (const auto& r : store.All("killed")) present.insert(r.id);
  for (std::int64_t id : run.reported) EXPECT_TRUE(present.count(id)) << "committed id " << id << " lost";
}

// a box like the catalog's ice-tea, with round numbers
models::BoxParams Catalog() {
  models::BoxParams p;
  p.name = "ice-tea";
  p.dimensions_m = Eigen::Vector3d(0.09, 0.08, 0.23);
  p.mass_kg = 0.42;
  p.com_offset_m = Eigen::Vector3d(0.0, 0.0, 0.01);
  p.mu_table = {0.30, 0.27};
  p.mu_finger = {0.70, 0.57};
  return p;
}

TEST_F(EstimateStoreTest, ApplyMeasuredOverridesWhatWasMeasuredAndSaysWhere) {
  const std::vector<StoredEstimate> latest = {
      Row("ice-tea", "mass_kg", 0.5, 0.012, "tilt", "2026-12-15T05:00:00Z"),
      Row("ice-tea", "mu_table_static", 0.35, 0.02, "slide", "2026-12-15T05:01:00Z"),
      Row("ice-tea", "cop_offset_x_m", 0.01, 0.002, "poke", "2026-12-15T05:02:00Z"),
      Row("ice-tea", "cop_offset_y_m", -0.015, 0.003, "poke", "2026-12-15T05:02:00Z"),
      Row("ice-tea", "c_m", 0.031, 0.001, "identify", "2026-12-15T05:03:00Z"),
      Row("ice-tea", "colour", 3.0, 0.0, "camera", "2026-12-15T05:03:00Z"),
  };
  std::vector<ParamSource> sources = {{"stale", 1.0, "x"}};
  const models::BoxParams p = ApplyMeasured(Catalog(), latest, &sources);
  EXPECT_EQ(p.name, "ice-tea");
  EXPECT_EQ(p.dimensions_m, Catalog().dimensions_m);
  EXPECT_EQ(p.mass_kg, 0.5);
  EXPECT_EQ(p.mu_table.mu_static, 0.35);
  EXPECT_EQ(p.mu_table.mu_kinetic, 0.27);
  EXPECT_EQ(p.mu_finger.mu_static, 0.70);
  EXPECT_EQ(p.mu_finger.mu_kinetic, 0.57);
  EXPECT_EQ(p.com_offset_m, Eigen::Vector3d(0.01, -0.015, 0.01));  // z stays the catalog's

  ASSERT_EQ(sources.size(), 8u);
  const std::vector<std::string> names = {"mass_kg",          "mu_table_static",   "mu_table_kinetic",
                                          "mu_finger_static", "mu_finger_kinetic", "cop_offset_x_m",
                                          "cop_offset_y_m",   "c_m"};
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(sources[i].parameter, names[i]);
  EXPECT_EQ(sources[0].value, 0.5);
  EXPECT_EQ(sources[0].source, "measured (tilt, 2026-12-15T05:00:00Z, std 0.012)");
  EXPECT_EQ(sources[1].source, "measured (slide, 2026-12-15T05:01:00Z, std 0.02)");
  EXPECT_EQ(sources[2].value, 0.27);
  EXPECT_EQ(sources[2].source, "catalog");
  EXPECT_EQ(sources[3].source, "catalog");
  EXPECT_EQ(sources[4].source, "catalog");
  EXPECT_EQ(sources[5].value, 0.01);
  EXPECT_EQ(sources[6].value, -0.015);
  EXPECT_EQ(sources[6].source, "measured (poke, 2026-12-15T05:02:00Z, std 0.003)");
  EXPECT_EQ(sources[7].value, 0.031);  // reported, not a BoxParams field
  EXPECT_EQ(sources[7].source, "measured (identify, 2026-12-15T05:03:00Z, std 0.001)");

  // nothing measured: the catalog, seven sources
  const models::BoxParams q = ApplyMeasured(Catalog(), {}, &sources);
  EXPECT_EQ(q.mass_kg, 0.42);
  ASSERT_EQ(sources.size(), 7u);
  for (const auto& s : sources) EXPECT_EQ(s.source, "catalog") << s.parameter;
  EXPECT_EQ(ApplyMeasured(Catalog(), latest).mass_kg, 0.5);  // sources optional
}

TEST_F(EstimateStoreTest, ApplyMeasuredClampsKineticFrictionAndRejectsImpossibleValues) {
  std::vector<ParamSource> sources;
  // measured μ_k above measured μ_s
  models::BoxParams p = ApplyMeasured(Catalog(),
                                      {Row("t", "mu_table_static", 0.25, 0.01, "slide", "2026-12-15T05:00:00Z"),
                                       Row("t", "mu_table_kinetic", 0.28, 0.01, "slide", "2026-12-15T05:00:00Z")},
                                      &sources);
  EXPECT_EQ(p.mu_table.mu_static, 0.25);
  EXPECT_EQ(p.mu_table.mu_kinetic, 0.25);
  EXPECT_EQ(sources[2].value, 0.25);
  EXPECT_EQ(sources[2].source,
            "measured (slide, 2026-12-15T05:00:00Z, std 0.01), clamped to mu_table_static 0.25 (was 0.28)");
  // a measured μ_s below the catalog's μ_k clamps the catalog value
  p = ApplyMeasured(Catalog(), {Row("t", "mu_finger_static", 0.5, 0.03, "poke", "2026-12-15T05:00:00Z")}, &sources);
  EXPECT_EQ(p.mu_finger.mu_static, 0.5);
  EXPECT_EQ(p.mu_finger.mu_kinetic, 0.5);
  EXPECT_EQ(sources[4].source, "catalog, clamped to mu_finger_static 0.5 (was 0.57)");
  EXPECT_NO_THROW(p.Validate());

  // values no object can have stay the catalog's, and the source says why
  p = ApplyMeasured(Catalog(),
                    {Row("t", "mass_kg", -0.1, 0.01, "tilt", "2026-12-15T05:00:00Z"),
                     Row("t", "mu_table_static", -0.2, 0.01, "slide", "2026-12-15T05:00:00Z"),
                     Row("t", "cop_offset_x_m", 0.05, 0.01, "poke", "2026-12-15T05:00:00Z"),
                     Row("t", "cop_offset_y_m", std::nan(""), 0.01, "poke", "2026-12-15T05:00:00Z")},
                    &sources);
  EXPECT_EQ(p.mass_kg, 0.42);
  EXPECT_EQ(p.mu_table.mu_static, 0.30);
  EXPECT_EQ(p.com_offset_m.x(), 0.0);
  EXPECT_EQ(p.com_offset_m.y(), 0.0);
  EXPECT_EQ(sources[0].source, "catalog (measured -0.1 by tilt rejected: mass_kg must be > 0)");
  EXPECT_EQ(sources[1].source, "catalog (measured -0.2 by slide rejected: mu_table_static must be >= 0)");
  EXPECT_EQ(sources[5].source,
            "catalog (measured 0.05 by poke rejected: cop_offset_x_m must lie inside the base (|offset| < 0.045 m))");
  EXPECT_EQ(sources[6].source, "catalog (measured nan by poke rejected: cop_offset_y_m not finite)");

  // a parameter twice: the newer row wins (by time, then id)
  StoredEstimate older = Row("t", "mass_kg", 0.6, 0.01, "tilt", "2026-12-15T05:00:00Z");
  StoredEstimate newer = Row("t", "mass_kg", 0.7, 0.01, "tilt", "2026-12-15T05:00:00.5Z");
  EXPECT_EQ(ApplyMeasured(Catalog(), {newer, older}).mass_kg, 0.7);
  older.time_utc = newer.time_utc;
  older.id = 9;
  newer.id = 3;
  EXPECT_EQ(ApplyMeasured(Catalog(), {newer, older}).mass_kg, 0.6);

  // a bad catalog is the caller's error
  models::BoxParams bad = Catalog();
  bad.mass_kg = 0.0;
  EXPECT_EQ(ThrownMessage([&] { ApplyMeasured(bad, {}); }), "object 'ice-tea': mass_kg must be > 0, got 0");
}

TEST_F(EstimateStoreTest, StoreToResolvedObject) {
  // the path `oms push --db` takes: Latest of an instance, applied to its catalog entry
  auto store = EstimateStore::Open(File("kb.sqlite"));
  store.Save({Row("ice-tea", "mass_kg", 0.48, 0.01, "tilt", "2026-12-15T05:00:00Z"),
              Row("ice-tea", "mass_kg", 0.45, 0.01, "tilt", "2026-12-15T06:00:00Z"),
              Row("coffee", "mass_kg", 0.9, 0.01, "tilt", "2026-12-15T07:00:00Z")});
  std::vector<ParamSource> sources;
  const models::BoxParams p = ApplyMeasured(Catalog(), store.Latest("ice-tea"), &sources);
  EXPECT_EQ(p.mass_kg, 0.45);
  EXPECT_EQ(sources[0].source, "measured (tilt, 2026-12-15T06:00:00Z, std 0.01)");
}

}  // namespace
}  // namespace oms::knowledge
