holistic_layer(init holistic_inference)
# The action detector's weights (human_init, action_detector.cc), written by
# `holistic train actions`.
holistic_embed_text(holistic_init action_mlp_json ${PROJECT_SOURCE_DIR}/data/action_mlp.json)
# Image sizes for the adapters (adapters.cc): JPEG and PNG headers are read directly;
# other formats through OpenCV's imgcodecs when it is installed.
find_package(OpenCV QUIET COMPONENTS core imgcodecs)
if(OpenCV_FOUND AND TARGET holistic_init)
  target_link_libraries(holistic_init PRIVATE ${OpenCV_LIBS})
  target_include_directories(holistic_init PRIVATE ${OpenCV_INCLUDE_DIRS})
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/adapters.cc PROPERTIES
                              COMPILE_DEFINITIONS HOLISTIC_HAVE_OPENCV=1)
endif()
