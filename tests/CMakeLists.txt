find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(unit_tests
  test_case.cpp
  test_kernels.cpp
  test_damping.cpp
  test_table_io.cpp
  test_csv.cpp
  test_descriptors.cpp
)
target_link_libraries(unit_tests PRIVATE pendular_sweep GTest::gtest_main pendular_warnings)
target_compile_definitions(unit_tests PRIVATE PENDULAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(unit_tests PROPERTIES LABELS unit)

add_executable(reference_tests
  test_reference.cpp
  test_effects.cpp
  test_closed_form.cpp
  test_critical.cpp
  test_compressible_film.cpp
)
target_link_libraries(reference_tests PRIVATE pendular_sweep GTest::gtest_main pendular_warnings)
target_compile_definitions(reference_tests PRIVATE PENDULAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# One label per discovered suite: gtest_discover_tests passes a list-valued property on as
# separate words, so a second label would be lost.
gtest_discover_tests(reference_tests PROPERTIES LABELS regression)

add_executable(validation_tests test_validation.cpp test_film.cpp test_synthesize.cpp)
target_link_libraries(validation_tests PRIVATE pendular_validation GTest::gtest_main pendular_warnings)
target_compile_definitions(validation_tests PRIVATE PENDULAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(validation_tests PROPERTIES LABELS validation)

# The discrepancy workflow on synthetic data: each test analyses a few data sets.
add_executable(discrepancy_tests test_discrepancy.cpp)
target_link_libraries(discrepancy_tests PRIVATE pendular_validation GTest::gtest_main pendular_warnings)
target_compile_definitions(discrepancy_tests PRIVATE PENDULAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(discrepancy_tests PROPERTIES LABELS discrepancy DISCOVERY_TIMEOUT 60)

add_executable(sph_tests test_sph_operators.cpp test_sph_flows.cpp test_sph_collision.cpp test_sph_rough_pair.cpp)
target_link_libraries(sph_tests PRIVATE pendular_sph_crosscheck GTest::gtest_main pendular_warnings)
target_compile_definitions(sph_tests PRIVATE PENDULAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# one OpenMP thread each: ctest -j2 already fills both cores, and spinning threads oversubscribed
# made the SPH tests 5-10x slower
gtest_discover_tests(sph_tests PROPERTIES LABELS sph ENVIRONMENT OMP_NUM_THREADS=1)

add_executable(dem_tests test_dem.cpp)
target_link_libraries(dem_tests PRIVATE pendular_sweep GTest::gtest_main pendular_warnings)
gtest_discover_tests(dem_tests PROPERTIES LABELS dem)

# The command-line contract: exit codes, JSON keys, no partial output on bad input.
add_executable(cli_tests test_cli.cpp)
target_link_libraries(cli_tests PRIVATE nlohmann_json::nlohmann_json GTest::gtest_main pendular_warnings)
target_compile_definitions(cli_tests PRIVATE PENDULAR_BIN="$<TARGET_FILE:pendular>"
                                             PENDULAR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(cli_tests pendular)
gtest_discover_tests(cli_tests PROPERTIES LABELS cli)

# LIGGGHTS as a peer of the DEM: ten collisions, dry and wet (washino), at dt = 1e-8 s.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME liggghts_peer
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/validation/peers/liggghts/run_peer.py
                 --pendular $<TARGET_FILE:pendular> --workdir ${CMAKE_CURRENT_BINARY_DIR}/liggghts_peer)
set_tests_properties(liggghts_peer PROPERTIES LABELS peer TIMEOUT 600)
# `pendular export liggghts` inputs run through LIGGGHTS, against the DEM on the same cases.
add_test(NAME liggghts_export
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/validation/peers/liggghts/run_export.py
                 --pendular $<TARGET_FILE:pendular> --workdir ${CMAKE_CURRENT_BINARY_DIR}/liggghts_export)
set_tests_properties(liggghts_export PROPERTIES LABELS peer TIMEOUT 600)

# PySPH as a peer of the SPH module: Couette, Poiseuille and a planar squeeze film at the
# coarse resolution in Debian's python3-pysph, against pendular's study of the same cases.
if(PENDULAR_BUILD_BENCH)  # sph_study is built with the bench programs
  add_test(NAME pysph_peer
           COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/validation/peers/pysph/run_peer.py --quick
                   --study $<TARGET_FILE:sph_study>)
  set_tests_properties(pysph_peer PROPERTIES LABELS peer TIMEOUT 900)
endif()

# The installed C++ package: cmake --install into a fresh prefix, examples/consumer built
# against it, its numbers the program's to the last digit.
add_test(NAME install_consumer
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/install_consumer $<TARGET_FILE:pendular>)
set_tests_properties(install_consumer PROPERTIES LABELS library TIMEOUT 300)

# The Python module against the program (pytest from Debian): the same numbers, the same refusals.
add_test(NAME python_module
         COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_module.py)
set_tests_properties(python_module PROPERTIES LABELS library TIMEOUT 600
  ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PENDULAR_BIN=$<TARGET_FILE:pendular>;PENDULAR_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

# Sweeps across ranks: `mpirun -n 2` against the serial program (tables to the byte).
if(PENDULAR_WITH_MPI)
  add_test(NAME mpi_runs
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi_runs.sh $<TARGET_FILE:pendular> ${MPIEXEC_EXECUTABLE}
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/mpi_runs)
  set_tests_properties(mpi_runs PROPERTIES LABELS mpi TIMEOUT 600 RUN_SERIAL TRUE)
endif()
