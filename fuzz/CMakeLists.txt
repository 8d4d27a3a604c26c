# libFuzzer targets; configure with clang: make fuzz (see the Makefile).
foreach(target case_parser checkpoint mesh_reader sdf_file)
  add_executable(${target}_fuzzer ${target}_fuzzer.cpp)
  target_link_libraries(${target}_fuzzer PRIVATE blendem_lib)
  target_compile_options(${target}_fuzzer PRIVATE -fsanitize=fuzzer)
  target_link_options(${target}_fuzzer PRIVATE -fsanitize=fuzzer)
endforeach()
