# holistic_embed_json(<target> <symbol> <file> [ITEMS <array>] [DROP_ITEM <members...>]
#                     [DROP_TOP <members...>] [MLP_LAYERS <member>]): compiles <file> into <target> as
#   extern const unsigned char <symbol>[];  extern const std::size_t <symbol>_size;
# (the table as CBOR, read with nlohmann::json::from_cbor), so the shipped tables
# (categories, priors, action weights) travel inside the binary, a run never depends on
# the working directory, and no process lexes their text at start-up. DROP_TOP and
# DROP_ITEM leave out members no code reads; MLP_LAYERS writes a network's layers as plain
# arrays instead (<symbol>_layer_count, _layer_shapes, _layer_values; cmake/embed/embed_json.cc).
if(NOT TARGET holistic_embed_json_tool)
  add_executable(holistic_embed_json_tool ${CMAKE_CURRENT_LIST_DIR}/embed/embed_json.cc)
  target_link_libraries(holistic_embed_json_tool PRIVATE nlohmann_json::nlohmann_json)
  set_target_properties(holistic_embed_json_tool PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tools)
endif()

function(holistic_embed_json target symbol file)
  cmake_parse_arguments(EMBED "" "ITEMS;MLP_LAYERS" "DROP_TOP;DROP_ITEM" ${ARGN})
  set(out "${CMAKE_CURRENT_BINARY_DIR}/embedded_${symbol}.cc")
  set(options "")
  if(EMBED_DROP_TOP)
    string(REPLACE ";" "," top "${EMBED_DROP_TOP}")
    list(APPEND options --drop-top ${top})
  endif()
  if(EMBED_DROP_ITEM)
    string(REPLACE ";" "," item "${EMBED_DROP_ITEM}")
    list(APPEND options --items ${EMBED_ITEMS} --drop-item ${item})
  endif()
  if(EMBED_MLP_LAYERS)
    list(APPEND options --mlp-layers ${EMBED_MLP_LAYERS})
  endif()
  add_custom_command(
    OUTPUT "${out}"
    COMMAND holistic_embed_json_tool "${file}" "${out}" ${symbol} ${options}
    DEPENDS "${file}" holistic_embed_json_tool
    VERBATIM)
  target_sources(${target} PRIVATE "${out}")
endfunction()

# holistic_embed_category_rows(<target> <file>): compiles the category table <file> into
# <target> as the rows of src/scene/category_rows.h (cmake/embed/category_rows.cc), which
# CategoryTable::builtin() reads without decoding a document.
if(NOT TARGET holistic_category_rows_tool)
  add_executable(holistic_category_rows_tool ${CMAKE_CURRENT_LIST_DIR}/embed/category_rows.cc)
  target_link_libraries(holistic_category_rows_tool PRIVATE nlohmann_json::nlohmann_json)
  set_target_properties(holistic_category_rows_tool PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tools)
endif()

function(holistic_embed_category_rows target file)
  set(out "${CMAKE_CURRENT_BINARY_DIR}/embedded_category_rows.cc")
  add_custom_command(
    OUTPUT "${out}"
    COMMAND holistic_category_rows_tool "${file}" "${out}"
    DEPENDS "${file}" holistic_category_rows_tool
    VERBATIM)
  target_sources(${target} PRIVATE "${out}")
endfunction()
