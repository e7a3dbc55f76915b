/// libFuzzer target: the case reader with --set overrides. The input is `--set` lines, a line
/// "---", then a case file's TOML; both the file with the overrides and a preset with them are read.
#include <string>
#include <vector>

#include "fuzz/fuzz_input.hpp"
#include "src/case_io.hpp"
#include "pendular/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = pendular::fuzz::as_text(data, size);
  const std::size_t split = text.find("\n---\n");
  std::vector<std::string> sets;
  std::string_view head = split == std::string_view::npos ? std::string_view() : text.substr(0, split);
  while (!head.empty()) {
    const std::size_t end = head.find('\n');
    sets.emplace_back(head.substr(0, end));
    head = end == std::string_view::npos ? std::string_view() : head.substr(end + 1);
  }
  const std::size_t body = split == std::string_view::npos ? 0 : split + 5;
  const std::string file = pendular::fuzz::as_file(data + body, size - body, "case.toml");
  try {
    static_cast<void>(pendular::load_case({file, std::nullopt, sets}));
  } catch (const pendular::InputError&) {
  }
  try {
    static_cast<void>(pendular::load_case({std::nullopt, std::string("stainless-steel-smooth"), sets}));
  } catch (const pendular::InputError&) {
  }
  return 0;
}
