add_library(holistic_scene skeleton.cc keypoints.cc categories.cc scene.cc io_json.cc
            io_read.cc io_write.cc)
target_link_libraries(holistic_scene PUBLIC holistic_geometry nlohmann_json::nlohmann_json)
# Without the fields that document the table's sources (a third of its text), which
# every process would otherwise parse at start-up; holistic train priors reads the file.
holistic_embed_json(holistic_scene categories_cbor ${PROJECT_SOURCE_DIR}/data/categories.json
                    DROP_TOP description provenance
                    ITEMS categories DROP_ITEM size_from support_prior_from seat_height_from notes)
