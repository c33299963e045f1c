#include "core/brdf/table_file.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <numbers>
#include <optional>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "core/base/atomic_file.h"
#include "core/base/line_reader.h"
#include "core/base/read_file.h"

namespace urushi {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;

std::string format_float(float v) {
  char buffer[32];
  auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);  // shortest text that reads back exactly
  return std::string(buffer, end);
}

bool parse_float(std::string_view s, float& out) {
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && ptr == s.data() + s.size();
}

bool parse_int(std::string_view s, int& out) {
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && ptr == s.data() + s.size();
}

const char* interpolation_word(Interpolation i) {
  return i == Interpolation::kCubic ? "cubic" : "multilinear";
}
const char* values_word(ValueSpace v) {
  return v == ValueSpace::kLog ? "log" : "linear";
}

constexpr int kMaxNodes = 4096;       // per axis, in files
constexpr int kMaxEntries = 1 << 24;  // in files: keeps a corrupt header from asking for gigabytes

}  // namespace

Status write_table(const std::filesystem::path& path, const SpecularFrameTable& table) {
  const SpecularFrameLayout& l = table.layout();
  std::string source = table.source_name();
  std::replace(source.begin(), source.end(), '\n', ' ');
  std::string text = std::string(kTableMagic) + " " + std::to_string(kTableVersion) + "\n";
  text += "source " + source + "\n";
  text += "psi " + std::to_string(l.n_psi) + (l.psi_centred ? " centred" : " ends") + "\n";
  text += "theta " + std::to_string(l.n_theta) + " " + format_float(l.theta_max) + " " + format_float(l.theta_grading) +
          "\n";
  text += "phi " + std::to_string(l.n_phi) + "\n";
  text += std::string("interpolation ") + interpolation_word(l.options.interpolation) + "\n";
  text += std::string("values ") + values_word(l.options.values) + "\n";
  text += "entries " + std::to_string(table.entries().size()) + "\n";
  for (const Rgb& e : table.entries())
    text += format_float(e.r) + " " + format_float(e.g) + " " + format_float(e.b) + "\n";
  text += "end\n";
  return write_file_atomically(path, std::as_bytes(std::span(text.data(), text.size())));
}

bool looks_like_table(std::span<const std::byte> bytes) {
  if (bytes.size() <= kTableMagic.size()) return false;
  if (std::memcmp(bytes.data(), kTableMagic.data(), kTableMagic.size()) != 0) return false;
  const char next = static_cast<char>(bytes[kTableMagic.size()]);
  return next == ' ' || next == '\n' || next == '\r';
}

