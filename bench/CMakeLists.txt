add_executable(bench_reference bench_reference.cpp)
target_link_libraries(bench_reference PRIVATE pendular_sweep benchmark::benchmark)

# Not a timing: the accuracy study quoted in the README (reference against closed form).
add_executable(reference_accuracy reference_accuracy.cpp)
target_link_libraries(reference_accuracy PRIVATE pendular_sweep)

add_executable(bench_dem bench_dem.cpp)
target_link_libraries(bench_dem PRIVATE pendular_dem benchmark::benchmark)

add_executable(bench_sph bench_sph.cpp)
target_link_libraries(bench_sph PRIVATE pendular_sph benchmark::benchmark)

# Not a timing: the SPH resolution studies of the verification ladder quoted in the README.
add_executable(sph_study sph_study.cpp)
target_link_libraries(sph_study PRIVATE pendular_sph_crosscheck)

# Not a timing: the compressible Reynolds film against the liquid's stiffness (docs/sph.md).
add_executable(compressible_film_study compressible_film_study.cpp)
target_link_libraries(compressible_film_study PRIVATE pendular_sweep)
