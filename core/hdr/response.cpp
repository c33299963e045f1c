#include "core/hdr/response.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <sstream>
#include <string_view>

#include "core/base/atomic_file.h"
#include "core/base/line_reader.h"
#include "core/base/quote.h"
#include "core/base/read_file.h"

namespace urushi {
namespace {

constexpr const char* kMagic = "urushi-response 1";
constexpr const char* kChannel[3] = {"red", "green", "blue"};

}  // namespace

Status validate_response(const std::string& where, const CameraResponse& r) {
  if (r.levels < 2 || r.levels > 65536)
    return error_at(where, "levels " + std::to_string(r.levels) + " is not 2 … 65536");
  for (int c = 0; c < 3; ++c) {
    const auto& g = r.g[c];
    if (g.size() != static_cast<std::size_t>(r.levels))
      return error_at(where, std::string(kChannel[c]) + " has " + std::to_string(g.size()) + " values, expected " +
                                 std::to_string(r.levels));
    for (int z = 0; z < r.levels; ++z) {
      if (!std::isfinite(g[z]))
        return error_at(where, std::string(kChannel[c]) + " g(" + std::to_string(z) + ") is not a finite number");
      if (z > 0 && g[z] < g[z - 1])
        return error_at(where, std::string(kChannel[c]) + " g falls from code " + std::to_string(z - 1) + " to " +
                                   std::to_string(z) + ": a response must not decrease");
    }
    if (!(g.back() > g.front())) return error_at(where, std::string(kChannel[c]) + " g is flat: not a response");
  }
  return {};
}

Status write_response(const std::filesystem::path& path, const CameraResponse& r) {
  if (Status s = validate_response(path.string(), r); !s) return s;
  std::string text = std::string(kMagic) + "\nlevels " + std::to_string(r.levels) + "\n";
  text += "# balance: " + r.balance + "\n";
  text += "# code g_red g_green g_blue   (g = ln of the exposure E*dt that gives the code; Debevec-Malik)\n";
  char line[128];
  for (int z = 0; z < r.levels; ++z) {
    // %.9g round-trips a float; g is double but nothing downstream needs more than float precision.
    std::snprintf(line, sizeof line, "%d %.9g %.9g %.9g\n", z, r.g[0][z], r.g[1][z], r.g[2][z]);
    text += line;
  }
  return write_file_atomically(path, std::as_bytes(std::span(text.data(), text.size())));
}

Result<CameraResponse> read_response(const std::filesystem::path& path) {
  const std::string where = path.string();
  auto bytes = read_file(path);
  if (!bytes) return bytes.error();
  LineReader reader(std::string_view(reinterpret_cast<const char*>(bytes->data()), bytes->size()), where);
  CameraResponse r;
  std::string line;
  auto at = [&](const std::string& problem) { return reader.error(problem); };
  // The next line that is not blank or a comment; comments may carry the balance.
  auto next = [&]() {
    for (std::string_view text; reader.next(text);) {
      line.assign(text);
      if (line.rfind("# balance: ", 0) == 0) r.balance = line.substr(11);
      if (line.empty() || line[0] == '#') continue;
      return true;
    }
    return false;
  };
  if (!next()) return error_at(where, "empty file, expected \"" + std::string(kMagic) + "\"");
  if (line != kMagic) {
    if (line.rfind("urushi-response ", 0) == 0)
      return at("unsupported version " + quote_input(line) + " (this urushi reads \"" + kMagic + "\")");
    return at("not a response file: expected \"" + std::string(kMagic) + "\"");
  }
  if (!next()) return at("missing the \"levels N\" line");
  {
    std::istringstream words(line);
    std::string key, rest;
    long long levels = 0;
    if (!(words >> key >> levels) || key != "levels" || (words >> rest) || levels < 2 || levels > 65536)
      return at("expected \"levels N\" with N from 2 to 65536, got " + quote_input(line));
    r.levels = static_cast<int>(levels);
  }
  for (auto& g : r.g) g.resize(r.levels);
  for (int z = 0; z < r.levels; ++z) {
    if (!next())
      return at("ends after code " + std::to_string(z - 1) + ", expected " + std::to_string(r.levels) + " codes");
    std::istringstream words(line);
    long long code = -1;
    std::string v[3], rest;
    if (!(words >> code >> v[0] >> v[1] >> v[2]) || (words >> rest))
      return at("expected \"code g_red g_green g_blue\", got " + quote_input(line));
    if (code != z) return at("code " + std::to_string(code) + " where " + std::to_string(z) + " was expected");
    for (int c = 0; c < 3; ++c) {
      char* end = nullptr;
      // Rounded to float: the precision the file promises, so a response read back merges to the same bits.
      r.g[c][z] = static_cast<float>(std::strtod(v[c].c_str(), &end));
      if (end == v[c].c_str() || *end != '\0' || !std::isfinite(r.g[c][z]))
        return at(std::string(kChannel[c]) + " value " + quote_input(v[c]) + " is not a finite number");
    }
  }
  if (next()) return at("unexpected line after the last code");
  if (Status s = validate_response(where, r); !s) return s.error();
  return r;
}

}  // namespace urushi
