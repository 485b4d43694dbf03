# The dispatcher plus one cmd_<name>.cc per subcommand (each registers itself).
file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cc)
# What infer, run and batch do to one input (pipeline.h) and the image module's loader:
# a library of their own, so that the Python binding (python/) runs exactly the tool's code.
add_library(holistic_pipeline STATIC pipeline.cc image_module.cc photo_detector.cc)
# Where photo/detect.mjs is looked for when HOLISTIC_PHOTO_DIR is not set (photo_detector.h).
set_source_files_properties(photo_detector.cc PROPERTIES COMPILE_DEFINITIONS
                            HOLISTIC_DEFAULT_PHOTO_DIR="${PROJECT_SOURCE_DIR}/photo")
target_include_directories(holistic_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(holistic_pipeline PUBLIC holistic_init holistic_batch CLI11::CLI11 ${CMAKE_DL_LIBS})
target_compile_definitions(holistic_pipeline PRIVATE HOLISTIC_VERSION="${PROJECT_VERSION}")
add_executable(holistic main.cc ${command_sources})
target_link_libraries(holistic PRIVATE holistic_pipeline)
# Each command links the layer it drives; targets that do not exist yet are skipped.
# The render layer (OpenCV, tinygltf) is not among them: it is the image module below,
# loaded with dlopen by the commands that draw or read pictures (image_module.h).
foreach(layer inference init learn eval synth batch)
  if(TARGET holistic_${layer})
    target_link_libraries(holistic PRIVATE holistic_${layer})
  endif()
endforeach()
target_link_libraries(holistic PRIVATE CLI11::CLI11 ${CMAKE_DL_LIBS})
target_compile_definitions(holistic PRIVATE HOLISTIC_VERSION="${PROJECT_VERSION}")
# The C++ runtime linked in: loading libstdc++.so (its symbols and relocations) was a
# third of what start-up had left once OpenCV was gone (docs/benchmark.md, "Speed").
# Nothing C++ crosses into the image module, which has its own.
target_link_options(holistic PRIVATE -static-libstdc++ -static-libgcc)
set_target_properties(holistic PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# holistic-images.so: the render layer and OpenCV behind a C boundary. Its copies of the
# lower layers' symbols stay local (--exclude-libs), so nothing binds across.
if(TARGET holistic_render)
  add_library(holistic_images MODULE image_module_entry.cc)
  target_link_libraries(holistic_images PRIVATE holistic_render)
  target_link_options(holistic_images PRIVATE -Wl,--exclude-libs,ALL -Wl,-z,defs)
  set_target_properties(holistic_images PROPERTIES PREFIX "" OUTPUT_NAME holistic-images
                        LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
  add_dependencies(holistic holistic_images)
endif()
