/// libFuzzer target: the track reader (`track`), with and without a frame rate.
#include "fuzz/fuzz_input.hpp"
#include "pendular/errors.hpp"
#include "validation/tracking.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = pendular::fuzz::as_file(data, size, "track.csv");
  for (const std::optional<double> fps : {std::optional<double>(), std::optional<double>(5000.0)}) {
    try {
      static_cast<void>(pendular::validation::read_track(path, fps));
    } catch (const pendular::InputError&) {
    }
  }
  return 0;
}
