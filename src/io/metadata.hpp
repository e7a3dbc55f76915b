#pragma once
/// How an output was made: the program's and the libraries' versions. No time of writing (the
/// file system keeps it): the same command on the same build writes the same bytes, so that
/// outputs can be compared with cmp, across machines and MPI ranks too.
#include <nlohmann/json.hpp>

namespace pendular::io {

/// {"program": "pendular", "version", "git_revision", "compiler", "sundials", "gsl", "hdf5"}.
nlohmann::json build_metadata();

}  // namespace pendular::io
