#include "oms/knowledge/estimate_store.h"

#include <sqlite3.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "internal/format.h"

namespace oms::knowledge {
namespace {

// the file's application_id: "OMSK" (oms knowledge), so a foreign SQLite file is told apart from ours
constexpr std::int32_t kApplicationId = 0x4F4D534B;
constexpr int kBusyTimeoutMs = 1000;

// the schema of version 1: one row per measurement; STRICT makes SQLite enforce the column types
constexpr const char* kCreateSchema =
    "CREATE TABLE estimate ("
    " id INTEGER PRIMARY KEY AUTOINCREMENT,"
    " instance TEXT NOT NULL CHECK (instance <> ''),"
    " parameter TEXT NOT NULL CHECK (parameter <> ''),"
    " value REAL NOT NULL,"
    " std REAL NOT NULL CHECK (std >= 0),"
    " method TEXT NOT NULL,"
    " time_utc TEXT NOT NULL,"
    " seed INTEGER NOT NULL"
    ") STRICT;"
    "CREATE INDEX estimate_by_instance ON estimate (instance, parameter);"
    "PRAGMA application_id = 1330467659;"  // kApplicationId
    "PRAGMA user_version = 1;";            // kEstimateStoreSchemaVersion

struct Column {
  const char* name;
  const char* type;
};
constexpr std::array<Column, 8> kColumns = {{{"id", "INTEGER"},
                                             {"instance", "TEXT"},
                                             {"parameter", "TEXT"},
                                             {"value", "REAL"},
                                             {"std", "REAL"},
                                             {"method", "TEXT"},
                                             {"time_utc", "TEXT"},
                                             {"seed", "INTEGER"}}};

[[noreturn]] void Fail(const std::string& path, const std::string& what) {
  // one line, whatever SQLite says (quick_check lists its findings on lines) or the file's names hold
  throw std::runtime_error(internal::OneLine("knowledge base '" + path + "': " + what));
}

// one line for an SQLite failure, by its primary result code
std::string Describe(int rc, sqlite3* db) {
  const std::string msg = db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
  switch (rc & 0xff) {
    case SQLITE_NOTADB: return "is not an SQLite database (file left unchanged)";
    case SQLITE_CORRUPT: return "is corrupt: " + msg + " (file left unchanged)";
    case SQLITE_BUSY:
    case SQLITE_LOCKED: return "is locked by another writer (gave up after " + std::to_string(kBusyTimeoutMs) + " ms)";
    case SQLITE_READONLY: return "is read-only: " + msg;
    case SQLITE_CANTOPEN:
    case SQLITE_PERM:
    case SQLITE_AUTH:
    case SQLITE_IOERR: return "cannot be read or written: " + msg;
    case SQLITE_FULL: return "disk full: " + msg;
    default: return msg;
  }
}

// a prepared statement, finalized on scope exit
class Statement {
 public:
  Statement(sqlite3* db, const char* sql, const std::string& path) : db_(db), path_(path) {
    const int rc = sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr);
    if (rc != SQLITE_OK) Fail(path_, Describe(rc, db_));
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  sqlite3_stmt* get() const { return stmt_; }
  /// true: a row is ready; false: done. Throws on an error.
  bool Step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    Fail(path_, Describe(rc, db_));
  }
  void Reset() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }
  void BindText(int i, const std::string& s) {
    Check(sqlite3_bind_text(stmt_, i, s.data(), static_cast<int>(s.size()), SQLITE_TRANSIENT));
  }
  void BindDouble(int i, double v) { Check(sqlite3_bind_double(stmt_, i, v)); }
  void BindInt64(int i, std::int64_t v) { Check(sqlite3_bind_int64(stmt_, i, v)); }
  std::string Text(int i) const {
    const auto* s = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, i));
    return s != nullptr ? std::string(s, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, i))) : std::string();
  }
  double Double(int i) const { return sqlite3_column_double(stmt_, i); }
  std::int64_t Int64(int i) const { return sqlite3_column_int64(stmt_, i); }

 private:
  void Check(int rc) const {
    if (rc != SQLITE_OK) Fail(path_, Describe(rc, db_));
  }
  sqlite3* db_;
  const std::string& path_;
  sqlite3_stmt* stmt_ = nullptr;
};

