#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace oms::prediction {

/// One N×4 stream of a recorded push, row-major as stored: column 0 the unix time [s], columns 1–3 the planar
/// triple (x [m], y [m], yaw [rad]) of a pose or (fx [N], fy [N], τ [N·m]) of a wrench.
using RecordedStream = Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>;

/// The three datasets of one file of the MIT push dataset (Yu et al., IROS 2016), exactly as stored. Poses are
/// those of the pusher rod's centre P and of the object frame O, both in the robot's frame, which oms calls W.
struct MitPushFile {
  RecordedStream tip_pose;     ///< [t s, x_WP m, y_WP m, yaw rad] of the rod centre (its yaw is meaningless)
  RecordedStream object_pose;  ///< [t s, x_WO m, y_WO m, θ_WO rad]
  RecordedStream ft_wrench;    ///< [t s, fx N, fy N, τ N·m] at the pusher; empty if the file has none
};

/// Reads `tip_pose`, `object_pose` and (if present) `ft_wrench` from an HDF5 file through the HDF5 C API, with the
/// library's own error printing silenced. No value is checked here beyond the shape (see CleanStream);
/// every HDF5 handle is closed on every path. The reading is done by a child process (fork), which sends the streams
/// back through a pipe: libhdf5 1.10 crashes on some damaged files, and its death there is an error here. Call it
/// from a process whose other threads do not hold HDF5 or other locks the child would need.
/// @throws std::runtime_error naming the file and the dataset if the file cannot be opened as HDF5 (missing,
///         truncated, not HDF5), a pose dataset is missing, a dataset is not a 2-D array of N×4 numbers, claims more
///         rows than the file holds (uncompressed) or more than 10 million (a damaged header; nothing is allocated
///         for them), a read fails, the HDF5 library crashes on the file, or the reading takes more than 60 s.
MitPushFile ReadMitPushFile(const std::string& path);

/// Writes the datasets in the same layout (float64, N×4; `ft_wrench` only if non-empty), replacing the file: whole,
/// to PATH.partial first, then renamed (a failed or killed write leaves the old file or none, never half of one).
/// Used to convert other recordings to this format and to build test inputs.
/// @throws std::runtime_error if the file cannot be created or written.
void WriteMitPushFile(const std::string& path, const MitPushFile& file);

/// A stream with its unusable rows removed, and how many were removed for which reason.
struct CleanedStream {
  RecordedStream rows;
  int dropped_nonfinite = 0;     ///< rows with a NaN or infinite value
  int dropped_out_of_order = 0;  ///< rows whose time is not later than the last kept row's
};

/// Prepares one recorded stream for a replay. Real recordings have the odd bad row (the MIT sample: one object_pose
/// row in 7 of 21 files stamped 0.02–1.3 ms before its predecessor), so instead of rejecting the whole file this
/// drops every row with a non-finite value and every row whose time is not later than the last kept row's, and
/// rejects the stream only if that removed more than max_dropped_fraction of its rows or left fewer than min_rows.
/// @throws std::invalid_argument naming `what`, the counts and the first offending row (0-based).
CleanedStream CleanStream(const RecordedStream& stream, const std::string& what, double max_dropped_fraction = 0.05,
                          int min_rows = 2);

}  // namespace oms::prediction
