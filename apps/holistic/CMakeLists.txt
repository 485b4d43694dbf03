add_executable(holistic main.cc cmd_infer.cc cmd_validate.cc)
target_link_libraries(holistic PRIVATE holistic_inference CLI11::CLI11)
target_compile_definitions(holistic PRIVATE HOLISTIC_VERSION="${PROJECT_VERSION}")
set_target_properties(holistic PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
