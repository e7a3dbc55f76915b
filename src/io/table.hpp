#pragma once
/// A table of results with the metadata that says how it was made, written as CSV (header
/// comments, 17 significant digits so values round-trip) or HDF5 (one dataset per column, with
/// unit and description attributes; metadata as attributes of the root group), by extension.
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

namespace pendular::io {

struct Column {
  std::string name;
  std::string unit;  ///< "-" for dimensionless
  std::string description;
  std::variant<std::vector<double>, std::vector<std::string>> values;
};

struct Table {
  std::vector<Column> columns;
  nlohmann::json metadata;  ///< written whole as JSON, and its top-level scalars one by one
  [[nodiscard]] std::size_t rows() const;
};

enum class TableFormat { csv, hdf5 };
/// ".csv" or ".h5"/".hdf5"; throws InputError naming the path otherwise.
TableFormat table_format(const std::string& path);

/// Writes the whole table or nothing (temporary file, then rename).
void write_table(const std::string& path, const Table& table);

class AtomicFile;
/// Writes the table into `file`'s temporary file, in the format of its final path, and leaves
/// the commit to the caller: files that must appear together are committed together.
void write_table(AtomicFile& file, const Table& table);

/// Reads a table written by write_table (for tests and round trips).
Table read_table(const std::string& path);

}  // namespace pendular::io
