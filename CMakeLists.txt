cmake_minimum_required(VERSION 3.25)
project(meridian VERSION 0.1.0
        DESCRIPTION "Multiple-position gyrocompassing: simulate, solve, reduce, budget, characterise"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# The build type is the user's (the presets set one); nothing is forced here.
# Tests and tools default on only when Meridian is the top-level project, benchmarks only when asked
# for (the release and dev presets do), so a consumer using add_subdirectory/FetchContent builds
# just the library.
option(MERIDIAN_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(MERIDIAN_BUILD_BENCH "Build the Google Benchmark programs" OFF)
option(MERIDIAN_BUILD_TOOLS "Build the meridian command-line tool" ${PROJECT_IS_TOP_LEVEL})
option(MERIDIAN_WARNINGS_AS_ERRORS "Treat compiler warnings as errors (the dev and ci presets)" OFF)
# Unity builds (docs/performance.md, build time): each library module, test program, the tool, the
# Python extension and the fuzz harnesses compile as one translation unit, so Eigen, fmt, GoogleTest,
# CLI11 and pybind11 are parsed and their templates instantiated once per target instead of once per
# file (the library: 344 -> ~195 CPU s with g++ 12 -O3). OFF gives one object per source (./dev tidy
# uses that tree for its per-file compile commands).
option(MERIDIAN_UNITY_BUILD "Compile each target's sources as one unity translation unit" ON)
# meridian_unity(<target>...): the unity setting above, every source of the target in one batch.
# g++ -Wsubobject-linkage warns about a type from an anonymous namespace used in a class of a
# *header*; in a unity build every source is an included file, so the warning would flag each .cpp's
# own file-local helpers (the dev and ci presets make warnings errors): off for unity targets.
function(meridian_unity)
  if(MERIDIAN_UNITY_BUILD)
    set_target_properties(${ARGN} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
    foreach(t IN LISTS ARGN)
      target_compile_options(${t} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-subobject-linkage>)
    endforeach()
  endif()
endfunction()
if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
  # ccache when it is installed (Debian `ccache`): rebuilds and second build trees (worktrees,
  # build/fuzz) reuse objects. Relative paths (base_dir = the source's parent) let two checkouts
  # of the same sources share them.
  find_program(MERIDIAN_CCACHE ccache)
  if(MERIDIAN_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
    get_filename_component(_meridian_parent "${CMAKE_SOURCE_DIR}/.." ABSOLUTE)
    set(CMAKE_CXX_COMPILER_LAUNCHER "${CMAKE_COMMAND}" -E env "CCACHE_BASEDIR=${_meridian_parent}"
        "CCACHE_NOHASHDIR=1" "${MERIDIAN_CCACHE}")
  endif()
endif()

# libFuzzer harnesses (fuzz/, clang only; ./dev fuzz configures build/fuzz with this).
option(MERIDIAN_BUILD_FUZZERS "Build the libFuzzer harnesses (clang; instruments the whole library)" OFF)
if(MERIDIAN_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MERIDIAN_BUILD_FUZZERS needs clang (-DCMAKE_CXX_COMPILER=clang++-14)")
  endif()
  # Line tables are all libFuzzer's and the sanitizers' stack traces need; ./dev builds this
  # tree at -O1 (docs/performance.md, build time).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -gline-tables-only)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(fmt REQUIRED)
# Header-only; used privately by the report module (not part of the installed interface).
find_package(nlohmann_json REQUIRED)
pkg_check_modules(ERFA REQUIRED IMPORTED_TARGET erfa)
pkg_check_modules(GEOGRAPHICLIB REQUIRED IMPORTED_TARGET geographiclib)
# gzip-compressed logs (io); fast_float (header-only) parses numbers in the bulk log loader.
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
find_package(FastFloat REQUIRED)

# Generated version header (installed with the others).
configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/meridian/version.hpp @ONLY)
add_compile_options(-Wall -Wextra -Wpedantic $<$<BOOL:${MERIDIAN_WARNINGS_AS_ERRORS}>:-Werror>)
# g++ 12 reports -Wrestrict on std::string's own inlined copies (a literal + a string, insert):
# false positives inside libstdc++ that -Werror turns into errors; the warning stays off for g++ 12.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()

add_subdirectory(src)
if(MERIDIAN_BUILD_TOOLS)
  find_package(CLI11 REQUIRED)
  find_package(nlohmann_json REQUIRED)
  add_subdirectory(tools)
endif()
# Python package (python/, docs/python.md): on by default when Meridian is the top-level project and
# pybind11 is found for the interpreter (Debian's /usr/bin/python3 when it exists: another python3
# earlier on PATH may lack NumPy and pybind11).
set(MERIDIAN_PYTHON_DEFAULT OFF)
if(PROJECT_IS_TOP_LEVEL)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter the extension is built for")
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG QUIET)
    if(pybind11_FOUND)
      set(MERIDIAN_PYTHON_DEFAULT ON)
    endif()
  endif()
endif()
option(MERIDIAN_BUILD_PYTHON "Build the Python package (pybind11)" ${MERIDIAN_PYTHON_DEFAULT})
if(MERIDIAN_BUILD_PYTHON)
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  add_subdirectory(python)
endif()
if(MERIDIAN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  find_package(nlohmann_json REQUIRED)
  add_subdirectory(tests)
endif()
if(MERIDIAN_BUILD_FUZZERS)
  find_package(CLI11 REQUIRED)
  find_package(nlohmann_json REQUIRED)
  add_subdirectory(fuzz)
endif()
if(MERIDIAN_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# Package config so that find_package(meridian) works from an installed prefix.
include(CMakePackageConfigHelpers)
install(EXPORT meridianTargets NAMESPACE meridian::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/meridian)
configure_package_config_file(cmake/meridianConfig.cmake.in
        ${CMAKE_CURRENT_BINARY_DIR}/meridianConfig.cmake
        INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/meridian)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/meridianConfigVersion.cmake
        COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/meridianConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/meridianConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/meridian)
install(DIRECTORY include/meridian DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/meridian/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/meridian)
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/meridian)
