#pragma once
/// Where the program finds the data it ships (the seed's stated measurements): beside an
/// installed program (<prefix>/share/pendular/data, `cmake --install`), else the source tree it
/// was built from.
#include <string>

namespace pendular::cli {

/// The path of a shipped data file by name (e.g. "seed_measurements.csv").
std::string data_file(const std::string& name);

}  // namespace pendular::cli
