add_library(pendular_core
  case.cpp
  case_io.cpp
  effects.cpp
  capabilities.cpp
  toml_text.cpp
  presets.cpp
  damping_calibration.cpp
  collision_model.cpp
  outcome.cpp
  outcome_builder.cpp
  io/table.cpp
  io/csv.cpp
  resources.cpp
  io/metadata.cpp
  io/atomic_file.cpp
  io/file_hash.cpp
  io/gnuplot.cpp
  io/restitution_plot.cpp
)
add_library(pendular::core ALIAS pendular_core)
add_dependencies(pendular_core pendular_revision)  # the version header of io/metadata.cpp
target_include_directories(pendular_core PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/..
  ${PROJECT_SOURCE_DIR}/include
  ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(pendular_core
  PUBLIC GSL::gsl fmt::fmt nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus
         SUNDIALS::cvode_shared
  PRIVATE pendular_warnings HDF5::HDF5 OpenSSL::Crypto)
