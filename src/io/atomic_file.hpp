#pragma once
/// Outputs that appear whole or not at all, and whose paths are checked before the work that
/// fills them (a run must not compute for an hour and then find it cannot write).
///
/// A file: check_output_file() at the start of a command, then AtomicFile when the result is
/// ready (write to temp(), then commit(); without commit() the temporary file is removed). A
/// folder: an OutputFolder at the start, keep() at the end; a folder it had to make is removed,
/// with what was written into it, when the command fails before keep().
#include <filesystem>
#include <string>

namespace pendular::io {

/// Creates an output folder (and its parents); throws InputError naming it if that fails.
void make_output_folder(const std::filesystem::path& folder);

/// Refuses, as InputError naming `option`, the path and the reason, an output file that could
/// not be written: its folder missing, the path a folder, or no file creatable there (a
/// temporary file is created and removed to find out).
void check_output_file(const std::filesystem::path& path, const std::string& option);

class AtomicFile {
 public:
  /// Creates the temporary file beside `final_path` now; InputError (as check_output_file) if it
  /// cannot.
  explicit AtomicFile(std::filesystem::path final_path, const std::string& option = "output");
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  [[nodiscard]] const std::filesystem::path& temp() const noexcept { return temp_; }
  [[nodiscard]] const std::filesystem::path& final_path() const noexcept { return final_; }
  /// Renames the temporary file onto the final path.
  void commit();

 private:
  std::filesystem::path final_;
  std::filesystem::path temp_;
  bool committed_ = false;
};

/// An output folder, found or made (with its parents) when constructed and checked writable;
/// InputError naming `option`, the path and the reason otherwise (a file of that name, no
/// permission). Unless keep() was called, the destructor removes the folders it made.
class OutputFolder {
 public:
  OutputFolder(std::filesystem::path folder, const std::string& option);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  [[nodiscard]] const std::filesystem::path& path() const noexcept { return folder_; }
  /// The work is done: the folder stays.
  void keep() noexcept { kept_ = true; }

 private:
  std::filesystem::path folder_;
  std::filesystem::path made_;  ///< the outermost folder this made (empty: it existed)
  bool kept_ = false;
};

}  // namespace pendular::io
