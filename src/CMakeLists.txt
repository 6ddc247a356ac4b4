# The library is built from modules, one folder each (src/<module>/ ↔ include/meridian/<module>/),
# declared here in dependency order (docs/architecture.md). meridian_module() refuses a dependency
# on a module not yet declared, so a cycle cannot be written; tests/architecture checks that every
# #include in a module names only that module or the modules it declares.
function(meridian_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPENDS" ${ARGN})
  foreach(dep IN LISTS M_DEPENDS)
    if(NOT TARGET meridian_${dep})
      message(FATAL_ERROR "module '${name}' depends on '${dep}', which is not declared before it: "
                          "modules are declared in dependency order, so a cycle cannot be expressed")
    endif()
  endforeach()
  add_library(meridian_${name} OBJECT ${M_SOURCES})
  target_include_directories(meridian_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>)
  target_include_directories(meridian_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_features(meridian_${name} PUBLIC cxx_std_20)
  set_target_properties(meridian_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  meridian_unity(meridian_${name})
  # A module (objects only) needs its dependencies' headers, not their objects: without this the
  # modules compile one after another in layer order, leaving a core idle at each module's end.
  set_target_properties(meridian_${name} PROPERTIES OPTIMIZE_DEPENDENCIES ON)
  target_link_libraries(meridian_${name} PUBLIC Eigen3::Eigen)
  foreach(dep IN LISTS M_DEPENDS)
    target_link_libraries(meridian_${name} PUBLIC meridian_${dep})
  endforeach()
  set_property(GLOBAL APPEND PROPERTY MERIDIAN_MODULES ${name})
  string(REPLACE ";" " " deps_text "${M_DEPENDS}")
  set_property(GLOBAL APPEND_STRING PROPERTY MERIDIAN_MODULE_TABLE "${name}:${deps_text}\n")
endfunction()

# core: units, errors, frames and rotations, statistics, the random generator.
meridian_module(core SOURCES core/units.cpp core/error.cpp core/frames.cpp core/statistics.cpp core/gaussian.cpp)
target_link_libraries(meridian_core PRIVATE fmt::fmt)
# io: atomic files, log formats (text, gzip, npy, binary), the bulk column loader, the log reader,
# the IMU record, the strict TOML reader (include/meridian/io/detail/, lent to the modules above).
meridian_module(io DEPENDS core
  SOURCES io/atomic_file.cpp io/stop_signals.cpp io/read_ahead.cpp io/input_file.cpp io/input_stream.cpp io/text_table.cpp io/binary_table.cpp io/column_load.cpp io/log_settings.cpp io/log.cpp
          io/text_list.cpp io/toml_reader.cpp io/text_width.cpp io/number_text.cpp io/array_source.cpp)
target_link_libraries(meridian_io PRIVATE fmt::fmt tomlplusplus::tomlplusplus ZLIB::ZLIB Threads::Threads
                                          $<BUILD_INTERFACE:FastFloat::fast_float>)
# geodesy: UTC epochs, IERS EOP, polar motion, deflection (Laplace), grid, reduction, calibration.
meridian_module(geodesy DEPENDS core io
  SOURCES geodesy/utc_epoch.cpp geodesy/eop.cpp geodesy/polar_motion.cpp geodesy/deflection.cpp geodesy/grid.cpp
          geodesy/reduction.cpp geodesy/reduction_request.cpp geodesy/calibration.cpp)
target_link_libraries(meridian_geodesy PRIVATE fmt::fmt tomlplusplus::tomlplusplus PkgConfig::ERFA PkgConfig::GEOGRAPHICLIB)
# Where the shipped data (data/eop) is found: $MERIDIAN_DATA_DIR, else share/meridian beside the
# binary (installed, or this build tree's copy made below), else the configured install prefix.
# No path of the source tree is compiled in.
target_compile_definitions(meridian_geodesy PRIVATE MERIDIAN_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/meridian")
file(COPY ${PROJECT_SOURCE_DIR}/data/ DESTINATION ${PROJECT_BINARY_DIR}/share/meridian)
# model: Earth, gyro (Eq. 1), schedules and presets, the noise model, scenarios.
meridian_module(model DEPENDS core io geodesy
  SOURCES model/earth.cpp model/gyro.cpp model/schedule.cpp model/noise_model.cpp
          model/scenario.cpp model/disturbance.cpp model/detail/noise_config.cpp model/detail/disturbance_config.cpp
          model/imu_errors.cpp model/imu_grade.cpp)
target_link_libraries(meridian_model PRIVATE fmt::fmt tomlplusplus::tomlplusplus)
# sim: exact simulation of a schedule or a carousel; the stochastic noise generator; the IMU simulators.
meridian_module(sim DEPENDS core io model
  SOURCES sim/simulate.cpp sim/disturbance_motion.cpp sim/carousel.cpp sim/stochastic_noise.cpp sim/imu_sim.cpp sim/imu_request.cpp sim/imu_sensor.cpp sim/sample_log.cpp
          sim/imu_motion.cpp)
target_link_libraries(meridian_sim PRIVATE fmt::fmt)
# estimate: the report's estimator and the exact variance of a linear estimator.
meridian_module(estimate DEPENDS core model
  SOURCES estimate/estimate.cpp estimate/least_squares.cpp estimate/single_axis_model.cpp)
target_link_libraries(meridian_estimate PRIVATE fmt::fmt)
# allan: NIST SP 1065 stability estimators, confidence intervals, IEEE 952 gyro fit.
meridian_module(allan DEPENDS core io
  SOURCES allan/allan_request.cpp allan/allan.cpp allan/oadev_fast.cpp allan/allan_stats.cpp allan/gyro_allan.cpp allan/allan_analysis.cpp
          allan/total_estimators.cpp allan/total_stats.cpp allan/multi_factor.cpp allan/streaming.cpp allan/spectral.cpp allan/edf_tables.cpp allan/edf.cpp)
target_link_libraries(meridian_allan PRIVATE fmt::fmt)
# solve: recorded logs to an azimuth (indexed schedules, carousel, strapdown).
meridian_module(solve DEPENDS core io geodesy model estimate
  SOURCES solve/single_axis.cpp solve/indexed_solver.cpp solve/carousel_solver.cpp solve/strapdown.cpp solve/solve_request.cpp solve/detail/solve_detail.cpp solve/detail/disturbance.cpp
          solve/alignment.cpp solve/alignment_kalman.cpp solve/alignment_live.cpp solve/online.cpp)
target_link_libraries(meridian_solve PRIVATE fmt::fmt)
# design: the report's budget e1..e5, the noise budget (noise-free means from the simulator), the
# whole error budget, runs, Monte Carlo, sweeps, design.
meridian_module(design DEPENDS core io model sim estimate
  SOURCES design/noise_budget.cpp design/budget.cpp design/error_budget.cpp design/gyrocompass.cpp design/montecarlo.cpp design/sweep.cpp
          design/reproduction.cpp design/design.cpp design/optimize.cpp design/requests.cpp)
target_link_libraries(meridian_design PRIVATE fmt::fmt tomlplusplus::tomlplusplus)
# report: presentation of every job's result: JSON text (keys carry units), tables, gnuplot plots
# (the one gnuplot launcher), sample logs. nlohmann_json is used privately (header-only, build
# interface only), so it is not part of the installed library's link line or package config.
meridian_module(report DEPENDS core io geodesy model sim estimate solve allan design
  SOURCES report/run_report.cpp report/solve_report.cpp report/solve_output.cpp report/noise_report.cpp report/geodesy_report.cpp
          report/allan_report.cpp report/allan_channels.cpp report/budget_sweep.cpp report/design_report.cpp report/reproduction_report.cpp report/plot.cpp report/output.cpp)
target_link_libraries(meridian_report PRIVATE fmt::fmt $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)

# The one library users link: every module's objects.
get_property(modules GLOBAL PROPERTY MERIDIAN_MODULES)
add_library(meridian)
add_library(meridian::meridian ALIAS meridian)
foreach(m IN LISTS modules)
  target_sources(meridian PRIVATE $<TARGET_OBJECTS:meridian_${m}>)
  target_link_libraries(meridian PRIVATE $<BUILD_INTERFACE:meridian_${m}>)
endforeach()
target_include_directories(meridian PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(meridian PUBLIC cxx_std_20)
target_link_libraries(meridian
  PUBLIC Eigen3::Eigen
  PRIVATE tomlplusplus::tomlplusplus fmt::fmt PkgConfig::ERFA PkgConfig::GEOGRAPHICLIB ZLIB::ZLIB Threads::Threads)
set_target_properties(meridian PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
                                          POSITION_INDEPENDENT_CODE ON)
get_property(module_table GLOBAL PROPERTY MERIDIAN_MODULE_TABLE)
file(WRITE ${PROJECT_BINARY_DIR}/meridian_modules.txt "${module_table}")
install(TARGETS meridian EXPORT meridianTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
