add_library(pendular_reference
  reference_solver.cpp
  cvode_integrator.cpp
  closed_form.cpp
  compressible_film.cpp
)
add_library(pendular::reference ALIAS pendular_reference)
target_link_libraries(pendular_reference
  PUBLIC pendular_core SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
         SUNDIALS::sunnonlinsolfixedpoint_shared
         SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared GSL::gsl
  PRIVATE pendular_warnings)