Result<SpecularFrameTable> read_table(const std::filesystem::path& path) {
  auto bytes = read_file(path);
  if (!bytes) return bytes.error();
  const std::string_view text(reinterpret_cast<const char*>(bytes->data()), bytes->size());
  LineReader reader(text, path.string());
  auto fail = [&](const std::string& problem) { return reader.error(problem); };
  std::string_view line;
  // A header line "key values…"; the error names the key that was expected.
  auto header = [&](const char* key, std::vector<std::string_view>& values) -> std::optional<Error> {
    if (!reader.next(line)) return fail(std::string("file ends before the '") + key + "' line");
    std::vector<std::string_view> w = split_words(line);
    if (w.empty() || w[0] != key) return fail(std::string("expected '") + key + " ...', got " + quote_token(line));
    values.assign(w.begin() + 1, w.end());
    return std::nullopt;
  };
  auto count = [&](const char* key, std::string_view value, int& out) -> std::optional<Error> {
    if (!parse_int(value, out) || out < 1 || out > kMaxNodes)
      return fail(std::string(key) + " count must be a whole number from 1 to " + std::to_string(kMaxNodes) + ", got " +
                  quote_token(value));
    return std::nullopt;
  };

  if (!reader.next(line)) return reader.error_on(1, "empty file, not a specular-frame table");
  {
    std::vector<std::string_view> w = split_words(line);
    if (w.empty() || w[0] != kTableMagic)
      return fail("not a specular-frame table (the first line must be '" + std::string(kTableMagic) + " " +
                  std::to_string(kTableVersion) + "')");
    int version = 0;
    if (w.size() != 2 || !parse_int(w[1], version)) return fail("bad version line " + quote_token(line));
    if (version != kTableVersion)
      return fail("table version " + std::to_string(version) + ", but this urushi reads version " +
                  std::to_string(kTableVersion));
  }
  SpecularFrameLayout layout;
  std::vector<std::string_view> v;
  if (auto e = header("source", v)) return *e;
  std::string source_name;
  for (std::string_view s : v) {  // append, not + : GCC 12's false -Wrestrict
    if (!source_name.empty()) source_name.push_back(' ');
    source_name.append(s);
  }
  if (auto e = header("psi", v)) return *e;
  if (v.size() != 2 || (v[1] != "centred" && v[1] != "ends"))
    return fail("expected 'psi COUNT centred|ends', got " + quote_token(line));
  if (auto e = count("psi", v[0], layout.n_psi)) return *e;
  layout.psi_centred = v[1] == "centred";
  if (auto e = header("theta", v)) return *e;
  if (v.size() != 3) return fail("expected 'theta COUNT THETA_MAX GRADING', got " + quote_token(line));
  if (auto e = count("theta", v[0], layout.n_theta)) return *e;
  if (!parse_float(v[1], layout.theta_max) || !(layout.theta_max > 0.0f && layout.theta_max <= kPi))
    return fail("theta_max must be in (0, pi], got " + quote_token(v[1]));
  if (!parse_float(v[2], layout.theta_grading) || !(layout.theta_grading >= 0.25f && layout.theta_grading <= 16.0f))
    return fail("theta grading must be in [0.25, 16], got " + quote_token(v[2]));
  if (auto e = header("phi", v)) return *e;
  if (v.size() != 1) return fail("expected 'phi COUNT', got " + quote_token(line));
  if (auto e = count("phi", v[0], layout.n_phi)) return *e;
  if (auto e = header("interpolation", v)) return *e;
  if (v.size() == 1 && v[0] == "cubic") {
    layout.options.interpolation = Interpolation::kCubic;
  } else if (v.size() == 1 && v[0] == "multilinear") {
    layout.options.interpolation = Interpolation::kMultilinear;
  } else {
    return fail("interpolation must be 'cubic' or 'multilinear', got " + quote_token(line));
  }
  if (auto e = header("values", v)) return *e;
  if (v.size() == 1 && v[0] == "log") {
    layout.options.values = ValueSpace::kLog;
  } else if (v.size() == 1 && v[0] == "linear") {
    layout.options.values = ValueSpace::kLinear;
  } else {
    return fail("values must be 'log' or 'linear', got " + quote_token(line));
  }
  if (auto e = header("entries", v)) return *e;
  const long long grid = static_cast<long long>(layout.n_psi) * layout.n_theta * layout.n_phi;
  const std::string grid_text = std::to_string(layout.n_psi) + "x" + std::to_string(layout.n_theta) + "x" +
                                std::to_string(layout.n_phi) + " = " + std::to_string(grid);
  if (grid > kMaxEntries) return fail("grid " + grid_text + " is larger than " + std::to_string(kMaxEntries));
  int declared = 0;
  if (v.size() != 1 || !parse_int(v[0], declared)) return fail("expected 'entries COUNT', got " + quote_token(line));
  if (declared != grid) return fail("entries " + std::to_string(declared) + ", but the grid has " + grid_text);

  std::vector<Rgb> entries;
  entries.reserve(static_cast<std::size_t>(grid));
  for (long long i = 0; i < grid; ++i) {
    if (!reader.next(line))
      return fail("file ends after " + std::to_string(i) + " of " + std::to_string(grid) + " entries");
    std::vector<std::string_view> w = split_words(line);
    Rgb e;
    if (w.size() != 3) return fail("expected an entry 'R G B', got " + quote_token(line));
    for (int c = 0; c < 3; ++c) {
      if (!parse_float(w[c], e[c])) {
        // from_chars reads "nan" and "inf" too; those are named as what they are, below.
        return fail("entry " + quote_token(w[c]) + " is not a number");
      }
      if (!std::isfinite(e[c])) return fail("entry " + quote_token(w[c]) + " is not finite");
      if (e[c] < 0.0f) return fail("entry " + quote_token(w[c]) + " is negative");
    }
    entries.push_back(e);
  }
  if (!reader.next(line) || split_words(line) != std::vector<std::string_view>{"end"})
    return fail("expected 'end' after " + std::to_string(grid) + " entries");
  while (reader.next(line)) {
    if (!split_words(line).empty()) return fail("unexpected text after 'end': " + quote_token(line));
  }
  return SpecularFrameTable(layout, std::move(entries), source_name);
}

}  // namespace urushi
