# The screen against the full analysis (the contract between them: screened checks give analyse()'s
# decision), its levels' bounds, and the patch hints against the plain placement.
talus_add_test(test_screen SOURCES test_screen.cpp test_statics.cpp test_contacts.cpp test_patch_hint.cpp test_bounds.cpp LIBS talus_screen)
