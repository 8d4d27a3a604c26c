file(GLOB BLENDEM_BENCH_SOURCES CONFIGURE_DEPENDS *.cpp)
add_executable(blendem_microbench ${BLENDEM_BENCH_SOURCES})
target_link_libraries(blendem_microbench PRIVATE blendem_lib benchmark::benchmark benchmark::benchmark_main)
