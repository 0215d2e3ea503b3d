# Benchmarks: never run as tests. Peers (OpenMesh, CGAL) are benchmark-only dependencies.
find_package(benchmark REQUIRED)
find_package(OpenMesh CONFIG QUIET)

add_library(rugosa_bench_support STATIC bench_support.cpp)
target_link_libraries(rugosa_bench_support PUBLIC rugosa::rugosa benchmark::benchmark rugosa_warnings)

add_executable(bench_io bench_io.cpp)
target_link_libraries(bench_io PRIVATE rugosa_bench_support)
if(TARGET OpenMeshCore)
  target_link_libraries(bench_io PRIVATE OpenMeshCore)
  target_compile_definitions(bench_io PRIVATE RUGOSA_HAVE_OPENMESH=1 _USE_MATH_DEFINES)
else()
  message(STATUS "OpenMesh not found: bench_io runs without its peer")
endif()

add_executable(bench_hierarchy bench_hierarchy.cpp alloc_counter.cpp)
target_link_libraries(bench_hierarchy PRIVATE rugosa_bench_support)

add_executable(bench_lifting bench_lifting.cpp alloc_counter.cpp)
target_link_libraries(bench_lifting PRIVATE rugosa_bench_support)
if(TARGET OpenMeshCore)
  target_link_libraries(bench_lifting PRIVATE OpenMeshCore OpenMeshTools)
  target_compile_definitions(bench_lifting PRIVATE RUGOSA_HAVE_OPENMESH=1 _USE_MATH_DEFINES)
endif()

find_package(CGAL QUIET)
add_executable(bench_roughness bench_roughness.cpp)
target_link_libraries(bench_roughness PRIVATE rugosa_bench_support)
if(CGAL_FOUND)
  target_link_libraries(bench_roughness PRIVATE CGAL::CGAL)
  target_compile_definitions(bench_roughness PRIVATE RUGOSA_HAVE_CGAL=1)
endif()
