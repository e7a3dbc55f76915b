#pragma once
/// The report of the discrepancy workflow (validation/discrepancy.hpp): the result as JSON (the
/// keys `pendular discrepancy --json` prints) and, in a folder, report.json, report.md and the
/// e(St) and residual plots with their data (points.csv, curves.csv, e_st.gp).
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "validation/discrepancy.hpp"

namespace pendular::validation {

/// The result with its settings and provenance (the data file's name and SHA-256, the build).
nlohmann::json discrepancy_json(const DataSet& data, const DiscrepancyResult& r, const DiscrepancySettings& s,
                                const std::string& data_path);

/// Writes the report into `folder` (created if needed), each file whole or not at all; `j` is
/// discrepancy_json of the same result.
void write_discrepancy_report(const std::filesystem::path& folder, const DataSet& data, const DiscrepancyResult& r,
                              const DiscrepancySettings& s, const nlohmann::json& j);

}  // namespace pendular::validation
