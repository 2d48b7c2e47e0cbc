talus_add_test(test_analysis SOURCES test_grading.cpp test_breakage_factors.cpp test_rothenburg.cpp
               LIBS talus_analysis talus_protocols)
talus_add_test(test_sample SOURCES test_sample.cpp LIBS talus_analysis talus_protocols LABEL unit)
talus_add_test(test_repeat_statistics SOURCES test_repeat_statistics.cpp LIBS talus_analysis LABEL unit)
talus_add_test(test_particle_motion SOURCES test_particle_motion.cpp LIBS talus_analysis LABEL unit)
