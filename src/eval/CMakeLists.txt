# The real-data benchmark reads i3DB (learn) and runs init (init, through learn).
holistic_layer(eval holistic_learn)
# The benchmark runs scenes on std::thread workers.
if(TARGET holistic_eval)
  find_package(Threads REQUIRED)
  target_link_libraries(holistic_eval PUBLIC Threads::Threads)
endif()
