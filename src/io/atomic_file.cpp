#include "src/io/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <random>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

#include <fmt/format.h>

#include "pendular/errors.hpp"

namespace pendular::io {
namespace {

/// A new, empty file at `path` (O_EXCL: never an existing one); the reason it could not be made,
/// or "" when it was.
std::string create_new_file(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
  if (fd < 0) return std::strerror(errno);
  ::close(fd);
  return "";
}

std::filesystem::path temporary_beside(const std::filesystem::path& final_path) {
  const auto dir = final_path.has_parent_path() ? final_path.parent_path() : std::filesystem::path(".");
  std::random_device rd;
  return dir / fmt::format(".{}.{:08x}.tmp", final_path.filename().string(), rd());
}

/// The temporary file of `final_path`, created; InputError naming the option, path and reason.
std::filesystem::path create_temporary(const std::filesystem::path& final_path, const std::string& option) {
  const auto dir = final_path.has_parent_path() ? final_path.parent_path() : std::filesystem::path(".");
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw InputError(fmt::format("{} {}: the folder {} does not exist", option, final_path.string(), dir.string()));
  }
  if (final_path.filename().empty() || std::filesystem::is_directory(final_path, ec)) {
    throw InputError(fmt::format("{} {}: is a folder; give a file name", option, final_path.string()));
  }
  const std::filesystem::path temp = temporary_beside(final_path);
  if (const std::string why = create_new_file(temp); !why.empty()) {
    throw InputError(
        fmt::format("{} {}: cannot create a file in {}: {}", option, final_path.string(), dir.string(), why));
  }
  return temp;
}

}  // namespace

void make_output_folder(const std::filesystem::path& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec || !std::filesystem::is_directory(folder)) {
    throw InputError(fmt::format("output folder {} cannot be made: {}", folder.string(),
                                 ec ? ec.message() : "a file of that name exists"));
  }
}

void check_output_file(const std::filesystem::path& path, const std::string& option) {
  const std::filesystem::path temp = create_temporary(path, option);
  std::error_code ec;
  std::filesystem::remove(temp, ec);
}

AtomicFile::AtomicFile(std::filesystem::path final_path, const std::string& option)
    : final_(std::move(final_path)), temp_(create_temporary(final_, option)) {}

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

OutputFolder::OutputFolder(std::filesystem::path folder, const std::string& option) : folder_(std::move(folder)) {
  std::error_code ec;
  if (std::filesystem::exists(folder_, ec) && !std::filesystem::is_directory(folder_, ec)) {
    throw InputError(fmt::format("{} {}: a file of that name exists; give a folder", option, folder_.string()));
  }
  // the outermost missing folder on the way: what to remove if the command fails
  for (std::filesystem::path p = std::filesystem::absolute(folder_, ec); !p.empty() && !std::filesystem::exists(p, ec);
       p = p.parent_path()) {
    made_ = p;
    if (p == p.parent_path()) break;
  }
  std::filesystem::create_directories(folder_, ec);
  if (ec || !std::filesystem::is_directory(folder_)) {
    made_.clear();
    throw InputError(fmt::format("{} {}: the folder cannot be made: {}", option, folder_.string(),
                                 ec ? ec.message() : "a file is in the way"));
  }
  const std::filesystem::path probe = folder_ / fmt::format(".pendular-write-check.{}", ::getpid());
  if (const std::string why = create_new_file(probe); !why.empty()) {
    std::error_code ignored;
    if (!made_.empty()) std::filesystem::remove_all(made_, ignored);
    made_.clear();
    throw InputError(fmt::format("{} {}: cannot write in the folder: {}", option, folder_.string(), why));
  }
  std::filesystem::remove(probe, ec);
}

OutputFolder::~OutputFolder() {
  if (kept_ || made_.empty()) return;
  std::error_code ec;
  std::filesystem::remove_all(made_, ec);
}

}  // namespace pendular::io