// runs SQL without values (BEGIN, COMMIT, the schema)
void Exec(sqlite3* db, const char* sql, const std::string& path) {
  const int rc = sqlite3_exec(db, sql, nullptr, nullptr, nullptr);
  if (rc != SQLITE_OK) Fail(path, Describe(rc, db));
}

std::int64_t ReadPragmaInt(sqlite3* db, const char* sql, const std::string& path) {
  Statement s(db, sql, path);
  if (!s.Step()) Fail(path, std::string("'") + sql + "' returned nothing");
  return s.Int64(0);
}

// PRAGMA quick_check or integrity_check ("quick_check", "integrity_check"): "ok", or the first finding
std::string CheckOf(sqlite3* db, const std::string& path, const std::string& pragma) {
  const std::string sql = "PRAGMA " + pragma;
  Statement s(db, sql.c_str(), path);
  std::string first;
  int findings = 0;
  while (s.Step()) {
    if (findings++ == 0) first = s.Text(0);
  }
  if (findings == 1 && first == "ok") return "ok";
  if (findings == 0) return pragma + " returned nothing";
  return findings > 1 ? first + " (and " + std::to_string(findings - 1) + " more)" : first;
}

// the table and its columns are as this program writes them
void CheckColumns(sqlite3* db, const std::string& path) {
  Statement s(db, "SELECT name, type FROM pragma_table_info('estimate') ORDER BY cid", path);
  std::size_t n = 0;
  while (s.Step()) {
    const std::string name = s.Text(0), type = s.Text(1);
    if (n >= kColumns.size()) Fail(path, "table estimate has an unexpected extra column '" + name + "'");
    if (name != kColumns[n].name || type != kColumns[n].type) {
      Fail(path, "table estimate: column " + std::to_string(n) + " is '" + name + " " + type + "', expected '" +
                     kColumns[n].name + " " + kColumns[n].type + "'");
    }
    ++n;
  }
  if (n == 0) Fail(path, "has no table 'estimate' although its schema version says so");
  if (n < kColumns.size()) Fail(path, std::string("table estimate lacks column '") + kColumns[n].name + "'");
}

// ISO 8601 UTC: fixed-width date and time, optional fraction of 1–9 digits, "Z"
bool ParseIsoUtc(std::string_view t, std::string* sort_key) {
  if (t.size() < 20 || t.back() != 'Z') return false;
  constexpr std::string_view kShape = "dddd-dd-ddTdd:dd:dd";
  for (std::size_t i = 0; i < kShape.size(); ++i) {
    const bool digit = t[i] >= '0' && t[i] <= '9';
    if (kShape[i] == 'd' ? !digit : t[i] != kShape[i]) return false;
  }
  const auto field = [&](std::size_t at, std::size_t len) {
    int v = 0;
    for (std::size_t i = at; i < at + len; ++i) v = 10 * v + (t[i] - '0');
    return v;
  };
  const int month = field(5, 2), day = field(8, 2), hour = field(11, 2), minute = field(14, 2), second = field(17, 2);
  if (month < 1 || month > 12 || day < 1 || day > 31 || hour > 23 || minute > 59 || second > 60) return false;
  std::string_view fraction = t.substr(19, t.size() - 20);
  if (!fraction.empty()) {
    if (fraction.front() != '.' || fraction.size() < 2 || fraction.size() > 10) return false;
    fraction.remove_prefix(1);
    for (char c : fraction) {
      if (c < '0' || c > '9') return false;
    }
  }
  if (sort_key != nullptr) {
    // the key orders "…:16Z" before "…:16.5Z": seconds, then the fraction padded to nanoseconds
    *sort_key = std::string(t.substr(0, 19)) + std::string(fraction) + std::string(9 - fraction.size(), '0');
  }
  return true;
}

