#include "oms/prediction/mit_push_file.h"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <hdf5.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

namespace oms::prediction {
namespace {

// an HDF5 identifier closed by its own close function when the owner leaves scope (every exit path)
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  /// Closes now, for a caller that must know the close (the last write) succeeded.
  herr_t Close() {
    const herr_t status = id_ >= 0 ? close_(id_) : 0;
    id_ = -1;
    return status;
  }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

// the HDF5 library prints a stack of diagnostics to stderr on every failed call unless told not to; the CLI's
// contract is one error line, so the automatic printer is switched off (process-wide, idempotent)
void SilenceHdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

// ten million rows: 11 hours at 250 Hz, 320 MB of doubles (a compressed dataset can hold more than its file's
// size). The MIT recordings have a few thousand
constexpr hsize_t kMaxRecordedRows = 10'000'000;

[[noreturn]] void Fail(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what);
}

RecordedStream ReadStream(hid_t file, const std::string& path, const char* name) {
  if (H5Lexists(file, name, H5P_DEFAULT) <= 0) Fail(path, std::string("no dataset '") + name + "'");
  const Handle dataset(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose);
  if (!dataset.valid()) Fail(path, std::string("cannot open dataset '") + name + "' (file truncated or corrupt?)");
  const Handle space(H5Dget_space(dataset.get()), H5Sclose);
  if (!space.valid()) {
    Fail(path, std::string("cannot read the shape of dataset '") + name + "' (file truncated or corrupt?)");
  }
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank != 2) Fail(path, std::string("dataset '") + name + "' has rank " + std::to_string(rank) + ", expected 2");
  hsize_t dims[2] = {0, 0};
  H5Sget_simple_extent_dims(space.get(), dims, nullptr);
  if (dims[1] != 4) {
    Fail(path, std::string("dataset '") + name + "' has " + std::to_string(dims[1]) + " columns, expected 4");
  }
  // a damaged header can claim any size: more rows than a recording could have is refused before anything is
  // allocated for them
  if (dims[0] > kMaxRecordedRows) {
    Fail(path, std::string("dataset '") + name + "' claims " + std::to_string(dims[0]) + " rows, more than " +
                   std::to_string(kMaxRecordedRows) + " (file corrupt?)");
  }
  const Handle type(H5Dget_type(dataset.get()), H5Tclose);
  if (!type.valid() || (H5Tget_class(type.get()) != H5T_FLOAT && H5Tget_class(type.get()) != H5T_INTEGER)) {
    Fail(path, std::string("dataset '") + name + "' does not hold numbers");
  }
  // … and an uncompressed dataset must be in the file whole: HDF5 would fill the rest with zeros, and slowly
  const Handle plist(H5Dget_create_plist(dataset.get()), H5Pclose);
  if (plist.valid() && H5Pget_nfilters(plist.get()) == 0) {
    const hsize_t needed = dims[0] * dims[1] * static_cast<hsize_t>(H5Tget_size(type.get()));
    hsize_t file_size = 0;
    if (H5Fget_filesize(file, &file_size) < 0 || H5Dget_storage_size(dataset.get()) < needed || file_size < needed) {
      Fail(path, std::string("dataset '") + name + "' claims " + std::to_string(dims[0]) +
                     " rows, more than the file holds (file truncated or corrupt?)");
    }
  }
  RecordedStream out(static_cast<Eigen::Index>(dims[0]), 4);
  // the library converts any stored numeric type to native doubles; a truncated file fails here
  if (dims[0] > 0 &&
      H5Dread(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0) {
    Fail(path, std::string("cannot read dataset '") + name + "' (file truncated or corrupt?)");
  }
  return out;
}

void WriteStream(hid_t file, const std::string& path, const char* name, const RecordedStream& s) {
  const hsize_t dims[2] = {static_cast<hsize_t>(s.rows()), 4};
  const Handle space(H5Screate_simple(2, dims, nullptr), H5Sclose);
  if (!space.valid()) Fail(path, std::string("cannot create the dataspace of '") + name + "'");
  const Handle dataset(
      H5Dcreate2(file, name, H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  if (!dataset.valid()) Fail(path, std::string("cannot create dataset '") + name + "'");
  if (s.rows() > 0 && H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, s.data()) < 0) {
    Fail(path, std::string("cannot write dataset '") + name + "'");
  }
}

// the reading itself, in the calling process
MitPushFile ReadInThisProcess(const std::string& path) {
  SilenceHdf5();
  // H5Fis_hdf5 tells "not HDF5" (or missing) apart from "HDF5 but damaged" for a clearer message
  const htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
  if (is_hdf5 < 0) Fail(path, "cannot open the file (missing or unreadable)");
  if (is_hdf5 == 0) Fail(path, "not an HDF5 file");
  const Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.valid()) Fail(path, "cannot open as HDF5 (file truncated or corrupt?)");
  MitPushFile out;
  out.tip_pose = ReadStream(file.get(), path, "tip_pose");
  out.object_pose = ReadStream(file.get(), path, "object_pose");
  // the force stream is not needed for a kinematic replay: read it when present, never require it
  if (H5Lexists(file.get(), "ft_wrench", H5P_DEFAULT) > 0) out.ft_wrench = ReadStream(file.get(), path, "ft_wrench");
  return out;
}

// what the reading process sends back: a byte (1: the streams follow, 0: an error message follows), then per
// stream its row count and its rows, or the message's length and bytes
void WriteAll(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // the parent is gone: nothing to tell
    p += n;
    size -= static_cast<std::size_t>(n);
  }
}

