# `walkcompass report` rendered in headless Chromium, and the JSON of `info` and `batch`
# (label "report"). The browser test is skipped, saying so, when chromium is absent.
if(NOT TARGET walkcompass_cli)
  return()
endif()
set(WC $<TARGET_FILE:walkcompass_cli>)
set(WORK ${CMAKE_CURRENT_BINARY_DIR})

add_test(NAME report.browser COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.sh ${WC}
  ${PROJECT_SOURCE_DIR} ${WORK}/browser)
set_tests_properties(report.browser PROPERTIES LABELS report SKIP_RETURN_CODE 77 TIMEOUT 300)

add_test(NAME report.json COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/json_test.sh ${WC}
  ${PROJECT_SOURCE_DIR} ${WORK}/json)
set_tests_properties(report.json PROPERTIES LABELS report SKIP_RETURN_CODE 77 TIMEOUT 300)

# A path that does not exist: exit 2 (bad input) naming it, no page.
add_test(NAME report.missing_path COMMAND ${WC} report ${WORK}/no_such_corpus -o ${WORK}/none.html)
set_tests_properties(report.missing_path PROPERTIES LABELS report WILL_FAIL TRUE)
add_test(NAME report.missing_path_message COMMAND ${WC} report ${WORK}/no_such_corpus -o ${WORK}/none.html)
set_tests_properties(report.missing_path_message PROPERTIES LABELS report
  PASS_REGULAR_EXPRESSION "no_such_corpus: no such file or directory")
