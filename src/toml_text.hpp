#pragma once
/// TOML values as the case file and `--set` spell them: shared by the case reader, `pendular sph`
/// and the synthetic-data designs.
#include <string>

#include <toml++/toml.h>

namespace pendular {

/// `table.key=value` (the key may itself contain dots: `model.effects.capillary=1`); the value is
/// read as a TOML value, or else as a bare string.
struct Assignment {
  std::string table;
  std::string key;
  toml::table value;  ///< one entry, under `key`
};
/// Throws InputError when there is no `=` or no `.` before it.
Assignment parse_assignment(const std::string& text);

/// The TOML file at `path`, parsed; InputError naming `what` (e.g. "case file"), the path and the
/// reason: not there, a folder, not readable, or a syntax error (with its line).
toml::table read_toml_file(const std::string& path, const std::string& what);

/// A TOML value written back as TOML (strings quoted), for messages and for `--set` round trips.
std::string toml_text(const toml::node& node);

}  // namespace pendular
