#include "core/geometry/obj.h"

#include <algorithm>
#include <cerrno>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <initializer_list>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "core/base/atomic_file.h"
#include "core/base/line_reader.h"
#include "core/base/read_file.h"
#include "core/geometry/polygon.h"

namespace urushi {
namespace {

constexpr std::uint32_t kMissing = UINT32_MAX;

// One face corner as indices into the file's v / vt / vn lists, 0-based, kMissing where the face gives none.
struct Corner {
  std::uint32_t v, vt, vn;
};

struct Face {
  std::uint32_t first_corner;
  std::uint32_t line;
};

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

class Tokens {
 public:
  explicit Tokens(std::string_view line) : p_(line.data()), end_(line.data() + line.size()) {}
  // The next whitespace-separated token; empty at the end of the line or at a trailing '#' comment.
  std::string_view next() {
    while (p_ < end_ && is_space(*p_)) ++p_;
    if (p_ == end_ || *p_ == '#') {
      p_ = end_;
      return {};
    }
    const char* start = p_;
    while (p_ < end_ && !is_space(*p_)) ++p_;
    return {start, static_cast<std::size_t>(p_ - start)};
  }

 private:
  const char* p_;
  const char* end_;
};

// nullopt on success, else the problem.
std::optional<std::string> parse_number(std::string_view token, float& out) {
  std::string_view digits = token;
  if (!digits.empty() && digits[0] == '+') digits.remove_prefix(1);  // from_chars rejects a leading '+'
  double value = 0.0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (ec == std::errc::result_out_of_range) return "number " + quote_token(token) + " is out of range";
  if (ec != std::errc() || end != digits.data() + digits.size()) {
    return "cannot parse " + quote_token(token) + " as a number";
  }
  if (!std::isfinite(value)) return "coordinate " + quote_token(token) + " is not finite";
  if (std::abs(value) > double{FLT_MAX}) return "number " + quote_token(token) + " is out of range";
  out = static_cast<float>(value);
  return std::nullopt;
}

const char* kind_name(int kind) {
  static const char* const kNames[] = {"vertex", "texture coordinate", "normal"};
  return kNames[kind];
}

bool one_of(std::string_view word, std::initializer_list<std::string_view> words) {
  return std::find(words.begin(), words.end(), word) != words.end();
}

glm::vec3 unit_or(const glm::vec3& v, const glm::vec3& fallback) {
  const float length = glm::length(v);
  return length > 0.0f && std::isfinite(length) ? v / length : fallback;
}

// Growing million-element arrays by doubling copies them over and over, and page-faults every copy. OBJ
// files are long runs of one statement (all v, then all f), so counting statements in a few slices spread
// through the file estimates each array's size well enough to allocate it once, without a second pass over
// the whole text. A low estimate only costs some growth.
constexpr std::size_t kSampleSlices = 32;
constexpr std::size_t kSliceBytes = 16 << 10;

struct StatementCounts {
  std::size_t v = 0, vt = 0, vn = 0, f = 0;
};

// Counts statements on the lines that start inside `slice` (after its first newline).
void count_statements(std::string_view slice, StatementCounts& counts) {
  for (std::size_t pos = slice.find('\n'); pos != std::string_view::npos && pos + 2 < slice.size();
       pos = slice.find('\n', pos + 1)) {
    const char a = slice[pos + 1], b = slice[pos + 2];
    counts.v += a == 'v' && b == ' ';
    counts.vt += a == 'v' && b == 't';
    counts.vn += a == 'v' && b == 'n';
    counts.f += a == 'f' && b == ' ';
  }
}

class ObjParser {
 public:
  explicit ObjParser(std::string_view name) : lines_({}, std::string(name)) {}

