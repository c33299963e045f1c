// The replay driver that stands in for libFuzzer outside the `fuzz` preset: every file under the folders given
// (recursively, so a reader's regressions/ come along with its seeds) goes once through LLVMFuzzerTestOneInput.
// A crash fails the ctest case by itself; an input slower than --timeout seconds fails it too, as libFuzzer's
// -timeout would, and is named; so is an input during which the process's address space grew by more than
// --max-map-mb (default 512), as libFuzzer's -malloc_limit_mb would catch: every input here is a small file, and a
// reader that maps hundreds of megabytes for one is believing a header over the bytes it has (a PNG text chunk
// that claims 600 MB). Address space, not resident memory: an allocation never touched costs no RSS, but it
// is what fails on a kiosk that does not overcommit. Files whose names start with '.' or end in ".md" are
// documentation, not input.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {
namespace fs = std::filesystem;

// VmPeak of /proc/self/status in MB: the largest the address space has been; 0 where there is no such file.
double peak_map_mb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmPeak:", 0) == 0) return std::atof(line.c_str() + 7) / 1024.0;
  return 0;
}

bool is_input(const fs::path& path) {
  const std::string name = path.filename().string();
  return !name.empty() && name[0] != '.' && path.extension() != ".md";
}

}  // namespace

int main(int argc, char** argv) {
  double timeout_s = 10;
  double max_map_mb = 512;
  std::vector<fs::path> files;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--timeout" && i + 1 < argc) {
      timeout_s = std::atof(argv[++i]);
      continue;
    }
    if (arg == "--max-map-mb" && i + 1 < argc) {
      max_map_mb = std::atof(argv[++i]);
      continue;
    }
    std::error_code ec;
    if (fs::is_directory(arg, ec)) {
      for (const auto& entry : fs::recursive_directory_iterator(arg))
        if (entry.is_regular_file() && is_input(entry.path())) files.push_back(entry.path());
    } else if (fs::is_regular_file(arg, ec)) {
      files.emplace_back(arg);
    } else {
      std::fprintf(stderr, "replay: %s: no such file or folder\n", arg.c_str());
      return 2;
    }
  }
  if (files.empty()) {
    std::fprintf(stderr, "usage: %s [--timeout SECONDS] [--max-map-mb MB] FOLDER|FILE...  (no input found)\n", argv[0]);
    return 2;
  }
  std::sort(files.begin(), files.end());
  int failed = 0;
  double longest_s = 0;
  const double start_map_mb = peak_map_mb();
  for (const fs::path& file : files) {
    std::ifstream in(file, std::ios::binary);
    const std::vector<char> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    std::fprintf(stderr, "replay: %s\n", file.c_str());
    const auto start = std::chrono::steady_clock::now();
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    longest_s = std::max(longest_s, s);
    if (s > timeout_s) {
      std::fprintf(stderr, "replay: %s took %.1f s, more than %.1f s\n", file.c_str(), s, timeout_s);
      ++failed;
    }
    if (const double grown = peak_map_mb() - start_map_mb; grown > max_map_mb) {
      std::fprintf(stderr, "replay: %s grew the address space by %.0f MB, more than %.0f MB\n", file.c_str(), grown,
                   max_map_mb);
      ++failed;
      max_map_mb = grown;  // VmPeak only rises: later inputs are measured against the new peak
    }
  }
  std::printf("replay: %zu inputs, the slowest %.3f s, address space grown by %.0f MB; %d failed\n", files.size(),
              longest_s, peak_map_mb() - start_map_mb, failed);
  return failed == 0 ? 0 : 1;
}