std::string SortKey(const StoredEstimate& e) {
  std::string key;
  if (!ParseIsoUtc(e.time_utc, &key)) key = e.time_utc;  // rows not written by Save: plain text order
  return key;
}

// older first: by time, then by id
bool Older(const StoredEstimate& a, const std::string& key_a, const StoredEstimate& b, const std::string& key_b) {
  return key_a != key_b ? key_a < key_b : a.id < b.id;
}

std::vector<StoredEstimate> SortedOldestFirst(std::vector<StoredEstimate> rows) {
  std::vector<std::pair<std::string, StoredEstimate>> keyed;
  keyed.reserve(rows.size());
  for (auto& r : rows) {
    std::string key = SortKey(r);
    keyed.emplace_back(std::move(key), std::move(r));
  }
  std::stable_sort(keyed.begin(), keyed.end(),
                   [](const auto& a, const auto& b) { return Older(a.second, a.first, b.second, b.first); });
  std::vector<StoredEstimate> out;
  out.reserve(keyed.size());
  for (auto& k : keyed) out.push_back(std::move(k.second));
  return out;
}

void ValidateRow(const StoredEstimate& r, std::size_t index) {
  const std::string where = "estimate row " + std::to_string(index) + " (" + r.instance + " " + r.parameter + "): ";
  if (r.instance.empty()) throw std::invalid_argument(where + "instance is empty");
  if (r.parameter.empty()) throw std::invalid_argument(where + "parameter is empty");
  if (!std::isfinite(r.value)) {
    throw std::invalid_argument(where + "value must be finite, got " + internal::Str(r.value));
  }
  if (!std::isfinite(r.std) || r.std < 0.0) {
    throw std::invalid_argument(where + "std must be finite and >= 0, got " + internal::Str(r.std));
  }
  if (!r.time_utc.empty() && !ParseIsoUtc(r.time_utc, nullptr)) {
    throw std::invalid_argument(where + "time_utc must be ISO 8601 UTC like 2026-12-15T05:04:16.123Z, got '" +
                                r.time_utc + "'");
  }
}

void RemoveFileSet(const std::string& path) {
  std::error_code ec;
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) {
    const std::string file = path + suffix;
    if (std::filesystem::is_regular_file(std::filesystem::symlink_status(file, ec))) std::filesystem::remove(file, ec);
  }
}

}  // namespace

struct EstimateStore::Impl {
  std::string path;
  sqlite3* db = nullptr;
  bool holding_lock = false;

  ~Impl() {
    if (db != nullptr) {
      if (holding_lock) sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
      sqlite3_close_v2(db);
    }
  }
  void Close() {
    sqlite3_close_v2(db);
    db = nullptr;
  }

