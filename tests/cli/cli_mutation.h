#pragma once

// Systematic mutation of the oms program's command lines (docs/faults.md, "Bad input"): every argument of a valid
// command line is deleted, duplicated, truncated, swapped with its neighbour, or replaced by a value from a table of
// bad ones (empty, NaN, ±inf, huge, negative, zero, wrong type, wrong arity, a flag, binary garbage, a long string,
// paths that cannot be read or written). Each mutant runs as its own process, argv passed as is (no shell), in a
// scratch directory; the rules it must keep are CheckMutant's.

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace oms::testing {

struct ArgvRun {
  int status = -1;      ///< exit status if the program exited
  int signal = 0;       ///< the signal that ended it, 0 if it exited
  bool timed_out = false;
  std::string out;
  std::string err;
};

/// Runs OMS_CLI with exactly these arguments (no shell) in directory `cwd`; killed after `timeout_s`.
inline ArgvRun RunOmsArgv(const std::vector<std::string>& args, const std::string& cwd, double timeout_s) {
  ArgvRun r;
  int out_pipe[2], err_pipe[2];
  if (pipe(out_pipe) != 0) return r;
  if (pipe(err_pipe) != 0) {
    close(out_pipe[0]);
    close(out_pipe[1]);
    return r;
  }
  std::vector<std::string> storage;
  storage.reserve(args.size() + 1);
  storage.push_back(OMS_CLI);
  for (const auto& a : args) storage.push_back(a);
  std::vector<char*> argv;
  for (auto& s : storage) argv.push_back(s.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(out_pipe[1], STDOUT_FILENO);
    dup2(err_pipe[1], STDERR_FILENO);
    close(out_pipe[0]);
    close(out_pipe[1]);
    close(err_pipe[0]);
    close(err_pipe[1]);
    if (chdir(cwd.c_str()) != 0) _exit(126);
    execv(OMS_CLI, argv.data());
    _exit(127);
  }
  close(out_pipe[1]);
  close(err_pipe[1]);
  if (pid < 0) {
    close(out_pipe[0]);
    close(err_pipe[0]);
    return r;
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  std::string* sinks[2] = {&r.out, &r.err};
  int open_fds = 2;
  char buf[4096];
  while (open_fds > 0) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) {
      r.timed_out = true;
      kill(pid, SIGKILL);
      break;
    }
    if (poll(fds, 2, static_cast<int>(std::min<long long>(left, 1000))) < 0) break;
    for (int k = 0; k < 2; ++k) {
      if (fds[k].fd < 0 || (fds[k].revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
      const ssize_t n = read(fds[k].fd, buf, sizeof buf);
      if (n > 0) {
        sinks[k]->append(buf, static_cast<size_t>(n));
      } else {
        close(fds[k].fd);
        fds[k].fd = -1;
        --open_fds;
      }
    }
  }
  for (auto& f : fds)
    if (f.fd >= 0) close(f.fd);
  int st = 0;
  waitpid(pid, &st, 0);
  if (WIFEXITED(st)) r.status = WEXITSTATUS(st);
  if (WIFSIGNALED(st)) r.signal = WTERMSIG(st);
  return r;
}

struct Mutant {
  std::string what;               ///< how it was made, for the failure message
  std::vector<std::string> args;  ///< the mutated command line (without the program)
};

/// The bad values an argument is replaced by.
inline std::vector<std::string> BadValues() {
  std::string garbage;
  for (int c = 1; c < 256; c += 3) garbage.push_back(static_cast<char>(c));  // no NUL: argv cannot hold one
  return {"",
          "nan",
          "-inf",
          "1e308",
          "-1e308",
          "-1",
          "0",
          "2147483648",
          "9223372036854775808",
          "abc",
          "0.5,nan",
          "1,2,3,4,5,6",
          "--json",
          "-",
          std::string(5000, '9'),
          garbage,
          "/",
          "/proc/nonexistent/file"};  // not even root can make it
}

inline bool IsNumber(const std::string& s) {
  if (s.empty()) return false;
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return end != nullptr && *end == '\0';
}

/// Every systematic mutant of `base`.
inline std::vector<Mutant> SystematicMutants(const std::vector<std::string>& base) {
  std::vector<Mutant> m;
  const auto with = [&](size_t i, const std::string& v) {
    std::vector<std::string> a = base;
    a[i] = v;
    return a;
  };
  for (size_t i = 0; i < base.size(); ++i) {
    const std::string at = "argument " + std::to_string(i) + " '" + base[i] + "'";
    {
      std::vector<std::string> a = base;
      a.erase(a.begin() + static_cast<std::ptrdiff_t>(i));
      m.push_back({at + " deleted", a});
    }
    {
      std::vector<std::string> a = base;
      a.insert(a.begin() + static_cast<std::ptrdiff_t>(i), base[i]);
      m.push_back({at + " duplicated", a});
    }
    if (base[i].size() >= 2) m.push_back({at + " truncated", with(i, base[i].substr(0, base[i].size() / 2))});
    if (i + 1 < base.size()) {
      std::vector<std::string> a = base;
      std::swap(a[i], a[i + 1]);
      m.push_back({at + " swapped with the next", a});
    }
    if (i == 0) continue;  // the subcommand: deleting, truncating and garbage suffice
    for (const auto& v : BadValues()) m.push_back({at + " replaced by '" + v.substr(0, 40) + "'", with(i, v)});
    if (IsNumber(base[i])) {
      m.push_back({at + " negated", with(i, "-" + base[i])});
      m.push_back({at + " times 1e9", with(i, base[i] + "e9")});
      m.push_back({at + " with a unit", with(i, base[i] + "m")});
    }
    if (base[i].find(',') != std::string::npos && base[i][0] != '-') {
      const std::string s = base[i];
      m.push_back({at + " last component dropped", with(i, s.substr(0, s.rfind(',')))});
      m.push_back({at + " a component added", with(i, s + ",0")});
      m.push_back({at + " first component NaN", with(i, "nan" + s.substr(s.find(',')))});
      m.push_back({at + " first component huge", with(i, "1e300" + s.substr(s.find(',')))});
      m.push_back({at + " last component huge", with(i, s.substr(0, s.rfind(',') + 1) + "1e300")});
      m.push_back({at + " an empty component", with(i, s.substr(0, s.find(',') + 1) + s.substr(s.find(',')))});
    }
  }
  return m;
}

/// `count` random mutants of `base`, each 2 or 3 systematic mutations applied one after the other, seeded.
inline std::vector<Mutant> RandomMutants(const std::vector<std::string>& base, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Mutant> out;
  for (int k = 0; k < count; ++k) {
    Mutant cur{"", base};
    const int steps = 2 + static_cast<int>(rng() % 2);
    for (int s = 0; s < steps && !cur.args.empty(); ++s) {
      const std::vector<Mutant> next = SystematicMutants(cur.args);
      if (next.empty()) break;
      const Mutant& pick = next[rng() % next.size()];
      cur.what += (cur.what.empty() ? "" : ", then ") + pick.what;
      cur.args = pick.args;
    }
    out.push_back(cur);
  }
  return out;
}

inline std::string Printable(const std::vector<std::string>& args) {
  std::string s = "oms";
  for (const auto& a : args) {
    std::string q;
    for (unsigned char c : a.substr(0, 60)) q += (c >= 32 && c < 127) ? static_cast<char>(c) : '?';
    s += " '" + q + (a.size() > 60 ? "...'" : "'");
  }
  return s;
}

/// A NaN or an infinity in a report: nlohmann::json writes a NaN number as null, so a null in an array (the reports
/// say "no value" with a null field, never with a null element of a vector or a list).
inline bool HasNullInAnArray(const nlohmann::json& j, std::string* where, const std::string& path = "") {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      if (HasNullInAnArray(it.value(), where, path + "." + it.key())) return true;
  } else if (j.is_array()) {
    bool any_null = false;
    for (const auto& e : j) any_null = any_null || e.is_null();
    if (any_null) {
      *where = path;
      return true;
    }
    for (size_t i = 0; i < j.size(); ++i)
      if (HasNullInAnArray(j[i], where, path + "[" + std::to_string(i) + "]")) return true;
  }
  return false;
}

/// The first word of `text` that is "nan", "inf" or "infinity" (any case; words are runs of letters, digits and
/// '_'), or "". (No std::regex: GCC 12 warns inside it under the sanitizers' -O2.)
inline std::string NonFiniteWord(const std::string& text) {
  std::string word;
  const auto is_word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; };
  for (size_t i = 0; i <= text.size(); ++i) {
    if (i < text.size() && is_word(text[i])) {
      word += static_cast<char>(std::tolower(static_cast<unsigned char>(text[i])));
      continue;
    }
    if (word == "nan" || word == "inf" || word == "infinity") return word;
    word.clear();
  }
  return "";
}

