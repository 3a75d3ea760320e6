# The render farm on a real single-node Slurm started inside the test (see
# slurm_farm_test.sh). It skips (exit 77) only where slurmctld cannot start.
add_test(NAME farm_slurm
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_farm_test.sh $<TARGET_FILE:smear>
          ${CMAKE_CURRENT_SOURCE_DIR}/shot
  WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
set_tests_properties(farm_slurm PROPERTIES LABELS farm TIMEOUT 600 SKIP_RETURN_CODE 77
  RUN_SERIAL TRUE)
