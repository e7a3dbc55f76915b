# The fixed-step DEM integrator (LIGGGHTS' half-step velocity Verlet), a peer of the reference.
add_library(pendular_dem dem.cpp)
add_library(pendular::dem ALIAS pendular_dem)
target_link_libraries(pendular_dem PUBLIC pendular_core PRIVATE pendular_warnings)
