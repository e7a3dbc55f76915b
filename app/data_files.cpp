#include "app/data_files.hpp"

#include <filesystem>
#include <system_error>

namespace pendular::cli {

std::string data_file(const std::string& name) {
  std::error_code ec;
  const std::filesystem::path program = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path installed = program.parent_path() / ".." / "share" / "pendular" / "data" / name;
    if (std::filesystem::is_regular_file(installed, ec)) return installed.lexically_normal().string();
  }
  return std::string(PENDULAR_DATA_DIR) + "/" + name;
}

}  // namespace pendular::cli
