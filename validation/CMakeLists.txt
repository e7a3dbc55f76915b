add_library(pendular_validation
  measured_data.cpp
  tracking.cpp
  fitting.cpp
)
add_library(pendular::validation ALIAS pendular_validation)
target_link_libraries(pendular_validation PUBLIC pendular_reference PRIVATE pendular_warnings)
