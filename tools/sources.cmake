# The commands' sources, without main (meridian.cpp): the tool and the CLI fuzzer (fuzz/) build them.
set(MERIDIAN_COMMAND_SOURCES
  options.cpp cmd_demo.cpp cmd_simulate.cpp cmd_reproduce.cpp cmd_design.cpp cmd_budget.cpp cmd_montecarlo.cpp
  cmd_eop.cpp cmd_reduce.cpp cmd_calibrate.cpp cmd_allan.cpp cmd_solve.cpp cmd_simulate_imu.cpp cmd_docs.cpp)
list(TRANSFORM MERIDIAN_COMMAND_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/tools/)
