add_library(holistic_scene skeleton.cc keypoints.cc categories.cc scene.cc io_json.cc
            io_read.cc io_write.cc)
target_link_libraries(holistic_scene PUBLIC holistic_geometry nlohmann_json::nlohmann_json)
holistic_embed_text(holistic_scene categories_json ${PROJECT_SOURCE_DIR}/data/categories.json)
