#pragma once

// Runs the oms program (OMS_CLI, set by tests/CMakeLists.txt) as a user's script would and captures what it prints.

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace oms::testing {

struct CliRun {
  int status = -1;
  std::string out;
  std::string err;
};

/// A scratch path in a directory private to this process: ctest runs the tests of a file in parallel processes.
inline std::string Scratch(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / ("oms_cli_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

/// `oms ARGS`: exit status, stdout, stderr.
inline CliRun Oms(const std::string& args) {
  const std::string err_file = Scratch("stderr.txt");
  const std::string cmd = std::string(OMS_CLI) + " " + args + " 2>" + err_file;
  CliRun r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int st = pclose(pipe);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::ifstream e(err_file);
  r.err.assign(std::istreambuf_iterator<char>(e), {});
  std::remove(err_file.c_str());
  return r;
}

/// `oms ARGS` that must succeed and print exactly one JSON object on one line, and nothing on stderr: the object.
inline nlohmann::json OmsJson(const std::string& args) {
  const CliRun r = Oms(args);
  EXPECT_EQ(r.status, 0) << args << "\n" << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  return nlohmann::json::parse(r.out);
}

}  // namespace oms::testing
