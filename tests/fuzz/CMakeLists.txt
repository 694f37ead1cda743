# libFuzzer targets for the file readers (RIEMESH_FUZZ=ON, clang only). Run e.g.
#   ./fuzz_poly -max_total_time=60 -max_len=4096 corpus_dir/ ../../tests/data/malformed/
foreach(name fuzz_poly fuzz_mesh fuzz_npy fuzz_sol)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE riemesh::core riemesh::warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()

# The .rmz decoder (imaging); the target appends a valid CRC-32 to reach the payload decoder.
add_executable(fuzz_rmz fuzz_rmz.cpp)
target_link_libraries(fuzz_rmz PRIVATE riemesh::imaging ZLIB::ZLIB riemesh::warnings)
target_link_options(fuzz_rmz PRIVATE -fsanitize=fuzzer)
