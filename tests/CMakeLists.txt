find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB_RECURSE BLENDEM_TEST_SOURCES CONFIGURE_DEPENDS *.cpp)
list(FILTER BLENDEM_TEST_SOURCES EXCLUDE REGEX ".*/cli/.*")
list(FILTER BLENDEM_TEST_SOURCES EXCLUDE REGEX ".*/mpi/.*")
add_executable(blendem_tests ${BLENDEM_TEST_SOURCES})
target_include_directories(blendem_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(blendem_tests PRIVATE BLENDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                 BLENDEM_TEST_CACHE="${CMAKE_BINARY_DIR}/test-cache")
target_link_libraries(blendem_tests PRIVATE blendem_lib GTest::gtest_main)
# Every test runs on a busy machine as it runs alone, only slower: one thread
# unless the test sets its own count (results do not depend on it, as the
# determinism tests show on 1, 2 and 3 threads), and threads that sleep when
# they wait. With OpenMP's spinning waits, two threads on two cores that other
# processes keep busy wait a time slice at each barrier: a determinism test of
# 0.8 s alone took 224 s beside two busy loops, and 6.8 s with passive waits.
# (`make tsan` runs them on two threads, where the races would be.)
set(BLENDEM_TEST_THREADS 1 CACHE STRING "OpenMP threads of the tests that do not set their own")
set(BLENDEM_TEST_ENVIRONMENT "OMP_NUM_THREADS=${BLENDEM_TEST_THREADS};OMP_WAIT_POLICY=passive")
# gtest_discover_tests splits a list value into arguments (CMake 3.25), so its
# tests get the two variables as two properties of one value each.
set(BLENDEM_GTEST_ENVIRONMENT ENVIRONMENT "OMP_NUM_THREADS=${BLENDEM_TEST_THREADS}"
                              ENVIRONMENT_MODIFICATION "OMP_WAIT_POLICY=set:passive")
gtest_discover_tests(blendem_tests DISCOVERY_TIMEOUT 60 PROPERTIES ${BLENDEM_GTEST_ENVIRONMENT})

# The command-line tests run the built executable.
file(GLOB BLENDEM_CLI_TEST_SOURCES CONFIGURE_DEPENDS cli/*.cpp)
add_executable(blendem_cli_tests ${BLENDEM_CLI_TEST_SOURCES})
# blendem_lib for the few that read back what the executable wrote (sdf_export_test.cpp).
target_link_libraries(blendem_cli_tests PRIVATE GTest::gtest_main blendem_lib)
target_compile_definitions(blendem_cli_tests PRIVATE BLENDEM_EXE="$<TARGET_FILE:blendem>"
                                                     BLENDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(blendem_cli_tests blendem)
gtest_discover_tests(blendem_cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES ${BLENDEM_GTEST_ENVIRONMENT})

# One case across MPI ranks, under mpiexec on 1 to 4 ranks (oversubscribed:
# the machine may have fewer cores; root allowed, as CI runs as root).
if(BLENDEM_WITH_MPI)
  add_executable(blendem_mpi_tests mpi/mpi_split_test.cpp)
  target_include_directories(blendem_mpi_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(blendem_mpi_tests PRIVATE blendem_lib GTest::gtest)
  foreach(ranks 1 2 3 4)
    add_test(NAME mpi_split_${ranks}
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} --oversubscribe
                     $<TARGET_FILE:blendem_mpi_tests>)
    set_tests_properties(mpi_split_${ranks} PROPERTIES ENVIRONMENT
                         "${BLENDEM_TEST_ENVIRONMENT};OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  endforeach()
  # `mpirun -np N blendem run`: the same files as one process (tests/mpi/mpi_run.py).
  add_test(NAME mpi_run
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_run.py $<TARGET_FILE:blendem>
                   ${CMAKE_CURRENT_BINARY_DIR}/mpi-run-work)
endif()

# VTK's own reader checks the .vtp/.pvd output (Debian's python3-vtk9).
add_test(NAME vtk_read_back
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/vtk/read_back.py $<TARGET_FILE:blendem>
                 ${CMAKE_CURRENT_BINARY_DIR}/vtk-work)

# `blendem report` end to end, the page opened in headless Chromium.
add_test(NAME report_page
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report/report_page.py $<TARGET_FILE:blendem>
                 ${CMAKE_CURRENT_BINARY_DIR}/report-work)

# A mixture of two groups end to end: mixing.csv's components, typed snapshots, the report.
add_test(NAME mixture_run
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/mixture/mixture_run.py $<TARGET_FILE:blendem>
                 ${CMAKE_CURRENT_BINARY_DIR}/mixture-work)

# `blendem study` end to end: a tiny matrix run, skipped and resumed.
add_test(NAME study_runner
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/study/study_runner.py $<TARGET_FILE:blendem>
                 ${CMAKE_CURRENT_BINARY_DIR}/study-work)

# A coarse-grained case against the plain case of its coarse beads, byte for byte.
add_test(NAME coarse_grain_equivalence
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/coarse_grain/equivalence.py $<TARGET_FILE:blendem>
                 ${CMAKE_CURRENT_BINARY_DIR}/coarse-grain-work)

# `blendem bench` on a small bed: its figures, in print and JSON.
add_test(NAME bench_output
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_output.py $<TARGET_FILE:blendem>
                 ${CMAKE_CURRENT_BINARY_DIR}/bench-work)

# `blendem study --scheduler slurm` against a real Slurm started for the test.
add_test(NAME slurm_study
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/study/slurm_study.py $<TARGET_FILE:blendem>
                 ${CMAKE_CURRENT_BINARY_DIR}/slurm-work)

# A fixed case's series and indices against golden files, to round-off.
add_test(NAME regression_fixed_case
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/regression/compare.py $<TARGET_FILE:blendem>
                 ${CMAKE_CURRENT_BINARY_DIR}/regression-work)

# The contact laws and kernels compile for a CUDA device (compile only, no GPU
# needed): nvcc from the CUDA toolkit where the machine has one, else skipped
# (exit 77), never passed without a compile.
find_program(BLENDEM_NVCC nvcc HINTS /usr/local/cuda/bin)
if(BLENDEM_NVCC)
  add_test(NAME cuda_kernel_headers
           COMMAND ${BLENDEM_NVCC} -std=c++20 -x cu -Werror all-warnings -I${PROJECT_SOURCE_DIR}/src -c
                   ${CMAKE_CURRENT_SOURCE_DIR}/cuda/kernel_headers.cu -o ${CMAKE_CURRENT_BINARY_DIR}/kernel_headers.o)
else()
  add_test(NAME cuda_kernel_headers COMMAND /bin/sh -c "echo 'nvcc not found: the CUDA compile check is skipped'; exit 77")
  set_tests_properties(cuda_kernel_headers PROPERTIES SKIP_RETURN_CODE 77)
endif()

# The rooms of src/ include only downwards, as ARCHITECTURE.md's table says;
# and the checker fails on a tree that breaks that (tested on copies).
add_test(NAME layering COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/check_layering.py ${PROJECT_SOURCE_DIR})
add_test(NAME layering_checker
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_layering_test.py ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/layering-work)

# The fuzz corpora replayed once through their harnesses, built without
# libFuzzer (fuzz/replay_main.cpp): an input the fuzzer once found must not
# crash again.
foreach(target case_parser checkpoint mesh_reader sdf_file)
  add_executable(${target}_replay ${PROJECT_SOURCE_DIR}/fuzz/${target}_fuzzer.cpp ${PROJECT_SOURCE_DIR}/fuzz/replay_main.cpp)
  target_link_libraries(${target}_replay PRIVATE blendem_lib)
  add_test(NAME fuzz_replay_${target} COMMAND ${target}_replay ${PROJECT_SOURCE_DIR}/fuzz/corpus/${target})
  list(APPEND BLENDEM_SCRIPT_TESTS fuzz_replay_${target})
endforeach()

set_tests_properties(vtk_read_back report_page mixture_run study_runner slurm_study coarse_grain_equivalence bench_output
                     regression_fixed_case layering layering_checker ${BLENDEM_SCRIPT_TESTS}
                     PROPERTIES ENVIRONMENT "${BLENDEM_TEST_ENVIRONMENT}")
