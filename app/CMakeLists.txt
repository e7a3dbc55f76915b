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
  ranks.cpp
  compare_command.cpp
  data_files.cpp
  export_command.cpp
  distributed_sweep.cpp
)
target_link_libraries(pendular PRIVATE pendular_sph_crosscheck pendular_validation pendular_sweep pendular_core CLI11::CLI11 HDF5::HDF5 pendular_warnings)
target_compile_definitions(pendular PRIVATE PENDULAR_DATA_DIR="${PROJECT_SOURCE_DIR}/validation/data")
if(PENDULAR_WITH_MPI)  # the ranks of app/ranks.cpp
  target_link_libraries(pendular PRIVATE MPI::MPI_C)
  target_compile_definitions(pendular PRIVATE PENDULAR_WITH_MPI)
endif()
install(TARGETS pendular RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# the seed's stated measurements, found beside the installed program (app/data_files.hpp)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/validation/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/pendular/data)
