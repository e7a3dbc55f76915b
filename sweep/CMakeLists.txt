# One solve by any solver, e(St) tables and St_c: the layer above the integrators.
add_library(pendular_sweep
  solve.cpp
  request.cpp
  sweep.cpp
  critical.cpp
)
add_library(pendular::sweep ALIAS pendular_sweep)
target_link_libraries(pendular_sweep PUBLIC pendular_reference pendular_dem GSL::gsl PRIVATE pendular_warnings)
