/// libFuzzer target: the synthetic-data design reader (`synthesize --design`).
#include "fuzz/fuzz_input.hpp"
#include "pendular/errors.hpp"
#include "validation/synthesize.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    static_cast<void>(pendular::validation::read_design(pendular::fuzz::as_file(data, size, "design.toml")));
  } catch (const pendular::InputError&) {
  }
  return 0;
}
