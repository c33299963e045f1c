// Helpers shared by the image tests: a fresh output folder per test (ctest runs tests in parallel), fixture
// paths, raw file bytes, and the assertion every bad-input test makes about an Error.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/base/result.h"

namespace urushi::testing {

inline std::filesystem::path fixture(const std::string& name) {
  return std::filesystem::path(URUSHI_FIXTURES) / "image" / name;
}

// An empty folder named after the running test, under the build's test-output folder.
inline std::filesystem::path test_folder() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto folder =
      std::filesystem::path(URUSHI_TEST_OUTPUT) / "image" / (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  return folder;
}

inline std::vector<std::byte> read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<char> chars((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::byte> bytes(chars.size());
  for (std::size_t i = 0; i < chars.size(); ++i) bytes[i] = static_cast<std::byte>(chars[i]);
  return bytes;
}

inline void write_bytes(const std::filesystem::path& path, const std::vector<std::byte>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

inline std::vector<std::string> folder_entries(const std::filesystem::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

// An Error as the conventions require: one line, naming the file.
inline ::testing::AssertionResult is_error_naming(const Error& error, const std::filesystem::path& path) {
  const std::string& message = error.message;
  if (message.find('\n') != std::string::npos || message.find('\r') != std::string::npos) {
    return ::testing::AssertionFailure() << "message is not one line: \"" << message << "\"";
  }
  if (message.rfind(path.string() + ": ", 0) != 0) {
    return ::testing::AssertionFailure() << "message does not start with \"" << path.string() << ": \": \"" << message
                                         << "\"";
  }
  if (message.size() <= path.string().size() + 2) {
    return ::testing::AssertionFailure() << "message names no problem: \"" << message << "\"";
  }
  return ::testing::AssertionSuccess();
}

template <class T>
::testing::AssertionResult fails_naming(const Result<T>& result, const std::filesystem::path& path) {
  if (result.ok()) return ::testing::AssertionFailure() << "succeeded on " << path;
  return is_error_naming(result.error(), path);
}

inline ::testing::AssertionResult fails_naming(const Status& status, const std::filesystem::path& path) {
  if (status.ok()) return ::testing::AssertionFailure() << "succeeded on " << path;
  return is_error_naming(status.error(), path);
}

}  // namespace urushi::testing
