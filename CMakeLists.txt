cmake_minimum_required(VERSION 3.25)
project(rugosa VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Multiresolution roughness segmentation of semi-regular triangle meshes")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RUGOSA_BUILD_TESTS "Build the unit tests" ON)
option(RUGOSA_BUILD_BENCHMARKS "Build the benchmarks (Google Benchmark; OpenMesh/CGAL peers when found)" OFF)
option(RUGOSA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
set(RUGOSA_CGAL_DATA_DIR "$ENV{HOME}/.cache/rugosa/cgal-data" CACHE PATH
    "Where scripts/fetch-cgal-data.sh puts CGAL's demo meshes for the tests and benchmarks")
option(RUGOSA_WERROR "Treat warnings in rugosa's own code as errors" ON)
option(RUGOSA_BUILD_FUZZERS "Build the libFuzzer targets of fuzz/ (Clang only; with ASan and UBSan)" OFF)

if(RUGOSA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(RUGOSA_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RUGOSA_BUILD_FUZZERS needs Clang (libFuzzer): configure with CXX=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.2 REQUIRED)

# Warnings for rugosa's own targets only; dependency headers come in as SYSTEM.
add_library(rugosa_warnings INTERFACE)
# -Wno-restrict: GCC 12 false positive on std::string (PR 105329).
# -Wno-missing-field-initializers: designated initializers of options structs rely on member defaults.
target_compile_options(rugosa_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict> -Wno-missing-field-initializers
                       $<$<BOOL:${RUGOSA_WERROR}>:-Werror>)

add_subdirectory(src)
add_subdirectory(cli)

if(RUGOSA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RUGOSA_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(RUGOSA_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# ---- install and CMake package ----
include(CMakePackageConfigHelpers)
install(TARGETS rugosa rugosa_cli EXPORT rugosaTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/rugosa DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT rugosaTargets NAMESPACE rugosa:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rugosa)
configure_package_config_file(cmake/rugosaConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/rugosaConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rugosa)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/rugosaConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/rugosaConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/rugosaConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rugosa)
