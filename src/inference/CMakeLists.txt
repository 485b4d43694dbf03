add_library(holistic_inference options.cc moves.cc sampler.cc relations.cc contact.cc convert.cc infer.cc)
target_link_libraries(holistic_inference PUBLIC holistic_energy)
