# libFuzzer targets (clang; scripts/fuzz.sh builds and runs them): each reads one input format
# and must end every input in success or InputError.
foreach(target case_reader measured_data track_reader design_reader)
  add_executable(fuzz_${target} ${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE pendular_validation)
  target_include_directories(fuzz_${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
