# The report viewer: report/src/viewer.js bundled with three.js by esbuild (from the npm registry, installed by
# scripts/setup.sh into report/node_modules), then embedded into the binary with the page template.
set(report_dir ${PROJECT_SOURCE_DIR}/report)
find_program(RUGOSA_NODE node)
set(report_script ${report_dir}/src/no-viewer.js)
if(RUGOSA_NODE AND EXISTS ${report_dir}/node_modules/three/package.json AND EXISTS ${report_dir}/node_modules/esbuild/package.json)
  set(report_script ${CMAKE_CURRENT_BINARY_DIR}/report-viewer.js)
  add_custom_command(OUTPUT ${report_script}
    COMMAND ${RUGOSA_NODE} ${report_dir}/build.mjs ${report_script}
    DEPENDS ${report_dir}/build.mjs ${report_dir}/src/viewer.js ${report_dir}/node_modules/three/package.json
    COMMENT "Bundling the report viewer with three.js"
    VERBATIM)
  message(STATUS "rugosa: the report viewer is built with ${RUGOSA_NODE}")
else()
  message(WARNING "rugosa: no Node.js or no report/node_modules (run scripts/setup.sh): `rugosa report` will say "
                  "that this build has no viewer")
endif()
add_executable(rugosa_embed_files ${PROJECT_SOURCE_DIR}/tools/embed_files.cpp)
set(report_assets ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp)
add_custom_command(OUTPUT ${report_assets}
  COMMAND rugosa_embed_files ${report_assets} report_template=${report_dir}/src/template.html
          report_script=${report_script}
  DEPENDS rugosa_embed_files ${report_dir}/src/template.html ${report_script}
  VERBATIM)

add_executable(rugosa_cli main.cpp commands_mesh.cpp commands_wavelet.cpp commands_roughness.cpp commands_segment.cpp commands_compare.cpp commands_repair.cpp
               commands_report.cpp commands_remesh.cpp remesh_report.cpp figures.cpp report.cpp ${report_assets})
set_target_properties(rugosa_cli PROPERTIES OUTPUT_NAME rugosa)
target_include_directories(rugosa_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rugosa_cli PRIVATE rugosa::rugosa CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt
                      rugosa_warnings)
