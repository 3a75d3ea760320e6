# Render property tests: tiny scenes built in code, each checked against an
# analytic or statistical expectation (see the comments beside each tolerance).
smear_add_test(NAME render_properties_test SOURCES render_properties_test.cpp LIBS smear_render
  LABELS render)

# The image regression suite: scenes rendered and compared with
# reference_images/ (README.md here).
add_subdirectory(cases)
