find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(unit_tests
  test_case.cpp
  test_kernels.cpp
  test_damping.cpp
  test_table_io.cpp
)
target_link_libraries(unit_tests PRIVATE pendular_reference GTest::gtest_main pendular_warnings)
gtest_discover_tests(unit_tests PROPERTIES LABELS unit)

add_executable(reference_tests
  test_reference.cpp
  test_closed_form.cpp
  test_critical.cpp
)
target_link_libraries(reference_tests PRIVATE pendular_reference GTest::gtest_main pendular_warnings)
gtest_discover_tests(reference_tests PROPERTIES LABELS "regression;convergence")

# The command-line contract: exit codes, JSON keys, no partial output on bad input.
add_test(NAME cli_contract
         COMMAND ${CMAKE_COMMAND} -E env PENDULAR=$<TARGET_FILE:pendular>
                 bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_contract.sh)
set_tests_properties(cli_contract PROPERTIES LABELS cli)
