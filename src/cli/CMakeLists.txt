add_executable(pendular
  main.cpp
  commands.cpp
  main_job.cpp
  verify.cpp
  plot.cpp
  progress.cpp
)
target_link_libraries(pendular PRIVATE pendular_reference pendular_core CLI11::CLI11 HDF5::HDF5 pendular_warnings)
