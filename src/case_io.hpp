#pragma once
/// Reading a case: a preset or the built-in default, overlaid by a TOML case file (docs/case-file.md)
/// and then by `--set table.key=value` overrides; and writing a case out as JSON for metadata.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "src/case.hpp"

namespace pendular {

struct CaseSource {
  std::optional<std::string> file;    ///< --case FILE
  std::optional<std::string> preset;  ///< --preset NAME
  std::vector<std::string> sets;      ///< --set key=value, applied in order
};

/// Builds and validates the case. A case file must give every key of [sphere] and [liquid];
/// [target] overrides single keys of the wetted sphere; [model] and [solver] keys are optional.
/// Unknown tables or keys, wrong types and out-of-range values throw InputError.
Case load_case(const CaseSource& source);

/// The case as JSON, with the same table and key names as the case file.
nlohmann::json to_json(const Case& c);

}  // namespace pendular
