cmake_minimum_required(VERSION 3.22)
project(blendem VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(BLENDEM_NATIVE "Tune for this machine's CPU (-march=native)" OFF)
option(BLENDEM_TESTS "Build the tests" ON)
option(BLENDEM_BENCH "Build the Google Benchmark kernels" ON)

find_package(OpenMP REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json REQUIRED)
# Debian installs OpenVDB's find module beside its libraries.
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB /usr/lib/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
# MPI (Open MPI from Debian, in packages.txt): with it the same executable can
# run one case across ranks (parallel/mpi_ranks.hpp); without it everything
# else works as before. AUTO: with MPI when it is found.
set(BLENDEM_MPI AUTO CACHE STRING "Build with MPI: ON, OFF or AUTO (when found)")
if(NOT BLENDEM_MPI STREQUAL "OFF")
  if(BLENDEM_MPI STREQUAL "ON")
    find_package(MPI REQUIRED COMPONENTS CXX)
  else()
    find_package(MPI COMPONENTS CXX)
  endif()
endif()
set(BLENDEM_WITH_MPI ${MPI_CXX_FOUND})

add_compile_options(-Wall -Wextra -Wno-unknown-pragmas)
# sqrt without errno lets the compiler inline it; nothing in blendem reads errno
# after a math call.
add_compile_options(-fno-math-errno)
# No fused multiply-add contraction: the SIMD clones of the pair kernel
# (integrate/pair_slice.cpp) round as its scalar form does, so results do not
# depend on the CPU the binary runs on.
add_compile_options(-ffp-contract=off)
if(BLENDEM_NATIVE)
  add_compile_options(-march=native)
  add_compile_definitions(BLENDEM_NATIVE_BUILD)
endif()

file(GLOB_RECURSE BLENDEM_LIB_SOURCES CONFIGURE_DEPENDS src/blendem/*.cpp)
list(FILTER BLENDEM_LIB_SOURCES EXCLUDE REGEX ".*/app/.*")
if(NOT BLENDEM_WITH_MPI)
  list(FILTER BLENDEM_LIB_SOURCES EXCLUDE REGEX ".*/mpi_[^/]*\\.cpp$")
endif()
add_library(blendem_lib STATIC ${BLENDEM_LIB_SOURCES})
# The slice kernel's lane loop is vectorised only if GCC may evaluate the
# divisions and square roots of a not-taken select (no FP traps are enabled
# anywhere: results are unchanged) and if PRE does not move loads into its
# latch (GCC 12 then gives up on if-conversion). Its zeroing loops stay loops
# (vector stores), not memset calls expanded as `rep stos`.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(src/blendem/integrate/pair_slice.cpp PROPERTIES COMPILE_OPTIONS
                              "-fno-trapping-math;-fno-tree-pre;-fno-tree-loop-distribute-patterns")
else()  # clang (the sanitizer builds): no PRE switch, and its own vectoriser
  set_source_files_properties(src/blendem/integrate/pair_slice.cpp PROPERTIES COMPILE_OPTIONS
                              "-fno-trapping-math")
endif()
target_include_directories(blendem_lib PUBLIC src ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(blendem_lib PUBLIC OpenMP::OpenMP_CXX tomlplusplus::tomlplusplus spdlog::spdlog
                                         nlohmann_json::nlohmann_json OpenVDB::openvdb PkgConfig::CAIRO)
if(BLENDEM_WITH_MPI)
  target_link_libraries(blendem_lib PUBLIC MPI::MPI_CXX)
  target_compile_definitions(blendem_lib PUBLIC BLENDEM_WITH_MPI)
endif()
configure_file(src/blendem/core/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/blendem/core/version.hpp)

file(GLOB BLENDEM_APP_SOURCES CONFIGURE_DEPENDS src/blendem/app/*.cpp)
if(NOT BLENDEM_WITH_MPI)
  list(FILTER BLENDEM_APP_SOURCES EXCLUDE REGEX ".*/mpi_[^/]*\\.cpp$")
endif()
add_executable(blendem ${BLENDEM_APP_SOURCES})
target_link_libraries(blendem PRIVATE blendem_lib CLI11::CLI11)

if(BLENDEM_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BLENDEM_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

option(BLENDEM_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(BLENDEM_FUZZ)
  add_subdirectory(fuzz)
endif()
