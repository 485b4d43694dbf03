# The batch runner (batch.h): inputs and their names, threads, resume, summary.json.
holistic_layer(batch holistic_init)
if(TARGET holistic_batch)
  find_package(Threads REQUIRED)
  target_link_libraries(holistic_batch PUBLIC Threads::Threads)
endif()