/// The rules every run keeps, bad command line or not: it ends by itself in time, by exit (no signal), with 0, 1
/// (bad input) or 2 (bad usage); a refusal prints nothing on stdout and exactly one line "oms: error: ..." on
/// stderr; a success prints nothing on stderr, with --json exactly one JSON object on one line with no NaN among its
/// numbers, and without --json no "nan" or "inf" in its text.
inline void CheckMutant(const Mutant& m, const ArgvRun& r) {
  const std::string cmd = Printable(m.args) + "  [" + m.what + "]";
  ASSERT_FALSE(r.timed_out) << "hangs: " << cmd;
  ASSERT_EQ(r.signal, 0) << "killed by signal " << r.signal << ": " << cmd << "\n" << r.err;
  ASSERT_TRUE(r.status == 0 || r.status == 1 || r.status == 2) << "exit " << r.status << ": " << cmd << "\n" << r.err;
  if (r.status != 0) {
    EXPECT_EQ(r.out, "") << cmd;
    EXPECT_EQ(r.err.rfind("oms: error: ", 0), 0u) << cmd << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << cmd << "\n" << r.err;
    return;
  }
  EXPECT_EQ(r.err, "") << cmd;
  const bool json_asked = std::find(m.args.begin(), m.args.end(), "--json") != m.args.end();
  if (json_asked) {
    ASSERT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << cmd << "\n" << r.out.substr(0, 400);
    nlohmann::json j;
    ASSERT_NO_THROW(j = nlohmann::json::parse(r.out)) << cmd;
    ASSERT_TRUE(j.is_object()) << cmd;
    std::string where;
    EXPECT_FALSE(HasNullInAnArray(j, &where)) << "a NaN at " << where << ": " << cmd;
  } else {
    // the arguments themselves may be quoted back (a file named "nan" that could not be read)
    std::string text = r.out;
    for (const auto& a : m.args) {
      if (a.empty()) continue;
      for (size_t at = text.find(a); at != std::string::npos; at = text.find(a, at)) text.erase(at, a.size());
    }
    const std::string word = NonFiniteWord(text);
    EXPECT_EQ(word, "") << "a NaN or inf in the text: " << cmd;
  }
}

/// The bytes of a file ("" if it cannot be read).
inline std::string FileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

}  // namespace oms::testing
