# One static library per module; dependencies are explicit and point one way:
# core <- geometry <- {dem, fem} <- breakage <- screen <- coupling (with dem) <- protocols; analysis reads dem
# state;
# io (files, config) depends on the physics modules, never the reverse.
foreach(module core geometry dem fem breakage screen coupling protocols analysis io)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
