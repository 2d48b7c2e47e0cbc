file(GLOB TALUS_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(talus ${TALUS_APP_SOURCES})
target_link_libraries(talus PRIVATE talus_core talus_geometry CLI11::CLI11 fmt::fmt talus_options)
