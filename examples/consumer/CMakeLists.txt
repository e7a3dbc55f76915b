# A project of someone else's that uses an installed pendular:
#   cmake -S examples/consumer -B consumer-build -DCMAKE_PREFIX_PATH=<pendular's install prefix>
#   cmake --build consumer-build && consumer-build/restitution stainless-steel-smooth 0.205
cmake_minimum_required(VERSION 3.20)
project(pendular_consumer LANGUAGES CXX)
find_package(pendular 0.1 CONFIG REQUIRED)
add_executable(restitution restitution.cpp)
target_link_libraries(restitution PRIVATE pendular::pendular)
