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
