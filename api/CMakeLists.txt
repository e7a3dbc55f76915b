# The installed library: include/pendular/pendular.hpp on the layers below, one shared library
# (libpendular.so) whose only exported symbols are that interface and its two exception types,
# so that the libraries inside it cannot clash with a user's own copies.
add_library(pendular_api SHARED pendular.cpp)
add_library(pendular::pendular ALIAS pendular_api)
set_target_properties(pendular_api PROPERTIES
  OUTPUT_NAME pendular
  EXPORT_NAME pendular
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/exports.map)
target_include_directories(pendular_api PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(pendular_api PUBLIC cxx_std_20)
target_link_libraries(pendular_api PRIVATE pendular_sweep pendular_warnings)
target_link_options(pendular_api PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/exports.map)

# cmake --install: the header, the library, the program and the CMake package.
include(CMakePackageConfigHelpers)
set(PENDULAR_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/pendular)
install(TARGETS pendular_api EXPORT pendularTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${PROJECT_SOURCE_DIR}/include/pendular/pendular.hpp ${PROJECT_SOURCE_DIR}/include/pendular/errors.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pendular)
install(EXPORT pendularTargets NAMESPACE pendular:: DESTINATION ${PENDULAR_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/pendularConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/pendularConfig.cmake
                              INSTALL_DESTINATION ${PENDULAR_CMAKE_DIR})
# 0.x: a minor version may change the interface
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/pendularConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/pendularConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/pendularConfigVersion.cmake
        DESTINATION ${PENDULAR_CMAKE_DIR})
