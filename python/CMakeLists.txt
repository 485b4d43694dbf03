# The Python package `holistic` (docs/python.md): the pure-Python files of
# python/holistic/ and the pybind11 extension _holistic, assembled in
# <build>/python/holistic/ so that PYTHONPATH=<build>/python imports it without pip.
# A layer above every library and beside the tool: it links the tool's pipeline library
# (apps/holistic/pipeline.h) so that its results are the tool's, byte for byte.
if(HOLISTIC_BUILD_PYTHON STREQUAL "OFF")
  return()
endif()
set(python_required "")
if(HOLISTIC_BUILD_PYTHON STREQUAL "ON")
  set(python_required REQUIRED)
endif()

# Debian's interpreter, whose numpy and dask the package uses, unless one is named
# (-DPython_EXECUTABLE=...): a python3 earlier on PATH (pyenv, a venv) may lack them.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.9 COMPONENTS Interpreter Development.Module ${python_required})
if(Python_FOUND)
  find_package(pybind11 2.6 CONFIG ${python_required})
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "holistic: the Python package is not built (needs python3-dev and pybind11-dev; "
                 "scripts/install-deps installs them)")
  return()
endif()
if(NOT TARGET holistic_pipeline)
  message(STATUS "holistic: the Python package needs the tool's pipeline library; not built")
  return()
endif()

set(HOLISTIC_PYTHON_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "")
set(HOLISTIC_PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE INTERNAL "the interpreter the package is built for")
# NO_EXTRAS: no link-time optimisation; the code that matters is in the static layer
# libraries, compiled without it, and LTO only lengthened the link.
pybind11_add_module(_holistic MODULE NO_EXTRAS src/module.cc src/scene.cc src/pipeline.cc src/batch.cc)
target_link_libraries(_holistic PRIVATE holistic_pipeline holistic_eval)
# The layers' symbols stay the module's own (as in the image module), so nothing else
# loaded into the interpreter binds to them or they to it.
target_link_options(_holistic PRIVATE -Wl,--exclude-libs,ALL)
set_target_properties(_holistic PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${HOLISTIC_PYTHON_DIR}/holistic)

file(GLOB package_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/holistic/*.py)
set(package_copies "")
foreach(src ${package_sources})
  get_filename_component(file ${src} NAME)
  set(copy ${HOLISTIC_PYTHON_DIR}/holistic/${file})
  add_custom_command(OUTPUT ${copy} COMMAND ${CMAKE_COMMAND} -E copy ${src} ${copy} DEPENDS ${src} VERBATIM)
  list(APPEND package_copies ${copy})
endforeach()
# `make python` (the Makefile) builds this; ALL so that a plain build has it too.
add_custom_target(holistic_python ALL DEPENDS _holistic ${package_copies})
if(TARGET holistic_images)
  add_dependencies(holistic_python holistic_images)
endif()
if(TARGET holistic)
  add_dependencies(holistic_python holistic)
endif()

# Installed beside the C++ libraries: <prefix>/lib/python3/dist-packages/holistic
# (Debian's layout for site packages; docs/python.md).
install(FILES ${package_sources} DESTINATION lib/python3/dist-packages/holistic
        COMPONENT python)
install(TARGETS _holistic LIBRARY DESTINATION lib/python3/dist-packages/holistic
        COMPONENT python)
