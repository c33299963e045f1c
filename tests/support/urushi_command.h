// Running the `urushi` program from a test, as a user runs it from the shell: the tests of tests/cli,
// tests/hdr and tests/makie check what it prints, what it exits with and which files it leaves.
// URUSHI_BINARY is the shell command that starts the urushi program: its path, behind the emulator when
// cross-built (set per test target in CMake, tests/CMakeLists.txt).
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace urushi::testing {

struct CommandResult {
  int exit_code;
  std::string err;
  std::string out;
};

inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// `<program> <args>` through the shell; stdout and stderr go to files in `folder` and come back in the result.
inline CommandResult run_program(const std::string& program, const std::string& args,
                                 const std::filesystem::path& folder) {
  const std::filesystem::path err = folder / "stderr.txt", out = folder / "stdout.txt";
  const std::string command = program + " " + args + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(err), slurp(out)};
}

#ifdef URUSHI_BINARY
inline CommandResult run_urushi(const std::string& args, const std::filesystem::path& folder) {
  return run_program(URUSHI_BINARY, args, folder);
}
#endif

// The project's rule for bad input: a non-zero exit, exactly one line on stderr mentioning the problem, and no
// output file.
inline void expect_one_line_failure(const CommandResult& r, const std::string& args, const std::string& must_mention,
                                    const std::filesystem::path& output) {
  EXPECT_NE(r.exit_code, 0) << args;
  EXPECT_NE(r.err.find(must_mention), std::string::npos) << args << "\nstderr: " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\nstderr: " << r.err;
  EXPECT_FALSE(std::filesystem::exists(output)) << output;
}

}  // namespace urushi::testing
