#include "src/io/metadata.hpp"

#include <fmt/format.h>
#include <gsl/gsl_version.h>
#include <hdf5.h>
#include <sundials/sundials_config.h>

#include "pendular/version.hpp"

namespace pendular::io {

nlohmann::json build_metadata() {
  unsigned major = 0, minor = 0, release = 0;
  H5get_libversion(&major, &minor, &release);
  return {{"program", "pendular"},
          {"version", build::version},
          {"git_revision", build::git_revision},
          {"compiler", build::compiler},
          {"sundials", SUNDIALS_VERSION},
          {"gsl", GSL_VERSION},
          {"hdf5", fmt::format("{}.{}.{}", major, minor, release)}};
}

}  // namespace pendular::io
