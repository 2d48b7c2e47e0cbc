add_library(talus_core INTERFACE)
target_include_directories(talus_core INTERFACE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(talus_core INTERFACE talus_options)
target_compile_definitions(talus_core INTERFACE TALUS_VERSION="${PROJECT_VERSION}")
