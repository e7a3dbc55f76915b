#include "app/option_checks.hpp"

#include <cerrno>
#include <cstdlib>
#include <string>

#include <fmt/format.h>

#include "pendular/errors.hpp"

namespace pendular::cli {

CLI::Validator seed_range() {
  return CLI::Validator(
      [](const std::string& text) -> std::string {
        const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
        errno = 0;
        if (digits) static_cast<void>(std::strtoull(text.c_str(), nullptr, 10));
        if (digits && errno != ERANGE) return "";
        return fmt::format("value \"{}\" is out of range; allowed: an integer 0 to 18446744073709551615", text);
      },
      "0 to 2^64 - 1");
}

}  // namespace pendular::cli
