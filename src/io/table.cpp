#include "src/io/table.hpp"

#include <fstream>
#include <sstream>
#include <vector>

#include <fmt/format.h>
#include <hdf5.h>

#include "pendular/errors.hpp"
#include "src/io/atomic_file.hpp"
#include "src/io/csv.hpp"

namespace pendular::io {
namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string scalar_text(const nlohmann::json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

// ---------------------------------------------------------------- CSV

void write_csv(const std::filesystem::path& path, const Table& t) {
  std::ofstream out(path);
  if (!out) throw InputError(fmt::format("cannot write {}", path.string()));
  for (const auto& [key, value] : t.metadata.items()) {
    if (!value.is_object() && !value.is_array())
      out << "# " << one_line(key) << ": " << one_line(scalar_text(value)) << '\n';
  }
  out << "# metadata: " << t.metadata.dump() << '\n';
  for (const Column& c : t.columns) out << "# column " << c.name << " [" << c.unit << "]: " << c.description << '\n';
  std::vector<std::string> names;
  for (const Column& c : t.columns) names.push_back(c.name);
  out << csv_line(names) << '\n';
  for (std::size_t r = 0; r < t.rows(); ++r) {
    for (std::size_t i = 0; i < t.columns.size(); ++i) {
      if (i) out << ',';
      std::visit(
          [&](const auto& values) {
            using V = std::decay_t<decltype(values)>;
            if constexpr (std::is_same_v<V, std::vector<double>>)
              out << fmt::format("{:.17g}", values[r]);
            else
              out << csv_field(values[r]);
          },
          t.columns[i].values);
    }
    out << '\n';
  }
  out.close();
  if (!out) throw NumericalError(fmt::format("writing {} failed", path.string()));
}

Table read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("cannot read {}", path));
  Table t;
  CsvReader reader(in, path, [&](const std::string& line, int number) {
    if (line.rfind("# metadata: ", 0) != 0) return;
    try {
      t.metadata = nlohmann::json::parse(line.substr(12));
    } catch (const nlohmann::json::exception& e) {
      throw InputError(fmt::format("{} line {}: the metadata is not JSON ({})", path, number, e.what()));
    }
  });
  bool header = false;
  while (const auto record = reader.next()) {
    const std::vector<std::string>& cells = record->fields;
    if (!header) {
      for (const auto& name : cells) t.columns.push_back({name, "", "", std::vector<double>{}});
      header = true;
      continue;
    }
    for (std::size_t i = 0; i < cells.size() && i < t.columns.size(); ++i) {
      auto* numbers = std::get_if<std::vector<double>>(&t.columns[i].values);
      char* end = nullptr;
      const double x = std::strtod(cells[i].c_str(), &end);
      if (numbers && end && *end == '\0' && !cells[i].empty()) {
        numbers->push_back(x);
      } else {
        if (numbers) {  // first non-numeric cell: the column holds text
          std::vector<std::string> text;
          for (double v : *numbers) text.push_back(fmt::format("{:.17g}", v));
          t.columns[i].values = text;
        }
        std::get<std::vector<std::string>>(t.columns[i].values).push_back(cells[i]);
      }
    }
  }
  return t;
}

// ---------------------------------------------------------------- HDF5

/// Owner of one HDF5 identifier, closed with the matching H5*close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle(hid_t id, Closer closer, const char* what) : id_(id), closer_(closer) {
    if (id_ < 0) throw NumericalError(fmt::format("HDF5: {} failed", what));
  }
  ~Handle() {
    if (id_ >= 0) closer_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  operator hid_t() const noexcept { return id_; }

 private:
  hid_t id_;
  Closer closer_;
};

void check_h5(herr_t status, const char* what) {
  if (status < 0) throw NumericalError(fmt::format("HDF5: {} failed", what));
}

void write_string_attribute(hid_t object, const std::string& name, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "H5Tcopy");
  check_h5(H5Tset_size(type, value.size() + 1), "H5Tset_size");
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "H5Screate");
  Handle attr(H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, "H5Acreate2");
  check_h5(H5Awrite(attr, type, value.c_str()), "H5Awrite");
}

std::string read_string_attribute(hid_t object, const std::string& name) {
  Handle attr(H5Aopen(object, name.c_str(), H5P_DEFAULT), H5Aclose, "H5Aopen");
  Handle type(H5Aget_type(attr), H5Tclose, "H5Aget_type");
  std::string value(H5Tget_size(type), '\0');
  check_h5(H5Aread(attr, type, value.data()), "H5Aread");
  value.resize(value.find('\0') == std::string::npos ? value.size() : value.find('\0'));
  return value;
}

