#pragma once
/// How an output was made: program and library versions, and the time it was written.
#include <nlohmann/json.hpp>

namespace pendular::io {

/// {"program": "pendular", "version", "git_revision", "compiler", "sundials", "gsl", "hdf5",
///  "written_utc"}.
nlohmann::json build_metadata();

}  // namespace pendular::io
