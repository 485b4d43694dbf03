# Google Benchmark binaries, one per area: bench/<name>_bench.cc links holistic_<layer>
# and the synth builder (the benchmarks build their scenes with it).
function(holistic_bench name layer)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}_bench.cc AND TARGET holistic_${layer})
    add_executable(${name}_bench ${name}_bench.cc)
    target_link_libraries(${name}_bench PRIVATE holistic_${layer} holistic_synth benchmark::benchmark_main)
  endif()
endfunction()

holistic_bench(inference inference)
holistic_bench(init init)
holistic_bench(render render)

# Whole `holistic` processes, start-up included (issue 11).
if(TARGET holistic AND TARGET holistic_synth)
  add_executable(process_bench process_bench.cc)
  target_link_libraries(process_bench PRIVATE holistic_synth benchmark::benchmark_main)
  target_compile_definitions(process_bench PRIVATE HOLISTIC_BIN="$<TARGET_FILE:holistic>"
                             HOLISTIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(process_bench holistic)
endif()
