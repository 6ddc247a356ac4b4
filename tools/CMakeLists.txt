# The thin CLI: one subcommand per job, each in its own cmd_*.cpp, registered in meridian.cpp.
add_executable(meridian_cli
  meridian.cpp cli_checks.cpp progress.cpp
  cmd_demo.cpp
  cmd_simulate.cpp
  cmd_reproduce.cpp
  cmd_design.cpp
  cmd_budget.cpp cmd_montecarlo.cpp
  cmd_eop.cpp cmd_reduce.cpp cmd_calibrate.cpp reduction_options.cpp
  cmd_allan.cpp
  cmd_solve.cpp cmd_simulate_imu.cpp
  cmd_completion.cpp
)
set_target_properties(meridian_cli PROPERTIES OUTPUT_NAME meridian)
target_link_libraries(meridian_cli PRIVATE meridian::meridian CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
install(TARGETS meridian_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
