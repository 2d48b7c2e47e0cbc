add_library(talus_io STATIC units.cpp toml_reader.cpp case_config.cpp files.cpp history_writer.cpp
                            vtk_writer.cpp vtk_xml.cpp results.cpp fea_spec.cpp lab_tests.cpp checkpoint.cpp sweep_config.cpp
                            sweep_aggregate.cpp)
target_link_libraries(talus_io PUBLIC talus_core talus_geometry talus_protocols talus_analysis talus_breakage
                                      tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json fmt::fmt ZLIB::ZLIB)
