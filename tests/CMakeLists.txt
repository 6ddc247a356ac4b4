include(GoogleTest)


# meridian_gtest(<name> [COST <n>] <sources...>): one GoogleTest executable, its cases registered
# with CTest (COST: see the end of this file).
function(meridian_gtest name)
  cmake_parse_arguments(G "" "COST" "" ${ARGN})
  if(NOT G_COST)
    set(G_COST 0)
  endif()
  add_executable(${name} ${G_UNPARSED_ARGUMENTS})
  meridian_unity(${name})
  target_link_libraries(${name} PRIVATE meridian::meridian GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    MERIDIAN_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    MERIDIAN_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 COST ${G_COST})
endfunction()

meridian_gtest(test_core test_frames.cpp test_scenario.cpp test_four_position.cpp test_text_table.cpp test_log_formats.cpp test_sweep.cpp test_reproduction.cpp test_design.cpp)
target_link_libraries(test_core PRIVATE ZLIB::ZLIB)  # test_log_formats writes gzip files
# With the front-end services of the library: stop signals (io/stop_signals.hpp) and the terminal
# progress line (one test program less to build).
meridian_gtest(test_input test_input.cpp test_stop_signals.cpp test_terminal_progress.cpp)
target_link_libraries(test_input PRIVATE ZLIB::ZLIB)  # writes gzip members
meridian_gtest(test_allan test_allan_nbs14.cpp test_allan_stats.cpp test_allan_gyro.cpp test_allan_total.cpp
  test_allan_streaming.cpp)
# Plots as people read them (the multi-channel Allan plot); skipped, saying so, without gnuplot.
add_executable(test_plots test_plots.cpp)
target_link_libraries(test_plots PRIVATE meridian::meridian GTest::gtest GTest::gtest_main)
gtest_discover_tests(test_plots DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")

# CLI tests run the real binary: tests/cli/expect.sh checks exit code, output and files.
set(MERIDIAN_CLI $<TARGET_FILE:meridian_cli>)
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.sh)
set(CLI_DATA ${CMAKE_CURRENT_SOURCE_DIR}/cli/data)
# meridian_cli_test(<name> <expect.sh arguments...> -- <meridian arguments...>)
function(meridian_cli_test name)
  add_test(NAME cli.${name} COMMAND bash ${EXPECT} ${ARGN})
  set_tests_properties(cli.${name} PROPERTIES ENVIRONMENT "MERIDIAN=${MERIDIAN_CLI}" TIMEOUT 300)
endfunction()
include(cli/cli_tests.cmake)

# find_package(meridian) from an installed prefix.
add_test(NAME install.find_package
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer)
set_tests_properties(install.find_package PROPERTIES TIMEOUT 300)
# The solvers, the disturbance detection, the IMU simulator and the live solver: one program
# (GoogleTest, Eigen and the library's headers parsed once, not four times).
meridian_gtest(test_solve test_solve.cpp test_disturbance.cpp test_imu_sim.cpp test_online.cpp)
meridian_gtest(test_estimate test_estimator_consistency.cpp test_single_axis_model.cpp)
meridian_gtest(test_noise noise/test_noise_covariance.cpp noise/test_noise_simulation.cpp noise/test_noise_config.cpp)
meridian_gtest(test_geodesy test_eop.cpp test_reduction.cpp test_reduction_sigma.cpp test_errors.cpp)

# The module layering (docs/architecture.md): every #include respects the declared dependencies.
add_test(NAME architecture.layering
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_layering.py ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/meridian_modules.txt)
# docs/architecture.md's dependency table is the one src/CMakeLists.txt declares.
add_test(NAME architecture.doc_table
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_doc_table.py ${PROJECT_SOURCE_DIR}/docs/architecture.md
          ${PROJECT_BINARY_DIR}/meridian_modules.txt)

# The hostile corpus (tests/hostile/cases.tsv, docs/reliability.md): bad inputs of every class, each
# with its exit status and message; then temporaries removed on SIGINT/SIGTERM/SIGHUP.
add_test(NAME hostile.corpus COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hostile/run_hostile.sh
  ${CMAKE_CURRENT_SOURCE_DIR}/hostile/cases.tsv ${CMAKE_CURRENT_SOURCE_DIR}/cli/data)