void SendAnswer(int fd, const std::string& path) {
  try {
    const MitPushFile f = ReadInThisProcess(path);
    const char ok = 1;
    WriteAll(fd, &ok, 1);
    for (const RecordedStream* s : {&f.tip_pose, &f.object_pose, &f.ft_wrench}) {
      const std::uint64_t rows = static_cast<std::uint64_t>(s->rows());
      WriteAll(fd, &rows, sizeof rows);
      WriteAll(fd, s->data(), static_cast<std::size_t>(s->size()) * sizeof(double));
    }
  } catch (const std::exception& e) {
    const char ok = 0;
    const std::string message = e.what();
    const std::uint64_t length = message.size();
    WriteAll(fd, &ok, 1);
    WriteAll(fd, &length, sizeof length);
    WriteAll(fd, message.data(), message.size());
  }
}

// the answer, read to its end within the deadline; the process is killed if it is not done by then
std::string ReceiveAnswer(int fd, pid_t pid, const std::string& path) {
  std::string bytes;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  char buffer[65536];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    pollfd p{fd, POLLIN, 0};
    const int ready = left.count() > 0 ? poll(&p, 1, static_cast<int>(left.count())) : 0;
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) {
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
      Fail(path, "reading the file took more than 60 s (file damaged?): stopped");
    }
    const ssize_t n = read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    bytes.append(buffer, static_cast<std::size_t>(n));
  }
  return bytes;
}

}  // namespace

