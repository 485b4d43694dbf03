# holistic_layer(<name> <public deps...>): a layer library from every .cc in its folder,
# created only once the folder has sources (so layers can land one at a time).
function(holistic_layer name)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
  if(NOT sources)
    return()
  endif()
  add_library(holistic_${name} ${sources})
  target_link_libraries(holistic_${name} PUBLIC ${ARGN})
endfunction()
