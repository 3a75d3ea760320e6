# `smear render` over sequences: ranges, chunks, resume, signals, progress,
# statistics, PNGs and the preview movie, through the real binary.
smear_add_test(NAME sequence_test SOURCES sequence_test.cpp
  LIBS smear_image nlohmann_json::nlohmann_json LABELS sequence TIMEOUT 600)
add_dependencies(sequence_test smear)
