# libFuzzer targets (configure with CXX=clang++ -DRUGOSA_BUILD_FUZZERS=ON; scripts/fuzz.sh runs them).
foreach(target fuzz_read_mesh fuzz_pipeline fuzz_wavelet_folder fuzz_remesh)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE rugosa::rugosa rugosa_warnings)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
