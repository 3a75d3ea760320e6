# `smear diff` driven through the real binary on EXRs the tests write.
smear_add_test(NAME diff_cli_test SOURCES diff_cli_test.cpp LIBS smear_image nlohmann_json::nlohmann_json PkgConfig::OIIO)
add_dependencies(diff_cli_test smear)