  // `counts` were found in a sample `scale` times smaller than the file.
  void reserve(const StatementCounts& counts, double scale) {
    auto estimate = [scale](std::size_t count) { return static_cast<std::size_t>(1.1 * count * scale); };
    positions_.reserve(estimate(counts.v));
    uvs_.reserve(estimate(counts.vt));
    normals_.reserve(estimate(counts.vn));
    faces_.reserve(estimate(counts.f));
    corners_.reserve(3 * estimate(counts.f));
  }

  // Parses whole lines; only the end of the file may lack its final newline. Text may come in pieces.
  std::optional<Error> feed(std::string_view text) {
    if (!started_ && text.size() >= 3 && std::memcmp(text.data(), "\xEF\xBB\xBF", 3) == 0) {
      text.remove_prefix(3);
    }
    started_ = true;
    lines_.continue_with(text);
    for (std::string_view line; lines_.next(line);) {
      if (!content_) content_ = line.find_first_not_of(" \t\r\v\f") != std::string_view::npos;
      if (std::optional<std::string> problem = parse_line(line, lines_.line_number())) return lines_.error(*problem);
    }
    return std::nullopt;
  }

  Result<Mesh> finish() {
    if (faces_.empty()) {
      const int last = std::max(lines_.line_number(), 1);
      if (!content_) return error(last, "no triangles: the file is empty");
      return error(last, "no triangles: the file has " + std::to_string(positions_.size()) + " vertices but no faces");
    }
    return build();
  }

 private:
  Error error(int line, const std::string& problem) const { return lines_.error_on(line, problem); }

  std::optional<std::string> parse_line(std::string_view text, int line) {
    Tokens tokens(text);
    const std::string_view keyword = tokens.next();
    if (keyword.empty()) return std::nullopt;
    if (keyword == "v") return parse_vertex(tokens);
    if (keyword == "vt") return parse_uv(tokens);
    if (keyword == "vn") return parse_normal(tokens);
    if (keyword == "f") return parse_face(tokens, line);
    // Grouping, materials and non-surface elements: nothing a single-material mesh needs.
    if (one_of(keyword, {"o", "g", "s", "usemtl", "mtllib", "l", "p", "vp", "mg", "maplib", "usemap", "lod",
                         "shadow_obj", "trace_obj", "bevel", "c_interp", "d_interp"})) {
      return std::nullopt;
    }
    if (one_of(keyword, {"cstype", "deg", "bmat", "step", "curv", "curv2", "surf", "parm", "trim", "hole", "scrv", "sp",
                         "end", "con"})) {
      return "free-form geometry (" + quote_token(keyword) + ") is not supported; export the model as polygons";
    }
    return "unknown statement " + quote_token(keyword);
  }

  // Reads up to `wanted` numbers into `values`, then requires any further tokens to be numbers as well
  // (a `v` may carry w or vertex colours, which are checked but ignored). Returns how many it found.
  std::optional<std::string> numbers(Tokens& tokens, float* values, int wanted, int& found) {
    found = 0;
    for (std::string_view token = tokens.next(); !token.empty(); token = tokens.next()) {
      float ignored = 0.0f;
      if (auto problem = parse_number(token, found < wanted ? values[found] : ignored)) return problem;
      ++found;
    }
    return std::nullopt;
  }

  std::optional<std::string> parse_vertex(Tokens& tokens) {
    float xyz[3] = {0, 0, 0};
    int found = 0;
    if (auto problem = numbers(tokens, xyz, 3, found)) return problem;
    if (found < 3) return "vertex has " + std::to_string(found) + " coordinates, needs 3";
    positions_.emplace_back(xyz[0], xyz[1], xyz[2]);
    return std::nullopt;
  }

  std::optional<std::string> parse_uv(Tokens& tokens) {
    float uvw[3] = {0, 0, 0};
    int found = 0;
    if (auto problem = numbers(tokens, uvw, 3, found)) return problem;
    if (found < 1 || found > 3) {
      return "texture coordinate has " + std::to_string(found) + " values, needs 1 to 3";
    }
    uvs_.emplace_back(uvw[0], uvw[1]);
    return std::nullopt;
  }

