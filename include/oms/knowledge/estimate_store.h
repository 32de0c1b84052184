#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "oms/models/box_params.h"

namespace oms::knowledge {

/// The parameter names ApplyMeasured maps onto BoxParams (the names exploration writes, seed sec. 4.4), and c_m.
inline constexpr std::string_view kMassKg = "mass_kg";                    ///< [kg]
inline constexpr std::string_view kMuTableStatic = "mu_table_static";     ///< object–table μ_s [-]
inline constexpr std::string_view kMuTableKinetic = "mu_table_kinetic";   ///< object–table μ_k [-]
inline constexpr std::string_view kMuFingerStatic = "mu_finger_static";   ///< finger–object μ_s [-]
inline constexpr std::string_view kMuFingerKinetic = "mu_finger_kinetic"; ///< finger–object μ_k [-]
inline constexpr std::string_view kCopOffsetX = "cop_offset_x_m";  ///< centre of pressure − base centre, x of O [m]
inline constexpr std::string_view kCopOffsetY = "cop_offset_y_m";  ///< centre of pressure − base centre, y of O [m]
inline constexpr std::string_view kCM = "c_m";  ///< limit-surface ratio c = m_max / f_max [m] (not a BoxParams field)

/// One stored measurement of one parameter of one object instance.
struct StoredEstimate {
  std::int64_t id = 0;           ///< row id (set by the store; ignored by Save)
  std::string instance;          ///< object instance, e.g. "ice-tea"
  std::string parameter;         ///< "mass_kg", "mu_table_static", "mu_table_kinetic", "mu_finger_static",
                                 ///< "mu_finger_kinetic", "cop_offset_x_m", "cop_offset_y_m", "c_m", …
  double value = 0.0;            ///< SI
  double std = 0.0;              ///< standard deviation over repetitions, SI, >= 0
  std::string method;            ///< "tilt", "slide", "poke", "identify", …
  std::string time_utc;          ///< ISO 8601 UTC "YYYY-MM-DDTHH:MM:SS[.f…]Z", set by Save if empty
  std::uint64_t seed = 0;        ///< the simulation seed (0 on a real robot)
};

/// The robot's own measurements, one SQLite file (schema and guarantees: docs/knowledge.md). Every committed Save
/// survives a crash or a kill of the process (WAL journal, synchronous=FULL). One connection per object: use one
/// store per thread; several processes may share the file (one writer at a time, readers never blocked).
class EstimateStore {
 public:
  /// Opens (creating if absent, with its schema) the database at `path`. @throws std::runtime_error with one line
  /// naming the file and the problem: not a database / corrupt (the file is left untouched, byte for byte), locked
  /// by another writer (after a short busy timeout, ~1 s), newer schema version than this program knows, unreadable.
  /// A fresh file is created in one transaction; if that fails, no file is left behind.
  /// @throws std::invalid_argument for an empty path.
  static EstimateStore Open(const std::string& path);

  ~EstimateStore();
  EstimateStore(EstimateStore&&) noexcept;
  EstimateStore& operator=(EstimateStore&&) noexcept;
  EstimateStore(const EstimateStore&) = delete;
  EstimateStore& operator=(const EstimateStore&) = delete;

  /// Adds the rows in one transaction: all or none. Rows with an empty time_utc get the current UTC time.
  /// @throws std::invalid_argument for a bad row (empty instance or parameter, non-finite value/std, std < 0,
  /// time_utc not ISO 8601 UTC) before anything is written; std::runtime_error on a write failure (locked, disk).
  void Save(const std::vector<StoredEstimate>& rows);
  /// Save, returning the row ids given to `rows`, in order (strictly increasing, never reused).
  std::vector<std::int64_t> SaveReturningIds(const std::vector<StoredEstimate>& rows);

  /// Every row of `instance`, oldest first (by time, then id).
  std::vector<StoredEstimate> All(const std::string& instance) const;
  /// The newest row per parameter of `instance` (by time, then id), sorted by parameter.
  std::vector<StoredEstimate> Latest(const std::string& instance) const;
  /// The instances with at least one row, sorted.
  std::vector<std::string> Instances() const;
  /// SQLite's PRAGMA quick_check: "ok", or its first finding.
  std::string QuickCheck() const;

  /// The file this store was opened on (empty after a move from it).
  const std::string& path() const;

  /// Test-only: begins a write transaction (BEGIN IMMEDIATE) on this connection and keeps it open, so any other
  /// connection sees the database locked by a writer, until ReleaseWriteLockForTesting() (or destruction, which
  /// rolls it back). Save on this store fails meanwhile. @throws std::runtime_error if the lock cannot be taken.
  void HoldWriteLockForTesting();
  /// Test-only: rolls back the transaction HoldWriteLockForTesting() began (nothing if none).
  void ReleaseWriteLockForTesting();

 private:
  struct Impl;
  explicit EstimateStore(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// The schema version this program writes and reads (PRAGMA user_version).
inline constexpr int kEstimateStoreSchemaVersion = 1;

/// Where one parameter of a resolved object came from.
struct ParamSource {
  std::string parameter;  ///< e.g. "mass_kg"
  double value = 0.0;     ///< the value in the resolved object [SI]
  std::string source;     ///< "catalog" or "measured (<method>, <time_utc>, std <std>)", plus any correction
};

/// The catalog object with the latest measurements applied (mass_kg, the four μ, cop_offset_x_m/y_m → com_offset_m
/// x/y; the centre of pressure is the centre of mass projected on the table, seed assumption 5); unknown parameter
/// names are ignored (listed nowhere) — but c_m is not a BoxParams field: it is reported as a source only (an extra
/// entry after the seven, when measured). Keeps the result valid: a measured μ_k > μ_s is clamped to μ_s and the
/// source says so; a measured value no object can have (mass <= 0, μ < 0, a centre of pressure outside the base,
/// non-finite) is not applied and the source says "catalog (measured … rejected: …)". `sources` (if not null) is
/// replaced by one entry per BoxParams parameter, in this order: mass_kg, mu_table_static, mu_table_kinetic,
/// mu_finger_static, mu_finger_kinetic, cop_offset_x_m, cop_offset_y_m. If `latest` holds a parameter twice, the
/// newer row (by time, then id) wins. Instances are not compared with catalog.name: the caller chooses the rows.
/// @throws std::invalid_argument if `catalog` itself is invalid (BoxParams::Validate).
models::BoxParams ApplyMeasured(const models::BoxParams& catalog, const std::vector<StoredEstimate>& latest,
                                std::vector<ParamSource>* sources = nullptr);

/// The current time as ISO 8601 UTC with milliseconds, "2026-12-15T05:04:16.123Z".
std::string CurrentTimeUtc();

/// Whether `time_utc` is ISO 8601 UTC as the store accepts it: "YYYY-MM-DDTHH:MM:SS" with an optional fraction
/// ".d…" (1–9 digits) and a final "Z", fields in range.
bool IsIsoUtc(std::string_view time_utc);

}  // namespace oms::knowledge
