# A program of your own against an installed Meridian:
#   cmake -S examples/cpp -B build/example -DCMAKE_PREFIX_PATH=/opt/meridian && cmake --build build/example
#   build/example/example examples/cpp/four-position-45n.toml
#   build/example/live 100
cmake_minimum_required(VERSION 3.25)
project(meridian_example LANGUAGES CXX)
find_package(meridian REQUIRED)
add_executable(example example.cpp)
target_link_libraries(example PRIVATE meridian::meridian)
# The live solver: a strapdown IMU fed one second at a time (build/example/live [TARGET_ARCSEC]).
add_executable(live live.cpp)
target_link_libraries(live PRIVATE meridian::meridian)
