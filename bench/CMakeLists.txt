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

add_executable(bench_segment bench_segment.cpp alloc_counter.cpp)
target_link_libraries(bench_segment PRIVATE rugosa_bench_support)
if(CGAL_FOUND)
  target_link_libraries(bench_segment PRIVATE CGAL::CGAL)
  target_compile_definitions(bench_segment PRIVATE RUGOSA_HAVE_CGAL=1)
endif()

if(CGAL_FOUND)
  add_executable(bench_remesh bench_remesh.cpp)
  target_link_libraries(bench_remesh PRIVATE rugosa_bench_support CGAL::CGAL)
  target_compile_definitions(bench_remesh PRIVATE RUGOSA_CGAL_DATA="${RUGOSA_CGAL_DATA_DIR}")
  # CGAL's headers trip GCC 12's maybe-uninitialized analysis (as in src/remesh.cpp).
  target_compile_options(bench_remesh PRIVATE -Wno-maybe-uninitialized)
endif()
