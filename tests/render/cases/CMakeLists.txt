# The render regression suite (tests/render/README.md): every folder here
# with a scene.toml is a case, rendered and compared frame by frame with
# reference_images/<case>/ by run_case.sh. Label "render".
#   ctest --test-dir build/release -L render
#   SMEAR_UPDATE_REFERENCES=1 ctest --test-dir build/release -R '^render_case_'
set(SMEAR_RENDER_CASES_WORK ${PROJECT_BINARY_DIR}/render-cases)
set(SMEAR_REFERENCE_ROOT ${PROJECT_SOURCE_DIR}/reference_images)

file(GLOB SMEAR_RENDER_CASE_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(case_dir ${SMEAR_RENDER_CASE_DIRS})
  if(NOT EXISTS ${case_dir}/scene.toml)
    continue()
  endif()
  get_filename_component(case_name ${case_dir} NAME)
  add_test(NAME render_case_${case_name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_case.sh $<TARGET_FILE:smear> ${case_dir}
            ${SMEAR_REFERENCE_ROOT}/${case_name} ${SMEAR_RENDER_CASES_WORK}/${case_name})
  # 60 s: each case renders in 1-3 s on 2 cores; a hang, not a slow machine.
  set_tests_properties(render_case_${case_name} PROPERTIES LABELS render TIMEOUT 60
    FIXTURES_REQUIRED render_report)
endforeach()

# The HTML report, written after the cases whether they pass or fail (a
# fixture cleanup test, so `ctest -R render_case_x` writes it too).
add_test(NAME render_report
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/make_report.sh ${SMEAR_RENDER_CASES_WORK}
          ${PROJECT_BINARY_DIR}/render-report)
set_tests_properties(render_report PROPERTIES FIXTURES_CLEANUP render_report LABELS render
  TIMEOUT 120)

# The suite bites: wrong renders of a real case must fail against its
# references. Skipped (77) while references are regenerated.
add_test(NAME render_bite_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bite_test.sh $<TARGET_FILE:smear>
          ${CMAKE_CURRENT_SOURCE_DIR} ${SMEAR_REFERENCE_ROOT} ${PROJECT_BINARY_DIR}/render-bite)
set_tests_properties(render_bite_test PROPERTIES LABELS render TIMEOUT 120 SKIP_RETURN_CODE 77)
