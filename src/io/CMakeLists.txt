add_library(talus_io STATIC units.cpp toml_reader.cpp)
target_link_libraries(talus_io PUBLIC talus_core talus_geometry tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json fmt::fmt)
