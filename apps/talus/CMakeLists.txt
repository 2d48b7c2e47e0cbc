file(GLOB TALUS_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(talus ${TALUS_APP_SOURCES})
target_link_libraries(talus PRIVATE talus_core talus_geometry talus_dem talus_protocols talus_analysis talus_io talus_fem talus_breakage
                                    CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json talus_options)
target_compile_definitions(talus PRIVATE TALUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
install(TARGETS talus RUNTIME DESTINATION bin)
