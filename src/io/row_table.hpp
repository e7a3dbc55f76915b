#pragma once
/// Tables kept as rows: a result is a vector of one struct per row, and a column schema says
/// which member fills which column, with its name, unit and description. The rows stay the one
/// record of a result (no parallel vectors to keep in step); io::Table, column-wise as the CSV
/// and HDF5 writers need it, is made from them when the table is written.
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "src/io/table.hpp"

namespace pendular::io {

/// One column of a row table: the member of Row it holds.
template <class Row>
struct RowColumn {
  std::string name;
  std::string unit;  ///< "-" for dimensionless
  std::string description;
  std::variant<double Row::*, std::string Row::*> member;
};

template <class Row>
using RowSchema = std::vector<RowColumn<Row>>;

/// The rows as an io::Table, columns in the schema's order.
template <class Row>
Table row_table(const std::vector<Row>& rows, const RowSchema<Row>& schema, nlohmann::json metadata = {}) {
  Table table;
  table.metadata = std::move(metadata);
  for (const RowColumn<Row>& column : schema) {
    Column out{column.name, column.unit, column.description, std::vector<double>{}};
    std::visit(
        [&](auto member) {
          using Value = std::remove_reference_t<decltype(std::declval<const Row&>().*member)>;
          std::vector<std::remove_cv_t<Value>> values;
          values.reserve(rows.size());
          for (const Row& row : rows) values.push_back(row.*member);
          out.values = std::move(values);
        },
        column.member);
    table.columns.push_back(std::move(out));
  }
  return table;
}

/// One row as a JSON object keyed by the schema's column names (NaN survives a binary encoding
/// such as CBOR, not JSON text).
template <class Row>
nlohmann::json row_json(const Row& row, const RowSchema<Row>& schema) {
  nlohmann::json j = nlohmann::json::object();
  for (const RowColumn<Row>& column : schema) {
    std::visit([&](auto member) { j[column.name] = row.*member; }, column.member);
  }
  return j;
}

/// The row row_json wrote.
template <class Row>
Row row_from_json(const nlohmann::json& j, const RowSchema<Row>& schema) {
  Row row{};
  for (const RowColumn<Row>& column : schema) {
    std::visit([&](auto member) { j.at(column.name).get_to(row.*member); }, column.member);
  }
  return row;
}

}  // namespace pendular::io
