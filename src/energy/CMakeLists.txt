add_library(holistic_energy state.cc human_volume.cc term.cc support.cc collision.cc
            hoi_prior.cc hoi.cc object_2d.cc human_2d.cc prior.cc evidence.cc model.cc)
target_link_libraries(holistic_energy PUBLIC holistic_scene)
holistic_embed_json(holistic_energy hoi_priors_cbor ${PROJECT_SOURCE_DIR}/data/hoi_priors.json)
