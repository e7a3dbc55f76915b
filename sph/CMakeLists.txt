# The SPH module: its own library target. Kernels, neighbour search and the rung-0
# operators are header-only; the solver, the set-ups of the verification ladder and the output
# are compiled.
find_package(OpenMP REQUIRED COMPONENTS CXX)
add_library(pendular_sph
  solver.cpp
  setups.cpp
  rough_pair.cpp
  sph_references.cpp
  vtk_output.cpp
)
add_library(pendular::sph ALIAS pendular_sph)
target_include_directories(pendular_sph PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pendular_sph PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE pendular_warnings)

# The rung-7 cross-check against the reference solver, and the collision runs of `pendular sph`
# that use it (kept apart: the SPH module itself does not depend on the ODE side).
add_library(pendular_sph_crosscheck crosscheck.cpp collision_plan.cpp collision_run.cpp collision_walls.cpp
  field_frames.cpp flow_sections.cpp power_fit.cpp density_scale_fit.cpp study.cpp)
target_link_libraries(pendular_sph_crosscheck PUBLIC pendular_sph pendular_sweep PRIVATE pendular_warnings)
