# The tutorial's program (docs/tutorial.md shows examples/cpp/first_closed_loop.cc whole) flies
# the paper's point-to-point case and exits 0 only if it settles and estimates the mass.
if(TARGET example_first_closed_loop)
  add_test(NAME examples_first_closed_loop COMMAND example_first_closed_loop
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()
