#pragma once
/// Write-then-rename: an output file appears whole or not at all. Write to temp(), then
/// commit(); if commit() is never reached (an exception), the temporary file is removed.
#include <filesystem>

namespace pendular::io {

/// Creates an output folder (and its parents); throws InputError naming it if that fails.
void make_output_folder(const std::filesystem::path& folder);

class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path final_path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  [[nodiscard]] const std::filesystem::path& temp() const noexcept { return temp_; }
  /// Renames the temporary file onto the final path.
  void commit();

 private:
  std::filesystem::path final_;
  std::filesystem::path temp_;
  bool committed_ = false;
};

}  // namespace pendular::io
