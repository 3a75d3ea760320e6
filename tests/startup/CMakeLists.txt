# What `smear` loads at start: OpenImageIO only when a file needs it.
smear_add_test(NAME startup_test SOURCES startup_test.cpp LIBS smear_image LABELS startup)
add_dependencies(startup_test smear smear_oiio_plugin)
