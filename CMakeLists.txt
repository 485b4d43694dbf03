cmake_minimum_required(VERSION 3.25)
project(holistic VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# Position-independent code, so that the layers link into the image module (a shared
# object, apps/holistic/image_module.h) as well as into the executables; without
# semantic interposition the compiler inlines and calls directly as it would for -fPIE.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-fno-semantic-interposition)

option(HOLISTIC_BUILD_TESTS "Build GoogleTest suites" ON)
option(HOLISTIC_BUILD_BENCH "Build Google Benchmark binaries" ON)
set(HOLISTIC_BUILD_PYTHON AUTO CACHE STRING
    "Build the Python package (python/, docs/python.md): ON, OFF, or AUTO (when pybind11 and the Python headers are found)")
set_property(CACHE HOLISTIC_BUILD_PYTHON PROPERTY STRINGS AUTO ON OFF)
include(GNUInstallDirs)
# libFuzzer targets for every reader (fuzz/, `make fuzz`, docs/reliability.md): clang only;
# everything is compiled with the fuzzer's coverage and ASan + UBSan.
option(HOLISTIC_FUZZ "Build the libFuzzer targets (clang)" OFF)
# ASan + UBSan or TSan over the whole build (`make sanitize`, docs/reliability.md).
set(HOLISTIC_SANITIZE "" CACHE STRING "address (ASan + UBSan), thread (TSan) or empty")

if(HOLISTIC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HOLISTIC_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
elseif(HOLISTIC_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
elseif(HOLISTIC_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(NOT HOLISTIC_SANITIZE STREQUAL "")
  message(FATAL_ERROR "HOLISTIC_SANITIZE must be address, thread or empty")
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)

include(cmake/EmbedData.cmake)
include(cmake/Layer.cmake)

# One library per layer; a layer links only the layers below it. A fuzz build needs
# only the layers the readers live in (fuzz/CMakeLists.txt).
set(layers src/geometry src/scene src/energy src/inference src/init src/learn
           src/eval src/render src/synth src/batch apps/holistic python)
if(HOLISTIC_FUZZ)
  set(layers src/geometry src/scene)
endif()
foreach(layer ${layers})
  if(EXISTS ${PROJECT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
add_subdirectory(fuzz)

include(cmake/Install.cmake)

if(HOLISTIC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(HOLISTIC_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
