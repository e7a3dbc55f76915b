#pragma once
/// Strict text-to-number parsing for input files and options: the whole text must be a number.
#include <optional>
#include <string>

namespace pendular::io {

/// The number the whole of `text` spells (std::stod syntax), or nothing.
[[nodiscard]] inline std::optional<double> parse_double(const std::string& text) {
  std::size_t used = 0;
  double x = 0.0;
  try {
    x = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used == 0 || used != text.size()) return std::nullopt;
  return x;
}

}  // namespace pendular::io
