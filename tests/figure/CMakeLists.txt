# `smear figure` driven through the real binary on the scenes in scenes/.
smear_add_test(NAME figure_cli_test SOURCES figure_cli_test.cpp LIBS smear_util)
add_dependencies(figure_cli_test smear)
