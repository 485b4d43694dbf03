# holistic_embed_text(<target> <symbol> <file>): compiles <file> into <target> as
#   extern const char* const <symbol>;  (a NUL-terminated copy of the file)
# so the shipped tables (categories, priors) travel inside the binary and a run never
# depends on the working directory.
function(holistic_embed_text target symbol file)
  set(out "${CMAKE_CURRENT_BINARY_DIR}/embedded_${symbol}.cc")
  add_custom_command(
    OUTPUT "${out}"
    COMMAND ${CMAKE_COMMAND} -DIN=${file} -DOUT=${out} -DSYMBOL=${symbol}
            -P "${PROJECT_SOURCE_DIR}/cmake/EmbedFile.cmake"
    DEPENDS "${file}" "${PROJECT_SOURCE_DIR}/cmake/EmbedFile.cmake"
    VERBATIM)
  target_sources(${target} PRIVATE "${out}")
endfunction()
