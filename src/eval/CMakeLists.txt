holistic_layer(eval holistic_inference)
# The benchmark runs scenes on std::thread workers.
if(TARGET holistic_eval)
  find_package(Threads REQUIRED)
  target_link_libraries(holistic_eval PUBLIC Threads::Threads)
endif()