void write_hdf5(const std::filesystem::path& path, const Table& t) {
  // the 1.8 file format or later: an attribute may pass 64 KiB (a study's metadata with the matched
  // references of many runs does), kept in the object's dense attribute storage
  // (whose root group's header would then hold its times, unless told not to: the same table is
  // the same bytes)
  Handle access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "H5Pcreate");
  check_h5(H5Pset_libver_bounds(access, H5F_LIBVER_V18, H5F_LIBVER_LATEST), "H5Pset_libver_bounds");
  Handle creation(H5Pcreate(H5P_FILE_CREATE), H5Pclose, "H5Pcreate");
  check_h5(H5Pset_obj_track_times(creation, false), "H5Pset_obj_track_times");
  Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, creation, access), H5Fclose, "H5Fcreate");
  write_string_attribute(file, "metadata", t.metadata.dump());
  for (const auto& [key, value] : t.metadata.items()) {
    if (!value.is_object() && !value.is_array()) write_string_attribute(file, key, scalar_text(value));
  }
  const hsize_t n = t.rows();
  Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose, "H5Screate_simple");
  // no modification times in the datasets' headers: the same table is the same bytes
  Handle created(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "H5Pcreate");
  check_h5(H5Pset_obj_track_times(created, false), "H5Pset_obj_track_times");
  for (const Column& c : t.columns) {
    if (const auto* numbers = std::get_if<std::vector<double>>(&c.values)) {
      Handle set(H5Dcreate2(file, c.name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, created, H5P_DEFAULT), H5Dclose,
                 "H5Dcreate2");
      check_h5(H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, numbers->data()), "H5Dwrite");
      write_string_attribute(set, "unit", c.unit);
      write_string_attribute(set, "description", c.description);
    } else {
      const auto& text = std::get<std::vector<std::string>>(c.values);
      std::size_t width = 1;
      for (const auto& s : text) width = std::max(width, s.size() + 1);
      std::string buffer(width * text.size(), '\0');
      for (std::size_t i = 0; i < text.size(); ++i) buffer.replace(i * width, text[i].size(), text[i]);
      Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "H5Tcopy");
      check_h5(H5Tset_size(type, width), "H5Tset_size");
      Handle set(H5Dcreate2(file, c.name.c_str(), type, space, H5P_DEFAULT, created, H5P_DEFAULT), H5Dclose,
                 "H5Dcreate2");
      check_h5(H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data()), "H5Dwrite");
      write_string_attribute(set, "unit", c.unit);
      write_string_attribute(set, "description", c.description);
    }
  }
  std::string order;
  for (const Column& c : t.columns) order += (order.empty() ? "" : ",") + c.name;
  write_string_attribute(file, "columns", order);
}

Table read_hdf5(const std::string& path) {
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "H5Fopen");
  Table t;
  t.metadata = nlohmann::json::parse(read_string_attribute(file, "metadata"));
  std::stringstream order(read_string_attribute(file, "columns"));
  for (std::string name; std::getline(order, name, ',');) {
    Handle set(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose, "H5Dopen2");
    Handle type(H5Dget_type(set), H5Tclose, "H5Dget_type");
    Handle space(H5Dget_space(set), H5Sclose, "H5Dget_space");
    const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space));
    Column c{name, read_string_attribute(set, "unit"), read_string_attribute(set, "description"), {}};
    if (H5Tget_class(type) == H5T_FLOAT) {
      std::vector<double> values(n);
      check_h5(H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), "H5Dread");
      c.values = values;
    } else {
      const std::size_t width = H5Tget_size(type);
      std::string buffer(width * n, '\0');
      check_h5(H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data()), "H5Dread");
      std::vector<std::string> text;
      for (std::size_t i = 0; i < n; ++i) text.emplace_back(buffer.c_str() + i * width);
      c.values = text;
    }
    t.columns.push_back(std::move(c));
  }
  return t;
}

}  // namespace

std::size_t Table::rows() const {
  if (columns.empty()) return 0;
  return std::visit([](const auto& v) { return v.size(); }, columns.front().values);
}

TableFormat table_format(const std::string& path) {
  if (ends_with(path, ".csv")) return TableFormat::csv;
  if (ends_with(path, ".h5") || ends_with(path, ".hdf5")) return TableFormat::hdf5;
  throw InputError(fmt::format("--out = \"{}\" has no known extension; allowed: .csv, .h5, .hdf5", path));
}

void write_table(AtomicFile& file, const Table& table) {
  if (table_format(file.final_path().string()) == TableFormat::csv)
    write_csv(file.temp(), table);
  else
    write_hdf5(file.temp(), table);
}

void write_table(const std::string& path, const Table& table) {
  table_format(path);  // an unknown extension is refused before any file is made
  AtomicFile file(path);
  write_table(file, table);
  file.commit();
}

Table read_table(const std::string& path) {
  return table_format(path) == TableFormat::csv ? read_csv(path) : read_hdf5(path);
}

}  // namespace pendular::io