  std::optional<std::string> parse_normal(Tokens& tokens) {
    float xyz[3] = {0, 0, 0};
    int found = 0;
    if (auto problem = numbers(tokens, xyz, 3, found)) return problem;
    if (found != 3) return "normal has " + std::to_string(found) + " values, needs 3";
    glm::vec3 n(xyz[0], xyz[1], xyz[2]);
    // Only renormalise what is visibly off: rescaling an already unit vector would perturb its last bits
    // and break exact round trips through write_obj.
    const float length2 = glm::dot(n, n);
    if (std::abs(length2 - 1.0f) > 1e-5f) n = unit_or(n, glm::vec3(0.0f, 0.0f, 1.0f));
    normals_.push_back(n);
    return std::nullopt;
  }

  // One index field of a face corner: 1-based, or negative counting back from the latest definition.
  std::optional<std::string> parse_index(std::string_view field, std::string_view corner, int kind, std::size_t defined,
                                         std::uint32_t& out) {
    long long value = 0;
    const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
    if (ec == std::errc::result_out_of_range) {
      return std::string(kind_name(kind)) + " index " + quote_token(field) + " out of range";
    }
    if (ec != std::errc() || end != field.data() + field.size()) {
      return "cannot parse face corner " + quote_token(corner) + " (expected v, v/vt, v//vn or v/vt/vn)";
    }
    if (value == 0) {
      return "index 0 in face corner " + quote_token(corner) + " is invalid (OBJ indices start at 1)";
    }
    if (value < 0) {
      if (static_cast<unsigned long long>(-(value + 1)) >= defined) {
        return "relative " + std::string(kind_name(kind)) + " index " + std::to_string(value) +
               " reaches before the first one (" + std::to_string(defined) + " defined so far)";
      }
      out = static_cast<std::uint32_t>(static_cast<long long>(defined) + value);
      return std::nullopt;
    }
    if (value >= static_cast<long long>(kMissing)) {
      return std::string(kind_name(kind)) + " index " + std::to_string(value) + " out of range";
    }
    out = static_cast<std::uint32_t>(value - 1);  // checked against the final counts in build()
    return std::nullopt;
  }

  std::optional<std::string> parse_face(Tokens& tokens, int line) {
    const auto first = static_cast<std::uint32_t>(corners_.size());
    const std::size_t defined[3] = {positions_.size(), uvs_.size(), normals_.size()};
    for (std::string_view token = tokens.next(); !token.empty(); token = tokens.next()) {
      Corner corner{kMissing, kMissing, kMissing};
      std::uint32_t* slots[3] = {&corner.v, &corner.vt, &corner.vn};
      std::string_view rest = token;
      for (int kind = 0; kind < 3; ++kind) {
        const std::size_t slash = rest.find('/');
        const std::string_view field = rest.substr(0, slash);
        if (!field.empty()) {
          if (auto problem = parse_index(field, token, kind, defined[kind], *slots[kind])) return problem;
        } else if (kind == 0) {
          return "face corner " + quote_token(token) + " has no vertex index";
        }
        if (slash == std::string_view::npos) break;
        rest.remove_prefix(slash + 1);
        if (kind == 2) return "cannot parse face corner " + quote_token(token) + " (too many '/')";
      }
      corners_.push_back(corner);
    }
    const std::size_t count = corners_.size() - first;
    if (count < 3) {
      corners_.resize(first);
      return "face has " + std::to_string(count) + (count == 1 ? " corner" : " corners") + ", needs at least 3";
    }
    faces_.push_back({first, static_cast<std::uint32_t>(line)});
    return std::nullopt;
  }

