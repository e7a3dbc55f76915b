#include "src/toml_text.hpp"

#include <filesystem>
#include <sstream>
#include <system_error>

#include <fmt/format.h>

#include "pendular/errors.hpp"

namespace pendular {

toml::table read_toml_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(fmt::format("{} {}: is a folder, not a file", what, path));
  if (!std::filesystem::exists(path, ec)) throw InputError(fmt::format("{} {}: no such file", what, path));
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& err) {
    if (err.source().begin.line == 0) throw InputError(fmt::format("{} {}: {}", what, path, err.description()));
    throw InputError(fmt::format("{} {}: {} (line {})", what, path, err.description(), err.source().begin.line));
  }
}

Assignment parse_assignment(const std::string& text) {
  const auto eq = text.find('=');
  const auto dot = text.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq) {
    throw InputError(fmt::format("--set {} is malformed; expected table.key=value", text));
  }
  Assignment a{text.substr(0, dot), text.substr(dot + 1, eq - dot - 1), {}};
  const std::string value = text.substr(eq + 1);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    parsed = toml::table{{"v", value}};
  }
  a.value.insert_or_assign(a.key, *parsed.get("v"));
  return a;
}

std::string toml_text(const toml::node& node) {
  std::ostringstream out;
  node.visit([&](const auto& v) { out << v; });
  return out.str();
}

}  // namespace pendular
