talus_add_test(test_fem SOURCES test_mesh.cpp test_patch.cpp test_closed_forms.cpp test_branchless.cpp LIBS talus_fem)
