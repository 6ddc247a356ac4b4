# libFuzzer harnesses (docs/reliability.md). Built only in a clang build configured with
# -DMERIDIAN_BUILD_FUZZERS=ON -DCMAKE_CXX_COMPILER=clang++-14 (./dev fuzz does this in build/fuzz);
# the whole library is then compiled with -fsanitize=fuzzer-no-link,address,undefined.
# The commands' sources, the tool's own list (tools/sources.cmake, without main).
include(${PROJECT_SOURCE_DIR}/tools/sources.cmake)
# Each harness links only the modules it exercises (OBJECT libraries: objects of a direct link
# only), so that the first ones are usable before the whole instrumented library is built.
set(modules_utc_epoch core io geodesy)
set(modules_eop core io geodesy)
set(modules_text_table core io)
set(modules_allan_input core io allan)
set(modules_scenario core io geodesy model)
set(modules_cli core io geodesy model sim estimate allan solve design report)
set(modules_log_formats core io)
set(modules_parallel_load core io)
set(modules_calibration core io geodesy)
set(modules_alignment core io model geodesy estimate sim solve)
foreach(h scenario text_table allan_input eop utc_epoch cli log_formats parallel_load calibration alignment)
  add_executable(fuzz_${h} fuzz_${h}.cpp)
  foreach(m IN LISTS modules_${h})
    target_link_libraries(fuzz_${h} PRIVATE meridian_${m})
  endforeach()
  target_link_libraries(fuzz_${h} PRIVATE fmt::fmt)
  target_include_directories(fuzz_${h} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
endforeach()
target_sources(fuzz_cli PRIVATE ${MERIDIAN_COMMAND_SOURCES})
meridian_unity(fuzz_cli)  # the tool's sources, like the tool itself: CLI11 parsed once
target_include_directories(fuzz_cli PRIVATE ${PROJECT_SOURCE_DIR}/tools)
target_compile_definitions(fuzz_cli PRIVATE MERIDIAN_VERSION="${PROJECT_VERSION}")
target_link_libraries(fuzz_cli PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)
