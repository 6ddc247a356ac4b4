# Google Benchmark programs (performance targets live here, never in timed unit tests).
add_executable(bench_noise bench_noise.cpp)
target_link_libraries(bench_noise PRIVATE meridian::meridian benchmark::benchmark)
target_include_directories(bench_noise PRIVATE ${PROJECT_SOURCE_DIR}/src)

# Allan toolkit: Google Benchmark program, and the raw-file runner used by compare_allan.sh.
add_executable(bench_allan bench_allan.cpp)
target_link_libraries(bench_allan PRIVATE meridian::meridian benchmark::benchmark)
add_executable(allan_compare allan_compare.cpp)
target_link_libraries(allan_compare PRIVATE meridian::meridian)
# bench_solve: streaming solve throughput (lines/s) on generated logs.
add_executable(bench_solve bench_solve.cpp)
target_link_libraries(bench_solve PRIVATE meridian::meridian benchmark::benchmark fmt::fmt)
# bench_alignment (north on a base that moves): inertial fit and Kalman filter + smoother, epochs/s.
add_executable(bench_alignment bench_alignment.cpp)
target_link_libraries(bench_alignment PRIVATE meridian::meridian benchmark::benchmark)
# calibrate_alignment_sigma: the calibration study of the strapdown sigma (docs/alignment.md), a table.
add_executable(calibrate_alignment_sigma calibrate_alignment_sigma.cpp)
target_link_libraries(calibrate_alignment_sigma PRIVATE meridian::meridian fmt::fmt)
# bench_writers: the streaming writers of simulate --log and simulate-imu, MB/s of text and peak-RSS growth.
add_executable(bench_writers bench_writers.cpp)
target_link_libraries(bench_writers PRIVATE meridian::meridian benchmark::benchmark fmt::fmt)
# Text logs for the ingestion benchmarks (bench/compare_allan_text.sh), and ingestion alone.
add_executable(make_text_log make_text_log.cpp)
add_executable(ingest_text ingest_text.cpp)
target_link_libraries(ingest_text PRIVATE meridian::meridian)
# bench_online: the live solver (solve/online.hpp): push throughput, work per update, memory over
# 24 h (--memory) and solve_log_live from a text log (--file).
add_executable(bench_online bench_online.cpp)
target_link_libraries(bench_online PRIVATE meridian::meridian benchmark::benchmark)
target_include_directories(bench_online PRIVATE ${PROJECT_SOURCE_DIR}/src)
# bench_pipe: `solve - --follow` fed through a real pipe by `cat` (text, binary, npy; static,
# inertial, kalman): rows/s over the solve process's wall time, its CPU time (docs/live.md).
add_executable(bench_pipe bench_pipe.cpp)
target_link_libraries(bench_pipe PRIVATE meridian::meridian)

# Not part of the default build (`./dev test` builds what the tests need; no test runs a benchmark):
# `cmake --build --preset release --target benches` (or `./dev bench-build`) builds them all, and
# CI builds them after the tests so that they keep compiling.
set(meridian_benches bench_noise bench_allan allan_compare bench_solve bench_alignment calibrate_alignment_sigma
    bench_writers make_text_log ingest_text bench_online bench_pipe)
set_target_properties(${meridian_benches} PROPERTIES EXCLUDE_FROM_ALL TRUE)
add_custom_target(benches DEPENDS ${meridian_benches})
