find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(rugosa_tests
  test_topology.cpp
  test_validation.cpp
  test_half_edges.cpp
  test_io.cpp
  test_examples.cpp
  test_hierarchy.cpp
  test_lifting.cpp
  test_roughness.cpp
  test_segmentation.cpp
  test_compare.cpp
  test_repair.cpp
  test_cli.cpp
  test_cgal_data.cpp
  test_remesh.cpp
  test_closest_point.cpp
  test_parallel.cpp
)
# test_closest_point.cpp, test_half_edges.cpp and test_parallel.cpp test internal headers.
target_include_directories(rugosa_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(rugosa_tests PRIVATE rugosa::rugosa GTest::gtest_main nlohmann_json::nlohmann_json
                      rugosa_warnings)
add_dependencies(rugosa_tests rugosa_cli)
target_compile_definitions(rugosa_tests PRIVATE
  RUGOSA_CLI="$<TARGET_FILE:rugosa_cli>"
  RUGOSA_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  RUGOSA_CGAL_DATA="${RUGOSA_CGAL_DATA_DIR}")
gtest_discover_tests(rugosa_tests DISCOVERY_TIMEOUT 60 PROPERTIES FIXTURES_REQUIRED cgal_data)

# Real meshes: CGAL's demo data from the Debian package libcgal-demo (scripts/fetch-cgal-data.sh).
add_test(NAME fetch_cgal_data COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/fetch-cgal-data.sh ${RUGOSA_CGAL_DATA_DIR})
set_tests_properties(fetch_cgal_data PROPERTIES FIXTURES_SETUP cgal_data TIMEOUT 600)

# find_package(rugosa) from an installed copy, in a consumer project built from scratch.
add_test(NAME install_and_consume
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-work -DSANITIZE=${RUGOSA_SANITIZE}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties(install_and_consume PROPERTIES TIMEOUT 600)

# Hierarchy recovery on meshes subdivided by CGAL and OpenMesh (test-only dependencies).
find_package(CGAL QUIET)
find_package(OpenMesh CONFIG QUIET)
if(CGAL_FOUND AND TARGET OpenMeshCore)
  add_executable(rugosa_peer_tests test_peer_subdivision.cpp)
  target_link_libraries(rugosa_peer_tests PRIVATE rugosa::rugosa CGAL::CGAL OpenMeshCore OpenMeshTools GTest::gtest_main)
  target_compile_definitions(rugosa_peer_tests PRIVATE RUGOSA_CGAL_DATA="${RUGOSA_CGAL_DATA_DIR}" _USE_MATH_DEFINES)
  gtest_discover_tests(rugosa_peer_tests DISCOVERY_TIMEOUT 60 PROPERTIES FIXTURES_REQUIRED cgal_data)
else()
  message(WARNING "CGAL or OpenMesh not found: the peer subdivision tests are not built (scripts/setup.sh installs them)")
endif()

# The HTML report in a real browser: Debian's Chromium driven by playwright-core (report/node_modules).
find_program(RUGOSA_NODE node)
if(RUGOSA_NODE AND EXISTS ${PROJECT_SOURCE_DIR}/report/node_modules/playwright-core/package.json)
  add_test(NAME report_in_browser
    COMMAND ${RUGOSA_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/report.test.mjs $<TARGET_FILE:rugosa_cli>
            ${CMAKE_CURRENT_BINARY_DIR}/browser-artifacts)
  set_tests_properties(report_in_browser PROPERTIES TIMEOUT 300)
else()
  message(WARNING "Node.js or report/node_modules missing: the browser test of the report is not run "
                  "(scripts/setup.sh installs them)")
endif()