# AddressSanitizer reserves terabytes of address space: no ulimit -v under the sanitize preset.
if(CMAKE_CXX_FLAGS MATCHES "sanitize=address")
  set(hostile_vlimit 0)
else()
  set(hostile_vlimit 2097152)
endif()
set_tests_properties(hostile.corpus PROPERTIES ENVIRONMENT "MERIDIAN=${MERIDIAN_CLI};HOSTILE_VLIMIT_KB=${hostile_vlimit}" TIMEOUT 600)
add_test(NAME hostile.signal_cleanup COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hostile/signal_cleanup.sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/data)
set_tests_properties(hostile.signal_cleanup PROPERTIES ENVIRONMENT "MERIDIAN=${MERIDIAN_CLI}" TIMEOUT 120)

# A bounded run of every libFuzzer harness (3 s each) when the clang fuzz build exists
# (./dev fuzz-build; ./dev test builds it when clang-14 is installed). Skipped, saying so, otherwise.
foreach(h scenario text_table allan_input eop utc_epoch cli log_formats parallel_load calibration alignment)
  add_test(NAME fuzz.${h} COMMAND bash ${PROJECT_SOURCE_DIR}/fuzz/run_fuzz.sh ${PROJECT_SOURCE_DIR}/build/fuzz ${h} 3)
  set_tests_properties(fuzz.${h} PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
endforeach()

# The Python package (python/): its pytest suite against the build tree's package and the CLI.
# pytest's exit 5 ("no tests collected") stays a failure: the suite has many.
if(MERIDIAN_BUILD_PYTHON)
  add_test(NAME python.pytest
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set(python_test_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "MERIDIAN=${MERIDIAN_CLI}" "MPLBACKEND=Agg")
  # The sanitize preset: an instrumented extension loads only when the ASan runtime comes first
  # ("ASan runtime does not come first in initial library list"), so it is preloaded into the
  # uninstrumented interpreter, with libstdc++ (loaded only later, by the extension, ASan's
  # __cxa_throw interceptor would find no real function: a CHECK failure at the first C++
  # exception). The interpreter's own memory alive at exit is not a leak of ours.
  if(CMAKE_CXX_FLAGS MATCHES "sanitize=address" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                    OUTPUT_VARIABLE asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
                    OUTPUT_VARIABLE cxx_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND python_test_env "LD_PRELOAD=${asan_runtime} ${cxx_runtime}" "ASAN_OPTIONS=detect_leaks=0")
  endif()
  set_tests_properties(python.pytest PROPERTIES TIMEOUT 900 ENVIRONMENT "${python_test_env}")
endif()

meridian_gtest(test_alignment COST 20 test_alignment.cpp)  # AlignmentStatistics: ~30 s
target_link_libraries(test_alignment PRIVATE fmt::fmt)


# The code follows .clang-format (skipped when clang-format is missing).
add_test(NAME architecture.format COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_format.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(architecture.format PROPERTIES SKIP_RETURN_CODE 77)

# No doc, header, source or test refers to a path outside the repository or to an issue number.
add_test(NAME architecture.no_outside_references
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_references.py ${PROJECT_SOURCE_DIR})
# The live solver (solve/online.hpp): final == batch on random chunkings, solve_log_live == solve_log.

# `ctest -j` starts the costliest tests first (COST; later runs order by the times measured in
# Testing/Temporary/CTestCostData.txt). On a fresh tree the long tests, most of them defined late,
# would otherwise start last and finish on one core while the other idles (8-35 s each, 2 cores).
set(meridian_long_tests cli.hostile_file_names cli.characterise_imu install.find_package cli.plots_readable
    hostile.corpus cli.doc_commands.live)
if(MERIDIAN_BUILD_PYTHON)
  list(APPEND meridian_long_tests python.pytest)
endif()
set_tests_properties(${meridian_long_tests} PROPERTIES COST 10)
