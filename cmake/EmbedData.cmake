# holistic_embed_text(<target> <symbol> <file>): compiles <file> into <target> as
#   extern const char* const <symbol>;  (a NUL-terminated copy of the file)
# so the shipped tables (categories, priors) travel inside the binary and a run never
# depends on the working directory.
function(holistic_embed_text target symbol file)
  # Optional: ITEMS <array> DROP_ITEM <members...> DROP_TOP <members...> (EmbedFile.cmake).
  cmake_parse_arguments(EMBED "" "ITEMS" "DROP_TOP;DROP_ITEM" ${ARGN})
  set(out "${CMAKE_CURRENT_BINARY_DIR}/embedded_${symbol}.cc")
  set(drop "")
  if(EMBED_DROP_TOP)
    string(REPLACE ";" "," top "${EMBED_DROP_TOP}")
    list(APPEND drop -DDROP_TOP=${top})
  endif()
  if(EMBED_DROP_ITEM)
    string(REPLACE ";" "," item "${EMBED_DROP_ITEM}")
    list(APPEND drop -DDROP_ITEM=${item} -DITEMS=${EMBED_ITEMS})
  endif()
  add_custom_command(
    OUTPUT "${out}"
    COMMAND ${CMAKE_COMMAND} -DIN=${file} -DOUT=${out} -DSYMBOL=${symbol} ${drop}
            -P "${PROJECT_SOURCE_DIR}/cmake/EmbedFile.cmake"
    DEPENDS "${file}" "${PROJECT_SOURCE_DIR}/cmake/EmbedFile.cmake"
    VERBATIM)
  target_sources(${target} PRIVATE "${out}")
endfunction()
