#include "tests/fuzz/fuzz_support.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <system_error>

namespace urushi::fuzz {
namespace fs = std::filesystem;

namespace {

fs::path make_scratch() {
  std::error_code ec;
  // tools/fuzz.sh names a folder of its own, which it removes whatever its targets leave (a crash skips atexit).
  const char* given = std::getenv("URUSHI_FUZZ_SCRATCH");
  fs::path root = given != nullptr && *given != '\0' ? fs::path(given) : fs::path("/dev/shm");
  if (!fs::is_directory(root, ec)) root = fs::temp_directory_path();
  fs::path folder = root / ("urushi-fuzz-" + std::to_string(::getpid()));
  fs::create_directories(folder, ec);
  if (ec) {
    std::fprintf(stderr, "fuzz: cannot make %s: %s\n", folder.c_str(), ec.message().c_str());
    std::abort();
  }
  return folder;
}

}  // namespace

const fs::path& scratch() {
  static const fs::path folder = make_scratch();
  // Destroyed after `folder` is made and before it is destroyed, so the folder goes at any normal exit.
  static const struct Remover {
    ~Remover() {
      std::error_code ec;
      fs::remove_all(folder, ec);
    }
  } remover;
  return folder;
}

fs::path write_input(std::string_view name, const std::uint8_t* data, std::size_t size) {
  fs::path path = scratch() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!out.flush()) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path;
}

void copy_fixtures(std::initializer_list<std::string_view> fixtures) {
  for (std::string_view fixture : fixtures) {
    const fs::path from = fs::path(URUSHI_FIXTURES) / fixture;
    std::error_code ec;
    fs::copy_file(from, scratch() / from.filename(), fs::copy_options::overwrite_existing, ec);
    if (ec) {
      std::fprintf(stderr, "fuzz: cannot copy %s: %s\n", from.c_str(), ec.message().c_str());
      std::abort();
    }
  }
}

void check_error(const Error& error) {
  bool printable = !error.message.empty();
  for (const char c : error.message) printable &= static_cast<unsigned char>(c) >= 0x20 && c != 0x7f;
  if (printable) return;
  std::string shown;
  for (const char c : error.message) {
    char hex[8];
    std::snprintf(hex, sizeof hex, "\\x%02x", static_cast<unsigned char>(c));
    shown += static_cast<unsigned char>(c) >= 0x20 && c != 0x7f ? std::string(1, c) : std::string(hex);
  }
  std::fprintf(stderr, "fuzz: an error message that is not one printable line: %s\n", shown.c_str());
  std::abort();
}

}  // namespace urushi::fuzz
