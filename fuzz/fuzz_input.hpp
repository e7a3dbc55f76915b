#pragma once
/// What the fuzz targets share: the readers take paths, so each input is written to a file of its
/// own (one per process) and read back; bad input must end in InputError and nothing else.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include <unistd.h>

namespace pendular::fuzz {

/// The bytes as a file named `name` (with the process id) in the temporary folder.
inline std::string as_file(const std::uint8_t* data, std::size_t size, const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "-" + name);
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                 static_cast<std::streamsize>(size));
  return path.string();
}

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace pendular::fuzz
