add_executable(rugosa_cli main.cpp commands_mesh.cpp commands_wavelet.cpp commands_roughness.cpp commands_segment.cpp)
set_target_properties(rugosa_cli PROPERTIES OUTPUT_NAME rugosa)
target_link_libraries(rugosa_cli PRIVATE rugosa::rugosa CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt
                      rugosa_warnings)
