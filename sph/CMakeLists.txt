# The SPH module (issue 4): its own library target. So far the kernels, the neighbour search and
# the discrete operators of rung 0 of the verification ladder (header-only templates).
add_library(pendular_sph INTERFACE)
add_library(pendular::sph ALIAS pendular_sph)
target_include_directories(pendular_sph INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(pendular_sph INTERFACE Eigen3::Eigen)
