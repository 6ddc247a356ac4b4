# A program of your own against an installed Meridian:
#   cmake -S examples/cpp -B build/example -DCMAKE_PREFIX_PATH=/opt/meridian && cmake --build build/example
#   build/example/example examples/cpp/four-position-45n.toml
cmake_minimum_required(VERSION 3.25)
project(meridian_example LANGUAGES CXX)
find_package(meridian REQUIRED)
add_executable(example example.cpp)
target_link_libraries(example PRIVATE meridian::meridian)
