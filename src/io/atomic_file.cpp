#include "src/io/atomic_file.hpp"

#include <random>
#include <system_error>

#include <fmt/format.h>

#include "src/errors.hpp"

namespace pendular::io {

void make_output_folder(const std::filesystem::path& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec || !std::filesystem::is_directory(folder)) {
    throw InputError(fmt::format("output folder {} cannot be made: {}", folder.string(),
                                 ec ? ec.message() : "a file of that name exists"));
  }
}

AtomicFile::AtomicFile(std::filesystem::path final_path) : final_(std::move(final_path)) {
  const auto dir = final_.has_parent_path() ? final_.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(dir)) {
    throw InputError(fmt::format("output {}: the folder {} does not exist", final_.string(), dir.string()));
  }
  std::random_device rd;
  temp_ = dir / fmt::format(".{}.{:08x}.tmp", final_.filename().string(), rd());
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
  }
}

void AtomicFile::commit() {
  std::filesystem::rename(temp_, final_);
  committed_ = true;
}

}  // namespace pendular::io
