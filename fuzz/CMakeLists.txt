# Fuzz targets (docs/reliability.md). holistic_fuzz_targets holds the readers' drivers:
# in an ordinary build on holistic_init (tests/fuzz_test.cc replays the kept regression
# inputs through it); with -DHOLISTIC_FUZZ=ON (clang, everything compiled with
# -fsanitize=fuzzer-no-link,address,undefined) only the layers the readers live in are
# built, the readers' own sources are compiled in here, and each reader gets a libFuzzer
# binary fuzz_<reader> in the build's fuzz/ folder.
if(NOT HOLISTIC_FUZZ)
  add_library(holistic_fuzz_targets targets.cc)
  target_link_libraries(holistic_fuzz_targets PUBLIC holistic_init)
  target_include_directories(holistic_fuzz_targets PUBLIC ${PROJECT_SOURCE_DIR})
  return()
endif()

add_library(holistic_fuzz_targets targets.cc ${PROJECT_SOURCE_DIR}/src/inference/options.cc
            ${PROJECT_SOURCE_DIR}/src/init/adapters.cc ${PROJECT_SOURCE_DIR}/src/init/adapters_datasets.cc)
target_link_libraries(holistic_fuzz_targets PUBLIC holistic_scene)
target_include_directories(holistic_fuzz_targets PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)

set(HOLISTIC_FUZZ_READERS scene_document infer_config total3d_detections openpose coco
    sunrgbd_label sunrgbd_calib matrix_text)
add_custom_target(holistic_fuzzers)
foreach(reader ${HOLISTIC_FUZZ_READERS})
  add_executable(fuzz_${reader} fuzz_entry.cc)
  target_compile_definitions(fuzz_${reader} PRIVATE HOLISTIC_FUZZ_READER=${reader})
  target_link_libraries(fuzz_${reader} PRIVATE holistic_fuzz_targets)
  target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${reader} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  add_dependencies(holistic_fuzzers fuzz_${reader})
endforeach()
