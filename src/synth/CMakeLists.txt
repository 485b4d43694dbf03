file(GLOB synth_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(holistic_synth ${synth_sources})
target_link_libraries(holistic_synth PUBLIC holistic_init)
