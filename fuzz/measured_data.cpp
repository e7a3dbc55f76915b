/// libFuzzer target: the measured-data CSV reader (`fit`, `discrepancy --data`).
#include "fuzz/fuzz_input.hpp"
#include "pendular/errors.hpp"
#include "validation/measured_data.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    static_cast<void>(pendular::validation::read_measurements(pendular::fuzz::as_file(data, size, "data.csv")));
  } catch (const pendular::InputError&) {
  }
  return 0;
}
