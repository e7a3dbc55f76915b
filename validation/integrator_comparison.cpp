#include "validation/integrator_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <tuple>

#include <fmt/format.h>
#include <gsl/gsl_fit.h>

#include "pendular/errors.hpp"
#include "src/case_io.hpp"
#include "src/io/csv.hpp"
#include "src/io/gnuplot.hpp"
#include "src/io/metadata.hpp"
#include "src/io/parse.hpp"
#include "src/io/table.hpp"
#include "sweep/solve.hpp"

namespace pendular::validation {
namespace {

struct Header {
  std::map<std::string, std::size_t> at;
  [[nodiscard]] bool has(const std::string& name) const { return at.count(name) != 0; }
};

Header read_header(const std::vector<std::string>& cells, const std::string& path, int line) {
  Header h;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (!h.at.emplace(cells[i], i).second) {
      throw InputError(fmt::format("--data {} line {}: column {} appears twice", path, line, io::excerpt(cells[i])));
    }
  }
  if (!h.has("St") && !h.has("v0")) {
    throw InputError(fmt::format("--data {} line {}: the header needs a column St or v0", path, line));
  }
  if (!h.has("e")) throw InputError(fmt::format("--data {} line {}: the header has no column e", path, line));
  return h;
}

ResultRow read_row(const std::vector<std::string>& cells, const Header& h, const Case& c, const std::string& path,
                   int line) {
  auto cell = [&](const std::string& name) -> std::string {
    const auto it = h.at.find(name);
    return it != h.at.end() && it->second < cells.size() ? cells[it->second] : "";
  };
  auto number = [&](const std::string& name, double lo, double hi, const char* range) {
    const std::string text = cell(name);
    if (text.empty()) throw InputError(fmt::format("--data {} line {}: {} is empty", path, line, name));
    const auto x = io::parse_double(text);
    if (!x || !std::isfinite(*x)) {
      throw InputError(
          fmt::format("--data {} line {}: {} = \"{}\" is not a finite number", path, line, name, io::excerpt(text)));
    }
    if (!(*x >= lo && *x <= hi)) {
      throw InputError(
          fmt::format("--data {} line {}: {} = {} is out of range; allowed: {}", path, line, name, *x, range));
    }
    return *x;
  };
  ResultRow r;
  r.line = line;
  if (h.has("v0")) {
    r.v0 = number("v0", 1e-300, 1e300, "v0 > 0 m/s");
    validate_impact_speed(c, r.v0, fmt::format("--data {} line {}: v0 = {}", path, line, r.v0));
    if (h.has("St")) {  // both, as a `pendular table` file has them: the speed is what was solved
      const double St = number("St", 1e-300, 1e300, "St > 0"), expected = stokes_number(c, r.v0);
      if (std::abs(St - expected) > 1e-9 * expected) {
        throw InputError(fmt::format(
            "--data {} line {}: St = {} is not the Stokes number of v0 = {} m/s on this case ({:.10g}); allowed: "
            "the same impact to 1e-9, or one of the two columns",
            path, line, St, r.v0, expected));
      }
      r.St = St;
    }
  } else {
    r.St = number("St", 1e-300, 1e300, "St > 0");
    r.v0 = impact_speed(c, *r.St);
    validate_impact_speed(c, r.v0,
                          fmt::format("--data {} line {}: St = {} (v0 = {:.4g} m/s)", path, line, *r.St, r.v0));
  }
  // a broken integrator may give e > 1 or e < 0, which is what the comparison is for
  r.e = number("e", -1.0, 2.0, "-1 <= e <= 2");
  if (h.has("dt") && !cell("dt").empty()) r.dt = number("dt", 1e-300, 1.0, "0 < dt <= 1 s");
  r.label = cell("label");
  return r;
}

/// The rows of one impact (and label) with two time steps or more, finest first.
std::map<std::tuple<std::string, double>, std::vector<const ResultRow*>> groups_of(const std::vector<ResultRow>& rows) {
  std::map<std::tuple<std::string, double>, std::vector<const ResultRow*>> groups;
  for (const ResultRow& r : rows) {
    if (r.dt) groups[{r.label, r.St ? *r.St : r.v0}].push_back(&r);
  }
  for (auto& [key, g] : groups) {
    std::sort(g.begin(), g.end(), [](const ResultRow* a, const ResultRow* b) { return *a->dt < *b->dt; });
  }
  return groups;
}

std::string group_title(const OrderFit& f) {
  std::string t = f.St ? fmt::format("St = {:g}", *f.St) : fmt::format("v0 = {:g} m/s", f.v0);
  if (!f.label.empty()) t = f.label + ", " + t;
  return t;
}

}  // namespace

