holistic_layer(render holistic_init)
if(TARGET holistic_render)
  # OpenCV draws the pictures (core, imgproc: not its codecs, whose dependencies were
  # 120 shared libraries); libpng and libjpeg read photos and write PNGs (image_io.h);
  # tinygltf (Debian ships it as a shared library, so no TINYGLTF_IMPLEMENTATION unit
  # here) writes and reads back the glb.
  find_package(OpenCV REQUIRED COMPONENTS core imgproc)
  find_package(PNG REQUIRED)
  find_package(JPEG REQUIRED)
  find_package(TinyGLTF REQUIRED)
  target_include_directories(holistic_render PUBLIC ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(holistic_render PUBLIC opencv_core opencv_imgproc TinyGLTF::TinyGLTF
                        PRIVATE PNG::PNG JPEG::JPEG)
  # Where viewer.html's three.js bundle is looked for when HOLISTIC_WEB_DIR is not set
  # (scripts/install-web-deps builds it there).
  target_compile_definitions(holistic_render PRIVATE
    HOLISTIC_DEFAULT_WEB_DIR="${PROJECT_SOURCE_DIR}/web")
endif()
