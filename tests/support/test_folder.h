// The folder a test writes its files in: URUSHI_TEST_OUTPUT/<group>/<suite>.<test>, emptied first, so that a
// test never reads what an earlier run left and ctest's parallel processes never share one.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace urushi::testing {

inline std::filesystem::path fresh_test_folder(const std::string& group) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path d =
      std::filesystem::path(URUSHI_TEST_OUTPUT) / group / (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace urushi::testing
