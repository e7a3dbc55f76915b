#pragma once
/// The two kinds of failure pendular tells apart, part of the installed interface. The library
/// throws them; the program's `main` prints the message and maps them to exit status 2 (input)
/// and 1 (numerics), and the Python module to ValueError and pendular.NumericalError.
#include <stdexcept>
#include <string>

namespace pendular {

/// Bad input: the message names the field, its value and the allowed range. Exit status 2.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A solver failed; the message carries the solver's own diagnosis. Exit status 1.
struct NumericalError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace pendular
