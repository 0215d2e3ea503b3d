add_library(rugosa
  errors.cpp
  mesh.cpp
  topology.cpp
  validation.cpp
  subdivision.cpp
  hierarchy.cpp
  half_edges.cpp
  locality.cpp
  lifting.cpp
  wavelet_io.cpp
  roughness.cpp
  curvature.cpp
  segmentation.cpp
  segment.cpp
  render.cpp
  compare.cpp
  remesh.cpp
  closest_point.cpp
  remesh_surface.cpp
  remesh_levels.cpp
  repair.cpp
  examples.cpp
  io/io.cpp
  io/read_off.cpp
  io/read_obj.cpp
  io/read_ply.cpp
  io/read_stl.cpp
  io/write_formats.cpp
  io/output_folder.cpp
  io/scratch_registry.cpp
  platform.cpp
  parallel.cpp
)
add_library(rugosa::rugosa ALIAS rugosa)
target_include_directories(rugosa
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(rugosa PUBLIC cxx_std_20)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
target_link_libraries(rugosa PUBLIC Eigen3::Eigen Threads::Threads PRIVATE fmt::fmt ZLIB::ZLIB
                      $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:rugosa_warnings>)
set_target_properties(rugosa PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Without trapping floating-point operations, and with sqrt not setting errno, GCC may compute both sides of a
# selection and call no library function, so the roughness measures' arithmetic loops vectorise
# (src/fast_math.hpp); without contracted multiply-adds, their AVX2 and AVX-512 versions give the same bits as
# the baseline. Results do not change: rugosa reads neither the FP flags nor errno.
set_source_files_properties(roughness.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-fno-math-errno;-ffp-contract=off")
# CGAL's Garland-Heckbert quadrics use Eigen 4x4 matrices that GCC 12 wrongly thinks uninitialised.
set_source_files_properties(remesh.cpp PROPERTIES COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>")
