# ctest: `cmake --install` into a temporary prefix, then a consumer project configured
# against it with find_package(holistic), built and run on the demo scene.
#   cmake -DBUILD=<build dir> -DSOURCE=<source dir> -DWORK=<scratch dir> -P install_test.cmake
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
function(run)
  execute_process(COMMAND ${ARGV} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGV}\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()
run(${CMAKE_COMMAND} --install ${BUILD} --prefix ${WORK}/prefix)
foreach(f lib/cmake/holistic/holisticConfig.cmake include/holistic/scene/io.h bin/holistic lib/holistic-images.so)
  if(NOT EXISTS ${WORK}/prefix/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
set(sanitize "")
if(SANITIZE_FLAGS)  # the installed libraries are instrumented (make sanitize)
  set(sanitize -DCMAKE_CXX_FLAGS=${SANITIZE_FLAGS} -DCMAKE_EXE_LINKER_FLAGS=${SANITIZE_FLAGS})
endif()
run(${CMAKE_COMMAND} -S ${SOURCE}/tests/install_consumer -B ${WORK}/consumer -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${WORK}/prefix ${sanitize})
run(${CMAKE_COMMAND} --build ${WORK}/consumer)
run(${WORK}/consumer/consumer ${SOURCE}/examples/demo/truth.json)
message(STATUS "consumer: ${last_output}")
if(NOT last_output MATCHES "^objects [1-9][0-9]* humans [0-9]+\n.* category [0-9]+ corner0 ")
  message(FATAL_ERROR "unexpected consumer output: ${last_output}")
endif()
# The installed tool finds its image module at ../lib/.
run(${WORK}/prefix/bin/holistic render ${SOURCE}/examples/demo/truth.json -o ${WORK}/render -q)
if(NOT EXISTS ${WORK}/render/topdown.png)
  message(FATAL_ERROR "the installed tool drew no topdown.png")
endif()
# The installed Python package, when it is built (-DPYTHON=<interpreter>): it imports
# from the prefix and finds the installed image module.
if(PYTHON)
  set(ENV{PYTHONPATH} ${WORK}/prefix/lib/python3/dist-packages)
  set(ENV{HOLISTIC_IMAGES_MODULE} "")
  file(WRITE ${WORK}/check.py
       "import os\nimport holistic\n"
       "holistic.render('${SOURCE}/examples/demo/truth.json', '${WORK}/pyrender')\n"
       "assert os.environ['HOLISTIC_IMAGES_MODULE'].startswith('${WORK}/prefix/lib/')\n"
       "print(holistic.__file__)\n")
  run(${PYTHON} ${WORK}/check.py)
  if(NOT last_output MATCHES "^${WORK}/prefix/lib/python3/dist-packages/holistic/__init__.py")
    message(FATAL_ERROR "holistic imported from elsewhere: ${last_output}")
  endif()
  if(NOT EXISTS ${WORK}/pyrender/topdown.png)
    message(FATAL_ERROR "the installed Python package drew no topdown.png")
  endif()
endif()
file(REMOVE_RECURSE ${WORK})
