# One GoogleTest binary per module: tests/<module>_test.cc links holistic_<module>.
# Tests that read ../shared skip with a message when it is absent.
set(HOLISTIC_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "shared data folder")
include(GoogleTest)

add_library(holistic_test_support INTERFACE)
target_include_directories(holistic_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(holistic_test_support INTERFACE
  HOLISTIC_SHARED_DIR="${HOLISTIC_SHARED_DIR}"
  HOLISTIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# holistic_named_test(<file stem> <module> [extra libraries]): tests/<stem>_test.cc
# linking holistic_<module>. Tests may build their scenes with higher layers (e.g. the
# synth builder), never the other way round.
function(holistic_named_test stem module)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stem}_test.cc AND TARGET holistic_${module})
    add_executable(${stem}_test ${stem}_test.cc)
    target_link_libraries(${stem}_test PRIVATE holistic_${module} ${ARGN} holistic_test_support
                          GTest::gtest_main)
    gtest_discover_tests(${stem}_test DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# holistic_test(<module> [extra libraries]): the module's own test file.
function(holistic_test module)
  holistic_named_test(${module} ${module} ${ARGN})
endfunction()

holistic_test(geometry)
holistic_named_test(geometry_camera geometry)
holistic_test(scene)
holistic_test(energy)
holistic_test(inference holistic_synth)
holistic_test(init holistic_synth holistic_eval)
holistic_named_test(init_pose init holistic_synth)
holistic_named_test(init_adapters init)
holistic_named_test(init_wall init holistic_synth)
# The tests read and write pictures with OpenCV's codecs too, to hold image_io.h to them.
find_package(OpenCV QUIET COMPONENTS imgcodecs)
holistic_named_test(init_manhattan init holistic_render opencv_imgcodecs)
holistic_test(learn holistic_synth)
holistic_named_test(learn_priors learn)
holistic_test(eval holistic_synth)
holistic_named_test(real_bench eval)
holistic_test(render holistic_synth opencv_imgcodecs)
holistic_test(synth holistic_eval)
holistic_named_test(synth_world synth holistic_eval)
# The sampler's fast paths (memos, caches, written-out kernels) against the plain code.
holistic_named_test(fast_paths inference holistic_synth)
holistic_named_test(inference_contact inference holistic_synth)

# The tool itself, run as a process.
if(TARGET holistic)
  add_executable(apps_test apps_test.cc)
  target_link_libraries(apps_test PRIVATE holistic_test_support nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(apps_test PRIVATE HOLISTIC_BIN="$<TARGET_FILE:holistic>")
  add_dependencies(apps_test holistic)
  gtest_discover_tests(apps_test DISCOVERY_TIMEOUT 60)
endif()

# The batch runner: its planning as a library, the command as a process.
if(TARGET holistic AND TARGET holistic_batch)
  holistic_test(batch)
  target_compile_definitions(batch_test PRIVATE HOLISTIC_BIN="$<TARGET_FILE:holistic>")
  add_dependencies(batch_test holistic)
endif()

# `make install` and the CMake package: a consumer built against a temporary prefix.
if(TARGET holistic)
  set(install_python "")
  if(TARGET _holistic)
    set(install_python -DPYTHON=${HOLISTIC_PYTHON_EXECUTABLE})
  endif()
  # A sanitizer build installs instrumented libraries: the consumer needs the same runtime.
  set(install_sanitize "")
  if(HOLISTIC_SANITIZE STREQUAL "address")
    set(install_sanitize "-DSANITIZE_FLAGS=-fsanitize=address,undefined")
  elseif(HOLISTIC_SANITIZE STREQUAL "thread")
    set(install_sanitize "-DSANITIZE_FLAGS=-fsanitize=thread")
  endif()
  add_test(NAME install_find_package
           COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR} ${install_python}
                   ${install_sanitize}
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install_test -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
  set_tests_properties(install_find_package PROPERTIES TIMEOUT 600)
endif()

# The Python package (python/), when it is built: tests/python_*_test.py with unittest.
if(TARGET _holistic)
  foreach(stem python_api python_dask)
    add_test(NAME ${stem} COMMAND ${HOLISTIC_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/${stem}_test.py -v)
    set_tests_properties(${stem} PROPERTIES TIMEOUT 600 ENVIRONMENT
      "PYTHONPATH=${HOLISTIC_PYTHON_DIR};HOLISTIC_BIN=$<TARGET_FILE:holistic>;HOLISTIC_SOURCE_DIR=${PROJECT_SOURCE_DIR};HOLISTIC_SHARED_DIR=${HOLISTIC_SHARED_DIR}")
  endforeach()
endif()

# The fuzz targets' readers on the kept seeds and regression inputs (fuzz/, docs/reliability.md).
if(TARGET holistic_fuzz_targets)
  add_executable(fuzz_test fuzz_test.cc)
  target_link_libraries(fuzz_test PRIVATE holistic_fuzz_targets holistic_test_support GTest::gtest_main)
  gtest_discover_tests(fuzz_test DISCOVERY_TIMEOUT 60)
endif()

# The photo detectors' own tests (photo/*.test.mjs, Node's test runner), when
# `make photo-deps` has installed their packages; skipped with a message otherwise.
find_program(HOLISTIC_NODE_EXECUTABLE node)
if(HOLISTIC_NODE_EXECUTABLE)
  add_test(NAME photo_node_tests
           COMMAND bash -c "scripts/install-photo-deps --check > /dev/null 2>&1 || { echo 'photo detectors not installed (run: make photo-deps); skipping'; exit 77; }; exec '${HOLISTIC_NODE_EXECUTABLE}' --test photo/"
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(photo_node_tests PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()
