holistic_layer(learn holistic_init)