MitPushFile ReadMitPushFile(const std::string& path) {
  // libhdf5 1.10 dies on some damaged files (docs/faults.md): the file is read by a child process, which sends the
  // streams back through a pipe, so that its death is an error line here and not the end of the program
  int fds[2];
  if (pipe(fds) != 0) Fail(path, std::string("cannot read: no pipe (") + std::strerror(errno) + ")");
  const pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    Fail(path, std::string("cannot read: no process (") + std::strerror(errno) + ")");
  }
  if (pid == 0) {
    close(fds[0]);
    // the library crashing dies plainly, by its signal, which the parent reports: the parent's handlers (a crash
    // reporter, a sanitizer's report, a fuzzer saving its input) are not the reading child's to run
    for (const int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) std::signal(sig, SIG_DFL);
    SendAnswer(fds[1], path);
    close(fds[1]);
    _exit(0);  // no exit handlers: they belong to the parent
  }
  close(fds[1]);
  std::string bytes;
  try {
    bytes = ReceiveAnswer(fds[0], pid, path);
  } catch (...) {
    close(fds[0]);
    throw;
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status)) {
    Fail(path, "the HDF5 library crashed reading the file (signal " + std::to_string(WTERMSIG(status)) +
                   "): file damaged?");
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || bytes.empty()) {
    Fail(path, "the HDF5 library failed reading the file (the reader exited with status " +
                   std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + "): file damaged?");
  }
  std::size_t at = 1;
  const auto take = [&](void* to, std::size_t size) {
    if (bytes.size() - at < size) Fail(path, "the reader's answer is incomplete");
    if (size > 0) std::memcpy(to, bytes.data() + at, size);  // an empty stream's data() is null
    at += size;
  };
  if (bytes[0] == 0) {
    std::uint64_t length = 0;
    take(&length, sizeof length);
    if (length > bytes.size() - at) Fail(path, "the reader's answer is incomplete");
    throw std::runtime_error(bytes.substr(at, static_cast<std::size_t>(length)));
  }
  MitPushFile out;
  for (RecordedStream* s : {&out.tip_pose, &out.object_pose, &out.ft_wrench}) {
    std::uint64_t rows = 0;
    take(&rows, sizeof rows);
    if (rows > (bytes.size() - at) / (4 * sizeof(double))) Fail(path, "the reader's answer is incomplete");
    s->resize(static_cast<Eigen::Index>(rows), 4);
    take(s->data(), static_cast<std::size_t>(rows) * 4 * sizeof(double));
  }
  return out;
}

void WriteMitPushFile(const std::string& path, const MitPushFile& data) {
  SilenceHdf5();
  // written whole to a side file, then renamed over `path`: a failed or killed write never leaves half a file there
  const std::string partial = path + ".partial";
  try {
    Handle file(H5Fcreate(partial.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    if (!file.valid()) Fail(path, "cannot create the file (" + partial + ")");
    WriteStream(file.get(), path, "tip_pose", data.tip_pose);
    WriteStream(file.get(), path, "object_pose", data.object_pose);
    if (data.ft_wrench.rows() > 0) WriteStream(file.get(), path, "ft_wrench", data.ft_wrench);
    if (H5Fflush(file.get(), H5F_SCOPE_LOCAL) < 0 || file.Close() < 0) Fail(path, "cannot write the file (disk full?)");
    std::error_code ec;
    std::filesystem::rename(partial, path, ec);
    if (ec) Fail(path, "cannot replace the file: " + ec.message());
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
    throw;
  }
}

CleanedStream CleanStream(const RecordedStream& stream, const std::string& what, double max_dropped_fraction,
                          int min_rows) {
  CleanedStream out;
  out.rows.resize(stream.rows(), 4);
  Eigen::Index kept = 0;
  Eigen::Index first_bad = -1;
  for (Eigen::Index i = 0; i < stream.rows(); ++i) {
    const bool finite = stream.row(i).allFinite();
    const bool in_order = kept == 0 || stream(i, 0) > out.rows(kept - 1, 0);
    if (finite && in_order) {
      out.rows.row(kept++) = stream.row(i);
      continue;
    }
    if (first_bad < 0) first_bad = i;
    ++(finite ? out.dropped_out_of_order : out.dropped_nonfinite);
  }
  out.rows.conservativeResize(kept, 4);
  const Eigen::Index dropped = stream.rows() - kept;
  if (kept < min_rows || static_cast<double>(dropped) > max_dropped_fraction * static_cast<double>(stream.rows())) {
    std::ostringstream s;
    s << what << ": " << dropped << " of " << stream.rows() << " rows unusable (" << out.dropped_nonfinite
      << " non-finite, " << out.dropped_out_of_order << " out of time order";
    if (first_bad >= 0) s << ", first at row " << first_bad;
    s << "), " << kept << " left";
    throw std::invalid_argument(s.str());
  }
  return out;
}

}  // namespace oms::prediction