std::vector<ResultRow> read_results(const std::string& path, const Case& c) {
  if (std::filesystem::is_directory(path)) throw InputError(fmt::format("--data {}: is a directory, not a file", path));
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("--data {}: cannot read the file", path));
  io::CsvReader reader(in, "--data " + path);
  std::optional<Header> header;
  std::vector<ResultRow> rows;
  while (const auto record = reader.next()) {
    if (!header) {
      header = read_header(record->fields, path, record->line);
    } else {
      if (record->fields.size() > header->at.size()) {
        throw InputError(fmt::format("--data {} line {}: {} values for {} columns", path, record->line,
                                     record->fields.size(), header->at.size()));
      }
      rows.push_back(read_row(record->fields, *header, c, path, record->line));
    }
  }
  if (!header) throw InputError(fmt::format("--data {}: no header line", path));
  if (rows.empty()) throw InputError(fmt::format("--data {}: no data rows", path));
  return rows;
}

Comparison compare_with_reference(const Case& c, std::vector<ResultRow> rows) {
  std::map<double, Outcome> reference;  // one solve per distinct impact speed
  Comparison out;
  for (ResultRow& r : rows) {
    auto it = reference.find(r.v0);
    if (it == reference.end()) it = reference.emplace(r.v0, solve(c, r.v0, SolverKind::reference)).first;
    r.e_reference = it->second.e;
    r.outcome = outcome_label(it->second);
    r.error = r.e - r.e_reference;
    if (std::abs(r.error) > out.max_abs_error || out.max_line == 0) {
      out.max_abs_error = std::abs(r.error);
      out.max_line = r.line;
    }
  }
  out.rows = std::move(rows);
  for (const auto& [key, group] : groups_of(out.rows)) {
    OrderFit f;
    f.label = std::get<0>(key);
    f.St = group.front()->St;
    f.v0 = group.front()->v0;
    std::vector<double> x, y;
    for (const ResultRow* r : group) {
      f.dts.push_back(*r->dt);
      f.errors.push_back(r->error);
      if (std::abs(r->error) >= kResolvableError) {
        x.push_back(std::log(*r->dt));
        y.push_back(std::log(std::abs(r->error)));
      }
    }
    if (std::adjacent_find(f.dts.begin(), f.dts.end()) != f.dts.end()) {
      throw InputError(
          fmt::format("--data: {} has two rows with the same dt; give each time step once", group_title(f)));
    }
    f.points_fitted = static_cast<int>(x.size());
    if (f.dts.size() < 2) continue;
    if (x.size() < 2) {  // listed and plotted, not fitted
      f.order = f.order_se = f.constant = std::nan("");
      out.orders.push_back(std::move(f));
      continue;
    }
    double c0 = 0, c1 = 0, cov00 = 0, cov01 = 0, cov11 = 0, sumsq = 0;
    gsl_fit_linear(x.data(), 1, y.data(), 1, x.size(), &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
    f.order = c1;
    f.constant = std::exp(c0);
    f.order_se = x.size() > 2 ? std::sqrt(cov11) : std::nan("");
    out.orders.push_back(std::move(f));
  }
  return out;
}

nlohmann::json comparison_json(const Case& c, const Comparison& r, const std::string& data_path) {
  nlohmann::json rows = nlohmann::json::array();
  for (const ResultRow& row : r.rows) {
    nlohmann::json j{{"line", row.line},
                     {"St", row.St ? *row.St : stokes_number(c, row.v0)},
                     {"v0", row.v0},
                     {"e", row.e},
                     {"e_reference", row.e_reference},
                     {"error", row.error},
                     {"outcome_reference", row.outcome}};
    if (row.dt) j["dt"] = *row.dt;
    if (!row.label.empty()) j["label"] = row.label;
    rows.push_back(j);
  }
  nlohmann::json orders = nlohmann::json::array();
  for (const OrderFit& f : r.orders) {
    auto number = [](double x) { return std::isnan(x) ? nlohmann::json() : nlohmann::json(x); };
    nlohmann::json j{{"St", f.St ? *f.St : stokes_number(c, f.v0)},
                     {"v0", f.v0},
                     {"order", number(f.order)},
                     {"order_se", number(f.order_se)},
                     {"constant", number(f.constant)},
                     {"points_fitted", f.points_fitted},
                     {"dt", f.dts},
                     {"error", f.errors}};
    if (!f.label.empty()) j["label"] = f.label;
    orders.push_back(j);
  }
  return {{"data", data_path},
          {"rows", rows},
          {"max_abs_error", r.max_abs_error},
          {"max_abs_error_line", r.max_line},
          {"orders", orders},
          {"order_fit",
           fmt::format("|e - e_reference| = C dt^order, least squares in log-log on the rows with |error| >= {:g} "
                       "(ten times the reference's accuracy); order_se from the scatter (null with two points); "
                       "order null where fewer than two errors are that large",
                       kResolvableError)},
          {"reference", {{"solver", "reference"}, {"rtol", c.solver.rtol}}},
          {"case", to_json(c)},
          {"build", io::build_metadata()}};
}

void write_comparison_plot(const std::filesystem::path& folder, const Comparison& r, const nlohmann::json& metadata) {
  io::Table t;
  auto numbers = [&](std::string name, std::string unit, std::string description, auto get) {
    std::vector<double> v;
    for (const ResultRow& row : r.rows) v.push_back(get(row));
    t.columns.push_back({std::move(name), std::move(unit), std::move(description), v});
  };
  numbers("line", "-", "line in the results file", [](const ResultRow& x) { return x.line; });
  numbers("v0", "m/s", "impact speed", [](const ResultRow& x) { return x.v0; });
  numbers("dt", "s", "the integrator's time step (NaN: not given)",
          [](const ResultRow& x) { return x.dt ? *x.dt : std::nan(""); });
  numbers("e", "-", "the integrator's e", [](const ResultRow& x) { return x.e; });
  numbers("e_reference", "-", "the reference solver's e on the case", [](const ResultRow& x) { return x.e_reference; });
  numbers("error", "-", "e - e_reference", [](const ResultRow& x) { return x.error; });
  std::vector<std::string> labels;
  for (const ResultRow& row : r.rows) labels.push_back(row.label);
  t.columns.push_back({"label", "-", "the row's label", labels});
  t.metadata = metadata;
  t.metadata.erase("rows");
  io::write_table((folder / "compare.csv").string(), t);
  if (r.orders.empty()) return;
  {
    std::ofstream dat(folder / "compare_error.dat");
    for (const OrderFit& f : r.orders) {
      dat << "# " << io::one_line(group_title(f)) << "\n";
      for (std::size_t i = 0; i < f.dts.size(); ++i)
        dat << fmt::format("{:.17g} {:.17g}\n", f.dts[i], std::abs(f.errors[i]));
      dat << "\n\n";
    }
    std::ofstream gp(folder / "compare_error.gp");
    gp << "set terminal pngcairo size 900,640 enhanced font 'Sans,11'\nset output 'compare_error.png'\n"
       << "set logscale xy\nset format x '10^{%T}'\nset format y '10^{%T}'\nset grid\nset key left top\n"
       << "set xlabel 'time step dt [s]'\nset ylabel '|e - e_{reference}|'\n"
       << "set title " << io::gnuplot_quoted("the integrator against the reference solver") << "\n";
    gp << fmt::format("set arrow from graph 0, first {0:g} to graph 1, first {0:g} nohead dt 3 lc rgb 'gray'\n",
                      kResolvableError);
    gp << "plot ";
    for (std::size_t k = 0; k < r.orders.size(); ++k) {
      const OrderFit& f = r.orders[k];
      const std::string title = group_title(f) +
                                (std::isnan(f.order) ? std::string(": below what the reference resolves, not fitted")
                                                     : fmt::format(": order {:.3f}", f.order)) +
                                (std::isnan(f.order_se) ? std::string() : fmt::format(" ± {:.2g}", f.order_se));
      gp << (k ? ", \\\n     " : "")
         << fmt::format("'compare_error.dat' index {} with linespoints lc {} pt 7 title ", k, k + 1)
         << io::gnuplot_quoted(title);
      if (!std::isnan(f.order)) {
        gp << fmt::format(", {:.17g}*x**{:.17g} with lines dt 2 lc {} notitle", f.constant, f.order, k + 1);
      }
    }
    gp << "\n";
  }
  io::run_gnuplot(folder, "compare_error.gp");
}

}  // namespace pendular::validation
