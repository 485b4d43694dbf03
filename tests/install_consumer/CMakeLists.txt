# A C++ user of an installed holistic (tests/install_test.cmake builds it against a
# temporary prefix): find_package, link, read a scene document.
cmake_minimum_required(VERSION 3.25)
project(holistic_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(holistic 0.1 REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE holistic::holistic)
