# The Python package `meridian` (docs/python.md): the pybind11 extension meridian._meridian over
# meridian::meridian, laid out in <build>/python/meridian beside the package's pure-Python modules,
# so that PYTHONPATH=<build>/python imports it. setup.py drives this same build for pip.
pybind11_add_module(_meridian MODULE NO_EXTRAS  # no LTO: the glue is thin, the link stays quick
  src/module.cpp src/allan.cpp src/gyrocompass.cpp src/solve.cpp src/simulate_imu.cpp src/online.cpp
  src/geodesy.cpp)
target_link_libraries(_meridian PRIVATE meridian::meridian fmt::fmt)
meridian_unity(_meridian)  # pybind11 parsed once, not six times (docs/performance.md, build time)
set(MERIDIAN_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/meridian)
set_target_properties(_meridian PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${MERIDIAN_PYTHON_PACKAGE_DIR})

# Pure-Python modules, stubs and the shipped data (EOP extracts) copied beside the extension on
# every build, so edits reach the build tree.
file(GLOB MERIDIAN_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/meridian/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/meridian/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/meridian/py.typed)
set(MERIDIAN_PY_COPIES)
foreach(f IN LISTS MERIDIAN_PY_SOURCES)
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${MERIDIAN_PYTHON_PACKAGE_DIR}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${MERIDIAN_PYTHON_PACKAGE_DIR}/${name}
    DEPENDS ${f} VERBATIM)
  list(APPEND MERIDIAN_PY_COPIES ${MERIDIAN_PYTHON_PACKAGE_DIR}/${name})
endforeach()
# The allantools-compatible subpackage (meridian.allantools: one module per allantools module).
file(GLOB MERIDIAN_PY_ALLANTOOLS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/meridian/allantools/*.py)
foreach(f IN LISTS MERIDIAN_PY_ALLANTOOLS)
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${MERIDIAN_PYTHON_PACKAGE_DIR}/allantools/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${MERIDIAN_PYTHON_PACKAGE_DIR}/allantools/${name}
    DEPENDS ${f} VERBATIM)
  list(APPEND MERIDIAN_PY_COPIES ${MERIDIAN_PYTHON_PACKAGE_DIR}/allantools/${name})
endforeach()
add_custom_target(meridian_python_files ALL DEPENDS ${MERIDIAN_PY_COPIES})
add_dependencies(_meridian meridian_python_files)
file(COPY ${PROJECT_SOURCE_DIR}/data/ DESTINATION ${MERIDIAN_PYTHON_PACKAGE_DIR}/data)
