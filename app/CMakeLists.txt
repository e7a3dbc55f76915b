add_executable(pendular
  main.cpp
  commands.cpp
  main_job.cpp
  verify.cpp
  option_checks.cpp
  validation_commands.cpp
  progress.cpp
  sph_command.cpp
  discrepancy_command.cpp
)
target_link_libraries(pendular PRIVATE pendular_sph_crosscheck pendular_validation pendular_sweep pendular_core CLI11::CLI11 HDF5::HDF5 pendular_warnings)
target_compile_definitions(pendular PRIVATE PENDULAR_DATA_DIR="${PROJECT_SOURCE_DIR}/validation/data")
install(TARGETS pendular RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