  std::optional<Error> check_ranges() const {
    const std::size_t counts[3] = {positions_.size(), uvs_.size(), normals_.size()};
    const char* const plural[3] = {"vertices", "texture coordinates", "normals"};
    for (std::size_t f = 0; f < faces_.size(); ++f) {
      const std::size_t end = f + 1 < faces_.size() ? faces_[f + 1].first_corner : corners_.size();
      for (std::size_t c = faces_[f].first_corner; c < end; ++c) {
        const std::uint32_t indices[3] = {corners_[c].v, corners_[c].vt, corners_[c].vn};
        for (int kind = 0; kind < 3; ++kind) {
          if (indices[kind] != kMissing && indices[kind] >= counts[kind]) {
            return error(static_cast<int>(faces_[f].line), "face " + std::string(kind_name(kind)) + " index " +
                                                               std::to_string(std::uint64_t{indices[kind]} + 1) +
                                                               " out of range (file has " +
                                                               std::to_string(counts[kind]) + " " + plural[kind] + ")");
          }
        }
      }
    }
    return std::nullopt;
  }

  Result<Mesh> build() {
    if (std::optional<Error> bad = check_ranges()) return *bad;

    // Number the distinct (v, vt, vn) triples in (v, vt, vn) order: a counting sort by v, then a small sort
    // of each v's bucket. No hash table, and the order is the file's.
    const std::size_t nv = positions_.size();
    std::vector<std::uint32_t> bucket_start(nv + 1, 0);
    for (const Corner& c : corners_) ++bucket_start[c.v + 1];
    for (std::size_t v = 0; v < nv; ++v) bucket_start[v + 1] += bucket_start[v];
    // Scratch arrays as big as the corner list are left uninitialised: every element is written before use.
    const std::unique_ptr<std::uint32_t[]> order(new std::uint32_t[corners_.size()]);
    {
      std::vector<std::uint32_t> fill(bucket_start.begin(), bucket_start.end() - 1);
      for (std::size_t c = 0; c < corners_.size(); ++c) {
        order[fill[corners_[c].v]++] = static_cast<std::uint32_t>(c);
      }
    }
    auto key = [this](std::uint32_t c) { return (std::uint64_t{corners_[c].vt} << 32) | corners_[c].vn; };
    // Two passes, counting first, so the mesh's arrays are allocated once at their final size.
    std::size_t unique = 0;
    for (std::size_t v = 0; v < nv; ++v) {
      std::uint32_t* const begin = order.get() + bucket_start[v];
      std::uint32_t* const end = order.get() + bucket_start[v + 1];
      if (end - begin > 1) {
        std::sort(begin, end, [&](std::uint32_t a, std::uint32_t b) { return key(a) < key(b); });
      }
      for (auto it = begin; it != end; ++it) unique += it == begin || key(*it) != key(*(it - 1));
    }
    Mesh mesh;
    mesh.positions.resize(unique);
    mesh.uvs.resize(unique);
    mesh.normals.resize(unique);
    const std::unique_ptr<std::uint32_t[]> vertex_of_corner(new std::uint32_t[corners_.size()]);
    std::vector<std::uint32_t> source_position(unique);  // per mesh vertex, for normals computed per position
    std::vector<bool> needs_normal(unique, false);
    bool any_missing_normal = false;
    std::uint32_t next = 0;
    for (std::size_t v = 0; v < nv; ++v) {
      std::uint32_t* const begin = order.get() + bucket_start[v];
      std::uint32_t* const end = order.get() + bucket_start[v + 1];
      for (auto it = begin; it != end; ++it) {
        if (it == begin || key(*it) != key(*(it - 1))) {
          const Corner& c = corners_[*it];
          mesh.positions[next] = positions_[v];
          mesh.uvs[next] = c.vt == kMissing ? glm::vec2(0.0f) : uvs_[c.vt];
          mesh.normals[next] = c.vn == kMissing ? glm::vec3(0.0f) : normals_[c.vn];
          source_position[next] = static_cast<std::uint32_t>(v);
          needs_normal[next] = c.vn == kMissing;
          any_missing_normal = any_missing_normal || c.vn == kMissing;
          ++next;
        }
        vertex_of_corner[*it] = next - 1;
      }
    }

    mesh.triangles.reserve(corners_.size() - 2 * faces_.size());
    // Normals the file leaves out are summed per OBJ position from whole polygons (twice the vector area),
    // so a quad weighs the same at each of its corners whichever way it was split into triangles.
    std::vector<glm::vec3> sums(any_missing_normal ? nv : 0, glm::vec3(0.0f));
    std::vector<glm::vec3> polygon;
    std::vector<glm::uvec3> local;
    for (std::size_t f = 0; f < faces_.size(); ++f) {
      const std::size_t first = faces_[f].first_corner;
      const std::size_t end = f + 1 < faces_.size() ? faces_[f + 1].first_corner : corners_.size();
      const std::size_t before = mesh.triangles.size();
      if (end - first == 3) {
        mesh.triangles.emplace_back(vertex_of_corner[first], vertex_of_corner[first + 1], vertex_of_corner[first + 2]);
      } else {
        polygon.clear();
        local.clear();
        for (std::size_t c = first; c < end; ++c) polygon.push_back(positions_[corners_[c].v]);
        triangulate_polygon(polygon, local);
        for (const glm::uvec3& t : local) {
          mesh.triangles.emplace_back(vertex_of_corner[first + t.x], vertex_of_corner[first + t.y],
                                      vertex_of_corner[first + t.z]);
        }
      }
      if (!any_missing_normal) continue;
      glm::vec3 area(0.0f);
      for (std::size_t t = before; t < mesh.triangles.size(); ++t) {
        const glm::uvec3& tri = mesh.triangles[t];
        area +=
            glm::cross(mesh.positions[tri.y] - mesh.positions[tri.x], mesh.positions[tri.z] - mesh.positions[tri.x]);
      }
      for (std::size_t c = first; c < end; ++c) sums[corners_[c].v] += area;
    }

    if (any_missing_normal) {
      for (std::size_t i = 0; i < mesh.normals.size(); ++i) {
        if (needs_normal[i]) mesh.normals[i] = unit_or(sums[source_position[i]], glm::vec3(0.0f, 0.0f, 1.0f));
      }
    }
    return mesh;
  }

