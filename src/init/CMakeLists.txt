holistic_layer(init holistic_inference)
# The action detector's weights (human_init, action_detector.cc), written by
# `holistic train actions`.
holistic_embed_json(holistic_init action_mlp_cbor ${PROJECT_SOURCE_DIR}/data/action_mlp.json
                    MLP_LAYERS layers)
# Image sizes for the adapters (adapters.cc): JPEG and PNG headers are read directly;
# other formats through a reader the application sets (set_image_size_fallback), so
# that init links no image codec.
