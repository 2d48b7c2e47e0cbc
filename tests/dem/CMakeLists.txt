talus_add_test(test_dem SOURCES test_contact.cpp test_generation.cpp test_world.cpp test_contact_view.cpp test_split.cpp test_health.cpp
               test_membrane.cpp LIBS talus_dem talus_protocols)
talus_add_test(test_dem_physics SOURCES test_physics.cpp LIBS talus_dem talus_protocols talus_analysis LABEL integration)
