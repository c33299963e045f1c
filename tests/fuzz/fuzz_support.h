// What the fuzz targets share. Each target (tests/fuzz/<reader>_fuzz.cpp) is one LLVMFuzzerTestOneInput that hands
// libFuzzer's bytes to one reader and checks the reader's side of the contract: any input comes back as a value or
// as an Error of one printable line, never as a crash, a hang or an exception. The same source is built twice: with
// clang's libFuzzer in the `fuzz` preset (tools/fuzz.sh), and with replay_main.cpp in every other build, where ctest
// replays the seed corpus and every input that ever crashed (fixtures/fuzz/<reader>/ and its regressions/).
//
// Readers that take only a path get their input as a file in a folder of the process's own on /dev/shm (memory,
// so a million executions do not wear a disk), made on first use and removed at exit; fixture files a format
// refers to (a bracket's shots, an exhibit's textures) are copied into it once.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <span>
#include <string_view>

#include "core/base/result.h"

namespace urushi::fuzz {

inline std::span<const std::byte> bytes_of(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const std::byte*>(data), size};
}
inline std::string_view text_of(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// This process's scratch folder, created on the first call.
const std::filesystem::path& scratch();

// `data` written as scratch()/name; the path.
std::filesystem::path write_input(std::string_view name, const std::uint8_t* data, std::size_t size);

// Copies each fixture (a path under fixtures/) into scratch() under its own file name, once per process.
void copy_fixtures(std::initializer_list<std::string_view> fixtures);

// Aborts, so that libFuzzer keeps the input, unless `error` is a message a terminal shows as one line: not
// empty, no control characters (core/base/quote.h escapes those in quoted input).
void check_error(const Error& error);

template <class R>
void check(const R& result) {
  if (!result) check_error(result.error());
}

}  // namespace urushi::fuzz