  LineReader lines_;  // the whole file's line count, across the pieces feed() is given
  bool started_ = false;
  bool content_ = false;  // any non-blank line, to tell an empty file from one without faces
  std::vector<glm::vec3> positions_;
  std::vector<glm::vec2> uvs_;
  std::vector<glm::vec3> normals_;
  std::vector<Corner> corners_;
  std::vector<Face> faces_;
};

void append_float(std::string& out, float value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

void append_index(std::string& out, std::uint64_t value) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

}  // namespace

Result<Mesh> parse_obj(std::string_view text, std::string_view name) {
  if (text.size() > kMaxObjFileBytes) {
    return error_at(std::string(name), "OBJ text is " + std::to_string(text.size() >> 20) + " MB, over the " +
                                           std::to_string(kMaxObjFileBytes >> 20) + " MB limit");
  }
  ObjParser parser(name);
  if (text.size() >= 4 * kSampleSlices * kSliceBytes) {
    StatementCounts counts;
    for (std::size_t i = 0; i < kSampleSlices; ++i) {
      count_statements(text.substr(text.size() / kSampleSlices * i, kSliceBytes), counts);
    }
    parser.reserve(counts, static_cast<double>(text.size()) / (kSampleSlices * kSliceBytes));
  }
  if (std::optional<Error> bad = parser.feed(text)) return *bad;
  return parser.finish();
}

Result<Mesh> load_obj(const std::filesystem::path& path) {
  const std::string name = path.string();
  // Opened first: only a regular file has a size worth reading, and a FIFO would block the read.
  Result<InputFile> file = open_input_file(path);
  if (!file) return file.error();
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return error_at(name, "cannot open: " + ec.message());
  if (size > kMaxObjFileBytes) {
    return error_at(name, "file is " + std::to_string(size >> 20) + " MB, over the " +
                              std::to_string(kMaxObjFileBytes >> 20) + " MB limit for OBJ meshes");
  }
  ObjParser parser(name);

  // Streamed through a small buffer rather than read whole: the text is never needed all at once, and on
  // kiosk-class machines first-touching a file-sized buffer costs as much as parsing it.
  std::vector<char> buffer(std::size_t{1} << 20);
  if (size >= 4 * kSampleSlices * kSliceBytes) {
    StatementCounts counts;
    for (std::size_t i = 0; i < kSampleSlices; ++i) {
      if (std::fseek(file->get(), static_cast<long>(size / kSampleSlices * i), SEEK_SET) != 0) break;
      const std::size_t got = std::fread(buffer.data(), 1, kSliceBytes, file->get());
      count_statements(std::string_view(buffer.data(), got), counts);
    }
    parser.reserve(counts, static_cast<double>(size) / (kSampleSlices * kSliceBytes));
    std::clearerr(file->get());
    if (std::fseek(file->get(), 0, SEEK_SET) != 0) return error_at(name, "cannot read: seek failed");
  }

  std::size_t held = 0;  // bytes in buffer not yet parsed: the start of an unfinished line
  std::uintmax_t total = 0;
  for (;;) {
    const std::size_t got = std::fread(buffer.data() + held, 1, buffer.size() - held, file->get());
    if (got == 0 && std::ferror(file->get())) {
      return error_at(name, std::string("read error: ") + std::strerror(errno));
    }
    total += got;
    if (total > kMaxObjFileBytes) {
      return error_at(name, "file grew past the " + std::to_string(kMaxObjFileBytes >> 20) + " MB limit while reading");
    }
    held += got;
    const bool end = got == 0;
    std::size_t complete = held;
    if (!end) {
      while (complete > 0 && buffer[complete - 1] != '\n') --complete;
      if (complete == 0) {
        if (held == buffer.size()) buffer.resize(buffer.size() * 2);  // a line longer than the buffer
        continue;
      }
    }
    if (std::optional<Error> bad = parser.feed(std::string_view(buffer.data(), complete))) return *bad;
    std::memmove(buffer.data(), buffer.data() + complete, held - complete);
    held -= complete;
    if (end) break;
  }
  return parser.finish();
}

Status write_obj(const std::filesystem::path& path, const Mesh& mesh) {
  if (Status valid = validate(mesh, path.string()); !valid.ok()) return valid;
  std::string out;
  out.reserve(mesh.positions.size() * 96 + mesh.triangles.size() * 48 + 128);
  out.append("# urushi mesh: ");
  append_index(out, mesh.positions.size());
  out.append(" vertices, ");
  append_index(out, mesh.triangles.size());
  out.append(" triangles\n");
  for (const glm::vec3& p : mesh.positions) {
    out.append("v ");
    append_float(out, p.x);
    out.push_back(' ');
    append_float(out, p.y);
    out.push_back(' ');
    append_float(out, p.z);
    out.push_back('\n');
  }
  for (const glm::vec2& uv : mesh.uvs) {
    out.append("vt ");
    append_float(out, uv.x);
    out.push_back(' ');
    append_float(out, uv.y);
    out.push_back('\n');
  }
  for (const glm::vec3& n : mesh.normals) {
    out.append("vn ");
    append_float(out, n.x);
    out.push_back(' ');
    append_float(out, n.y);
    out.push_back(' ');
    append_float(out, n.z);
    out.push_back('\n');
  }
  for (const glm::uvec3& t : mesh.triangles) {
    out.push_back('f');
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t i = std::uint64_t{t[k]} + 1;
      out.push_back(' ');
      append_index(out, i);
      out.push_back('/');
      append_index(out, i);
      out.push_back('/');
      append_index(out, i);
    }
    out.push_back('\n');
  }
  return write_file_atomically(path, std::as_bytes(std::span<const char>(out.data(), out.size())));
}

}  // namespace urushi
