add_library(holistic_scene skeleton.cc keypoints.cc categories.cc scene.cc io_json.cc
            io_read.cc io_write.cc)
target_link_libraries(holistic_scene PUBLIC holistic_geometry nlohmann_json::nlohmann_json)
# As rows of plain data (scene/category_rows.h), without the fields that document the
# table's sources; holistic train priors reads the file itself.
holistic_embed_category_rows(holistic_scene ${PROJECT_SOURCE_DIR}/data/categories.json)
