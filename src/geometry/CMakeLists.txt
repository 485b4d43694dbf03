add_library(holistic_geometry types.cc polygon.cc box.cc camera.cc)
target_include_directories(holistic_geometry PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/holistic>)
target_link_libraries(holistic_geometry PUBLIC Eigen3::Eigen)
