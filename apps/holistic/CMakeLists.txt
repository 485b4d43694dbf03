# The dispatcher plus one cmd_<name>.cc per subcommand (each registers itself).
file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cc)
add_executable(holistic main.cc ${command_sources})
# Each command links the layer it drives; targets that do not exist yet are skipped.
foreach(layer inference init learn eval render synth)
  if(TARGET holistic_${layer})
    target_link_libraries(holistic PRIVATE holistic_${layer})
  endif()
endforeach()
target_link_libraries(holistic PRIVATE CLI11::CLI11)
target_compile_definitions(holistic PRIVATE HOLISTIC_VERSION="${PROJECT_VERSION}")
set_target_properties(holistic PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
