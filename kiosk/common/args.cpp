#include "kiosk/common/args.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "core/base/quote.h"

namespace urushi::cli {
namespace {

bool parse_float(const std::string& s, float& out) {
  const char* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc() && ptr == end && std::isfinite(out);
}

}  // namespace

int fail(const Error& error) {
  std::fprintf(stderr, "%s\n", printable_message(error.message).c_str());
  return 1;
}

bool asks_for_help(const std::vector<std::string>& argv) {
  return std::find(argv.begin(), argv.end(), "--help") != argv.end();
}

Result<Args> Args::parse(const std::string& command, const std::vector<std::string>& argv,
                         const std::set<std::string>& options, const std::set<std::string>& flags) {
  Args args;
  args.command_ = command;
  for (std::size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a.rfind("--", 0) != 0) return Error{command + ": unexpected argument '" + a + "'"};
    std::string name = a.substr(2);
    if (flags.count(name)) {
      if (!args.flags_.insert(name).second) return Error{command + ": --" + name + " given twice"};
    } else if (options.count(name)) {
      if (i + 1 >= argv.size()) return Error{command + ": --" + name + " needs a value"};
      if (!args.values_.emplace(name, argv[++i]).second) return Error{command + ": --" + name + " given twice"};
    } else {
      return Error{command + ": unknown option '" + a + "' (see --help)"};
    }
  }
  return args;
}

Error Args::error(const std::string& name, const std::string& problem) const {
  return Error{command_ + ": --" + name + " " + problem};
}

std::optional<std::string> Args::text(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

Result<int> Args::integer(const std::string& name, int fallback, int min, int max) const {
  auto value = text(name);
  if (!value) return fallback;
  int out = 0;
  const char* end = value->data() + value->size();
  auto [ptr, ec] = std::from_chars(value->data(), end, out);
  if (ec != std::errc() || ptr != end || out < min || out > max)
    return error(name, "expects a whole number from " + std::to_string(min) + " to " + std::to_string(max) + ", got '" +
                           *value + "'");
  return out;
}

Result<float> Args::number(const std::string& name, float fallback, float min, float max) const {
  auto value = text(name);
  if (!value) return fallback;
  float out = 0;
  if (!parse_float(*value, out) || out < min || out > max)
    return error(
        name, "expects a number from " + std::to_string(min) + " to " + std::to_string(max) + ", got '" + *value + "'");
  return out;
}

Result<glm::vec3> Args::vec3(const std::string& name, glm::vec3 fallback) const {
  auto value = text(name);
  if (!value) return fallback;
  glm::vec3 out;
  std::size_t start = 0;
  for (int i = 0; i < 3; ++i) {
    std::size_t comma = value->find(',', start);
    bool last = i == 2;
    if (last != (comma == std::string::npos) || !parse_float(value->substr(start, comma - start), out[i]))
      return error(name, "expects X,Y,Z, got '" + *value + "'");
    start = comma + 1;
  }
  return out;
}

Result<glm::ivec2> Args::size(const std::string& name, glm::ivec2 fallback, int max) const {
  auto value = text(name);
  if (!value) return fallback;
  std::size_t x = value->find('x');
  glm::ivec2 out;
  auto whole = [](const std::string& s, int& v) {
    auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return ec == std::errc() && ptr == s.data() + s.size() && !s.empty();
  };
  if (x == std::string::npos || !whole(value->substr(0, x), out.x) || !whole(value->substr(x + 1), out.y) ||
      out.x < 1 || out.y < 1 || out.x > max || out.y > max)
    return error(name, "expects WxH with sides from 1 to " + std::to_string(max) + ", got '" + *value + "'");
  return out;
}

}  // namespace urushi::cli