  // checks an opened file and makes it ready: creates the schema in a fresh database, validates an existing one
  void Prepare() {
    sqlite3_extended_result_codes(db, 1);
    sqlite3_busy_timeout(db, kBusyTimeoutMs);
    // reading the header first: a file that is not a database, or is corrupt, fails here, before any write
    const std::int64_t user_version = ReadPragmaInt(db, "PRAGMA user_version", path);
    const std::int64_t application_id = ReadPragmaInt(db, "PRAGMA application_id", path);
    const std::int64_t objects = ReadPragmaInt(db, "SELECT count(*) FROM sqlite_master", path);
    // the full check, not quick_check: that one misses an index that disagrees with its table (the fuzzer's find:
    // a row saved and committed did not read back). Milliseconds for a knowledge base's few thousand rows
    const std::string check = CheckOf(db, path, "integrity_check");
    if (check != "ok") Fail(path, "is corrupt: integrity_check says " + check + " (file left unchanged)");
    if (sqlite3_db_readonly(db, "main") == 1) Fail(path, "is read-only (the store needs to write)");

    const bool fresh = user_version == 0 && application_id == 0 && objects == 0;
    if (!fresh) {
      if (application_id != kApplicationId) {
        Fail(path, "is an SQLite database but not an oms knowledge base (application_id " +
                       std::to_string(application_id) + ", " + std::to_string(objects) + " schema objects)");
      }
      if (user_version > kEstimateStoreSchemaVersion) {
        Fail(path, "has schema version " + std::to_string(user_version) + ", newer than the version " +
                       std::to_string(kEstimateStoreSchemaVersion) + " this program knows");
      }
      if (user_version != kEstimateStoreSchemaVersion) {
        Fail(path, "has unknown schema version " + std::to_string(user_version));
      }
      CheckColumns(db, path);
    }

    // WAL journal with a sync at every commit: a killed process keeps every committed row
    {
      Statement wal(db, "PRAGMA journal_mode = WAL", path);
      const std::string mode = wal.Step() ? wal.Text(0) : std::string();
      if (mode != "wal") Fail(path, "cannot use the WAL journal (journal_mode is '" + mode + "')");
    }
    Exec(db, "PRAGMA synchronous = FULL", path);

    // a fresh database gets its schema in one transaction; an existing one is probed for the write lock, so a
    // busy writer is reported now rather than at the first Save
    Exec(db, "BEGIN IMMEDIATE", path);
    try {
      if (fresh) Exec(db, kCreateSchema, path);
      Exec(db, "COMMIT", path);
    } catch (...) {
      sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
      throw;
    }
  }

  std::vector<StoredEstimate> Select(const char* sql, const std::string* instance) const {
    Statement s(db, sql, path);
    if (instance != nullptr) s.BindText(1, *instance);
    std::vector<StoredEstimate> rows;
    while (s.Step()) {
      StoredEstimate r;
      r.id = s.Int64(0);
      r.instance = s.Text(1);
      r.parameter = s.Text(2);
      r.value = s.Double(3);
      r.std = s.Double(4);
      r.method = s.Text(5);
      r.time_utc = s.Text(6);
      r.seed = static_cast<std::uint64_t>(s.Int64(7));  // stored as the int64 with the same bits
      rows.push_back(std::move(r));
    }
    return rows;
  }
};

