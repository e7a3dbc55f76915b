# The fixed-step DEM integrator (LIGGGHTS' half-step velocity Verlet), a peer of the reference.
add_library(pendular_dem dem.cpp)
add_library(pendular::dem ALIAS pendular_dem)
target_link_libraries(pendular_dem PUBLIC pendular_core PRIVATE pendular_warnings)
# GCC's SLP vectorizer packs the pair's two velocities and positions into vector lanes in the
# plain scheme's step loop; the packing and unpacking around the scalar force made the step
# about 10 % slower (bench_dem), and the lanes compute the same IEEE operations either way.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(dem.cpp PROPERTIES COMPILE_OPTIONS -fno-tree-slp-vectorize)
endif()