EstimateStore::EstimateStore(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
EstimateStore::~EstimateStore() = default;
EstimateStore::EstimateStore(EstimateStore&&) noexcept = default;
EstimateStore& EstimateStore::operator=(EstimateStore&&) noexcept = default;

EstimateStore EstimateStore::Open(const std::string& path) {
  if (path.empty()) throw std::invalid_argument("knowledge base path is empty");
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  const bool existed = std::filesystem::exists(status);
  if (existed && std::filesystem::is_directory(status)) Fail(path, "is a directory, not a database file");

  auto impl = std::make_unique<Impl>();
  impl->path = path;
  const int flags = SQLITE_OPEN_READWRITE | (existed ? 0 : SQLITE_OPEN_CREATE);
  const int rc = sqlite3_open_v2(path.c_str(), &impl->db, flags, nullptr);
  if (rc != SQLITE_OK) Fail(path, "cannot be opened: " + Describe(rc, impl->db));
  try {
    impl->Prepare();
  } catch (...) {
    // a file this call created and could not complete is removed, so no half-made database stays behind
    if (!existed) {
      impl->Close();
      RemoveFileSet(path);
    }
    throw;
  }
  return EstimateStore(std::move(impl));
}

void EstimateStore::Save(const std::vector<StoredEstimate>& rows) { SaveReturningIds(rows); }

std::vector<std::int64_t> EstimateStore::SaveReturningIds(const std::vector<StoredEstimate>& rows) {
  if (!impl_) throw std::logic_error("EstimateStore used after a move");
  // every row is checked before anything is written
  for (std::size_t i = 0; i < rows.size(); ++i) ValidateRow(rows[i], i);
  std::vector<std::int64_t> ids;
  if (rows.empty()) return ids;
  const std::string now = CurrentTimeUtc();
  const std::string& path = impl_->path;
  sqlite3* db = impl_->db;

  // one transaction: all rows or none
  Exec(db, "BEGIN IMMEDIATE", path);
  try {
    Statement insert(db,
                     "INSERT INTO estimate (instance, parameter, value, std, method, time_utc, seed) "
                     "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)",
                     path);
    for (const StoredEstimate& r : rows) {
      insert.BindText(1, r.instance);
      insert.BindText(2, r.parameter);
      insert.BindDouble(3, r.value);
      insert.BindDouble(4, r.std);
      insert.BindText(5, r.method);
      insert.BindText(6, r.time_utc.empty() ? now : r.time_utc);
      insert.BindInt64(7, static_cast<std::int64_t>(r.seed));
      insert.Step();
      ids.push_back(sqlite3_last_insert_rowid(db));
      insert.Reset();
    }
    Exec(db, "COMMIT", path);
  } catch (...) {
    sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  return ids;
}

std::vector<StoredEstimate> EstimateStore::All(const std::string& instance) const {
  if (!impl_) throw std::logic_error("EstimateStore used after a move");
  return SortedOldestFirst(impl_->Select(
      "SELECT id, instance, parameter, value, std, method, time_utc, seed FROM estimate WHERE instance = ?1",
      &instance));
}

std::vector<StoredEstimate> EstimateStore::Latest(const std::string& instance) const {
  // the last row per parameter in time order is the newest; the map sorts by parameter
  std::map<std::string, StoredEstimate> newest;
  for (StoredEstimate& r : All(instance)) newest[r.parameter] = std::move(r);
  std::vector<StoredEstimate> out;
  out.reserve(newest.size());
  for (auto& [parameter, r] : newest) out.push_back(std::move(r));
  return out;
}

std::vector<std::string> EstimateStore::Instances() const {
  if (!impl_) throw std::logic_error("EstimateStore used after a move");
  Statement s(impl_->db, "SELECT DISTINCT instance FROM estimate ORDER BY instance", impl_->path);
  std::vector<std::string> out;
  while (s.Step()) out.push_back(s.Text(0));
  return out;
}

std::string EstimateStore::QuickCheck() const {
  if (!impl_) throw std::logic_error("EstimateStore used after a move");
  return CheckOf(impl_->db, impl_->path, "quick_check");
}

const std::string& EstimateStore::path() const {
  static const std::string kNone;
  return impl_ ? impl_->path : kNone;
}

void EstimateStore::HoldWriteLockForTesting() {
  if (!impl_) throw std::logic_error("EstimateStore used after a move");
  if (impl_->holding_lock) return;
  Exec(impl_->db, "BEGIN IMMEDIATE", impl_->path);
  impl_->holding_lock = true;
}

void EstimateStore::ReleaseWriteLockForTesting() {
  if (!impl_ || !impl_->holding_lock) return;
  Exec(impl_->db, "ROLLBACK", impl_->path);
  impl_->holding_lock = false;
}

std::string CurrentTimeUtc() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t seconds = std::chrono::system_clock::to_time_t(now);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[80];  // roomy: the compiler cannot bound the fields of std::tm
  std::snprintf(text, sizeof text, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", utc.tm_year + 1900, utc.tm_mon + 1,
                utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec, static_cast<int>(ms));
  return text;
}

bool IsIsoUtc(std::string_view time_utc) { return ParseIsoUtc(time_utc, nullptr); }

namespace {

std::string Num(double v) {
  std::ostringstream out;
  out.precision(6);
  out << v;
  return out.str();
}

std::string MeasuredSource(const StoredEstimate& e) {
  return "measured (" + e.method + ", " + e.time_utc + ", std " + Num(e.std) + ")";
}

// the newest row of `parameter` in `latest`, if any
const StoredEstimate* Find(const std::vector<StoredEstimate>& latest, std::string_view parameter) {
  const StoredEstimate* best = nullptr;
  std::string best_key;
  for (const StoredEstimate& e : latest) {
    if (e.parameter != parameter) continue;
    std::string key = SortKey(e);
    if (best == nullptr || Older(*best, best_key, e, key)) {
      best = &e;
      best_key = std::move(key);
    }
  }
  return best;
}

// applies one measured value to `field` unless `why_not(value)` names a reason; returns its source
std::string Apply(const StoredEstimate* e, double* field, const std::function<std::string(double)>& why_not) {
  if (e == nullptr) return "catalog";
  std::string why = std::isfinite(e->value) ? why_not(e->value) : std::string("not finite");
  if (!why.empty()) {
    return "catalog (measured " + Num(e->value) + " by " + e->method + " rejected: " + e->parameter + " " + why + ")";
  }
  *field = e->value;
  return MeasuredSource(*e);
}

}  // namespace

models::BoxParams ApplyMeasured(const models::BoxParams& catalog, const std::vector<StoredEstimate>& latest,
                                std::vector<ParamSource>* sources) {
  catalog.Validate();
  models::BoxParams p = catalog;
  const auto positive = [](double v) { return v > 0.0 ? std::string() : "must be > 0"; };
  const auto non_negative = [](double v) { return v >= 0.0 ? std::string() : "must be >= 0"; };
  const auto inside = [](double half) {
    return [half](double v) {
      return std::abs(v) < half ? std::string() : "must lie inside the base (|offset| < " + Num(half) + " m)";
    };
  };

  // each BoxParams parameter: measured if a usable row exists, catalog otherwise
  std::string src_mass = Apply(Find(latest, kMassKg), &p.mass_kg, positive);
  std::string src_ts = Apply(Find(latest, kMuTableStatic), &p.mu_table.mu_static, non_negative);
  std::string src_tk = Apply(Find(latest, kMuTableKinetic), &p.mu_table.mu_kinetic, non_negative);
  std::string src_fs = Apply(Find(latest, kMuFingerStatic), &p.mu_finger.mu_static, non_negative);
  std::string src_fk = Apply(Find(latest, kMuFingerKinetic), &p.mu_finger.mu_kinetic, non_negative);
  std::string src_x = Apply(Find(latest, kCopOffsetX), &p.com_offset_m.x(), inside(0.5 * p.dimensions_m.x()));
  std::string src_y = Apply(Find(latest, kCopOffsetY), &p.com_offset_m.y(), inside(0.5 * p.dimensions_m.y()));

  // kinetic friction never exceeds static friction (fig. 4.4): clamp μ_k, and say so
  const auto clamp = [](mechanics::FrictionCoefficients& mu, std::string& src, std::string_view static_name) {
    if (mu.mu_kinetic > mu.mu_static) {
      src += ", clamped to " + std::string(static_name) + " " + Num(mu.mu_static) + " (was " + Num(mu.mu_kinetic) +
             ")";
      mu.mu_kinetic = mu.mu_static;
    }
  };
  clamp(p.mu_table, src_tk, kMuTableStatic);
  clamp(p.mu_finger, src_fk, kMuFingerStatic);
  p.Validate();

  if (sources != nullptr) {
    sources->clear();
    sources->push_back({std::string(kMassKg), p.mass_kg, std::move(src_mass)});
    sources->push_back({std::string(kMuTableStatic), p.mu_table.mu_static, std::move(src_ts)});
    sources->push_back({std::string(kMuTableKinetic), p.mu_table.mu_kinetic, std::move(src_tk)});
    sources->push_back({std::string(kMuFingerStatic), p.mu_finger.mu_static, std::move(src_fs)});
    sources->push_back({std::string(kMuFingerKinetic), p.mu_finger.mu_kinetic, std::move(src_fk)});
    sources->push_back({std::string(kCopOffsetX), p.com_offset_m.x(), std::move(src_x)});
    sources->push_back({std::string(kCopOffsetY), p.com_offset_m.y(), std::move(src_y)});
    // c_m belongs to the limit surface, not to BoxParams: reported, not applied
    if (const StoredEstimate* c = Find(latest, kCM)) {
      sources->push_back({std::string(kCM), c->value, MeasuredSource(*c)});
    }
  }
  return p;
}

}  // namespace oms::knowledge
