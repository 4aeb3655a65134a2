# The walkcompass command, tested through CTest (label "cli").
set(WC $<TARGET_FILE:walkcompass_cli>)
set(SAMPLE ${PROJECT_SOURCE_DIR}/data/sample)

add_test(NAME cli.help COMMAND ${WC} --help)
set_tests_properties(cli.help PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION "walking direction")

add_test(NAME cli.run_sample COMMAND ${WC} run ${SAMPLE} -o ${CMAKE_CURRENT_BINARY_DIR}/sample_steps.csv)
set_tests_properties(cli.run_sample PROPERTIES LABELS cli
  PASS_REGULAR_EXPRESSION "heel strikes, [0-9]+ with a walking direction")

# The output's header is exactly the documented one (stdout).
add_test(NAME cli.run_header COMMAND ${WC} run ${SAMPLE})
set_tests_properties(cli.run_header PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION
  "(^|\n)t,step,leg,placement,local_x,local_y,local_z,heading_deg,heading_sigma_deg,compass_heading_deg")

add_test(NAME cli.run_missing_trace COMMAND ${WC} run ${CMAKE_CURRENT_BINARY_DIR}/no_such_trace)
set_tests_properties(cli.run_missing_trace PROPERTIES LABELS cli WILL_FAIL TRUE)
add_test(NAME cli.run_missing_trace_message COMMAND ${WC} run ${CMAKE_CURRENT_BINARY_DIR}/no_such_trace)
set_tests_properties(cli.run_missing_trace_message PROPERTIES LABELS cli
  PASS_REGULAR_EXPRESSION "no_such_trace: no such (trace directory|file or directory)")

add_test(NAME cli.eval_sample COMMAND ${WC} eval ${SAMPLE} --json ${CMAKE_CURRENT_BINARY_DIR}/sample_eval.json)
set_tests_properties(cli.eval_sample PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION "walkcompass")

add_test(NAME cli.simulate COMMAND ${WC} simulate -o ${CMAKE_CURRENT_BINARY_DIR}/sim_trace
  --placement palm --duration 20 --seed 3)
set_tests_properties(cli.simulate PROPERTIES LABELS cli FIXTURES_SETUP sim_trace)
add_test(NAME cli.run_simulated COMMAND ${WC} run ${CMAKE_CURRENT_BINARY_DIR}/sim_trace)
set_tests_properties(cli.run_simulated PROPERTIES LABELS cli FIXTURES_REQUIRED sim_trace
  PASS_REGULAR_EXPRESSION "heel strikes")

add_test(NAME cli.hwa_sample COMMAND ${WC} hwa ${SAMPLE} -o ${CMAKE_CURRENT_BINARY_DIR}/hwa_sample)
set_tests_properties(cli.hwa_sample PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION "pocket")

# walkcompass geomag: a NOAA WMM2025 test value (2025.0, 28 km, 89 N 121 W: F 56214.42 nT,
# D -99.77 deg) and a latitude out of range.
add_test(NAME cli.geomag_noaa_value COMMAND ${WC} geomag --lat 89 --lon -121 --alt-km 28 --date 2025.0)
set_tests_properties(cli.geomag_noaa_value PROPERTIES LABELS cli
  PASS_REGULAR_EXPRESSION "F total +56214\\.4 nT +56\\.2144 uT.*D declination +-99\\.77 deg")
add_test(NAME cli.geomag_bad_latitude COMMAND sh -c "\"$0\" geomag --lat 95 --lon 0 2>&1; echo \"exit=$?\"" ${WC})
set_tests_properties(cli.geomag_bad_latitude PROPERTIES LABELS cli
  PASS_REGULAR_EXPRESSION "--lat: latitude 95 deg is outside -90\\.\\.90 deg.*exit=[1-9]")

# walkcompass info: any supported recording (committed fixtures in data/formats).
set(FORMATS ${PROJECT_SOURCE_DIR}/data/formats)
add_test(NAME cli.info_sample COMMAND ${WC} info ${SAMPLE})
set_tests_properties(cli.info_sample PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION
  "format: +walkcompass \\(detected\\).*accelerometer +[0-9]+ samples.*truth: +yes.*clips at")
add_test(NAME cli.info_inria_android COMMAND ${WC} info ${FORMATS}/inria-android/Guillaume_Nexus5_Dist_Texting)
set_tests_properties(cli.info_inria_android PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION
  "format: +inria-android.*accelerometer +400 samples.*198\\.[0-9] Hz.*timeAlignment")
add_test(NAME cli.info_inria_ios COMMAND ${WC} info ${FORMATS}/inria-ios/Guillaume_iPhone5_Dist_Texting)
set_tests_properties(cli.info_inria_ios PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION
  "format: +inria-ios.*g -> m/s\\^2.*iOS sign convention converted")
add_test(NAME cli.info_ms_ilc COMMAND ${WC} info ${FORMATS}/ms-ilc/5dda333c9191710006b5732a.txt)
set_tests_properties(cli.info_ms_ilc PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION
  "format: +ms-ilc.*truth: +yes, [0-9]+ rows.*from waypoints")
add_test(NAME cli.info_format_override COMMAND ${WC} info --format inria-android
  ${FORMATS}/inria-android/Guillaume_Nexus5_Dist_Texting)
set_tests_properties(cli.info_format_override PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION
  "inria-android \\(as requested\\)")
add_test(NAME cli.info_unknown COMMAND ${WC} info ${FORMATS})
set_tests_properties(cli.info_unknown PROPERTIES LABELS cli WILL_FAIL TRUE)
add_test(NAME cli.info_unknown_message COMMAND ${WC} info ${FORMATS})
set_tests_properties(cli.info_unknown_message PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION
  "not a recording walkcompass can read")

# Without a location or date the heading is relative to magnetic north, and the tool says so.
add_test(NAME cli.run_magnetic_north_notice COMMAND ${WC} run ${CMAKE_CURRENT_BINARY_DIR}/sim_trace -o ${CMAKE_CURRENT_BINARY_DIR}/sim_steps.csv)
set_tests_properties(cli.run_magnetic_north_notice PROPERTIES LABELS cli FIXTURES_REQUIRED sim_trace
  PASS_REGULAR_EXPRESSION "relative to MAGNETIC north")
add_test(NAME cli.run_bad_date COMMAND ${WC} run ${SAMPLE} --date yesterday)
set_tests_properties(cli.run_bad_date PROPERTIES LABELS cli WILL_FAIL TRUE)

# walkcompass batch: one good trace, one with a malformed row and one without its header; the
# good one's output is written (the same as `run`'s), the malformed row is counted (and fails the
# trace under --strict), the unreadable one is reported, the others go on, the exit status is
# non-zero.
set(BATCH_IN ${CMAKE_CURRENT_BINARY_DIR}/batch_in)
set(BATCH_OUT ${CMAKE_CURRENT_BINARY_DIR}/batch_out)
file(REMOVE_RECURSE ${BATCH_IN})
file(COPY ${SAMPLE} DESTINATION ${BATCH_IN})
file(WRITE ${BATCH_IN}/malformed/accelerometer.csv "t,x,y,z\n0.00,0.1,9.8,0.2\n0.01,abc,9.8,0.2\n")
file(WRITE ${BATCH_IN}/broken/accelerometer.csv "time,x\n0.00,0.1\n")
add_test(NAME cli.batch_good_and_broken COMMAND sh -c
  "rm -rf \"$2\"; \"$0\" batch \"$1\" -o \"$2\" --jobs 2 2>&1; echo \"exit=$?\"; \"$0\" run \"$1/sample\" 2>/dev/null | cmp -s - \"$2/sample.csv\" && echo \"sample.csv written, same as run\"; test -e \"$2/broken.csv\" || echo \"no broken.csv\""
  ${WC} ${BATCH_IN} ${BATCH_OUT})
set_tests_properties(cli.batch_good_and_broken PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION
  "broken[^\n]*FAILED: [^\n]*accelerometer\\.csv[^\n]*\n.*malformed +0 +[0-9.]+ +[0-9.]+ +1  ok.*sample +[0-9]+ +[0-9.]+ +[0-9.]+ +0  ok.*3 recordings: 2 ok, 1 failed.*exit=[1-9].*sample\\.csv written, same as run.*no broken\\.csv")
add_test(NAME cli.batch_strict COMMAND sh -c
  "rm -rf \"$2\"; \"$0\" batch \"$1/malformed\" \"$1/sample\" -o \"$2\" --strict -q 2>&1; echo \"exit=$?\""
  ${WC} ${BATCH_IN} ${BATCH_OUT}_strict)
set_tests_properties(cli.batch_strict PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION
  "malformed[^\n]*FAILED: [^\n]*accelerometer\\.csv:3[^\n]*\n.*sample +[0-9]+ [^\n]* ok.*2 recordings: 1 ok, 1 failed.*exit=[1-9]")

# walkcompass eval --jobs 2 prints exactly what --jobs 1 prints (two traces with truth).
add_test(NAME cli.eval_jobs_identical COMMAND sh -c
  "a=$(\"$0\" eval \"$1\" \"$2\" --per-trace --jobs 1 2>/dev/null) && b=$(\"$0\" eval \"$1\" \"$2\" --per-trace --jobs 2 2>/dev/null) && [ -n \"$a\" ] && [ \"$a\" = \"$b\" ] && echo identical"
  ${WC} ${SAMPLE} ${CMAKE_CURRENT_BINARY_DIR}/sim_trace)
set_tests_properties(cli.eval_jobs_identical PROPERTIES LABELS cli FIXTURES_REQUIRED sim_trace
  PASS_REGULAR_EXPRESSION "identical")

# walkcompass run --smooth: the same steps and local directions as run, headings filled (north
# smoothed offline), and it says so on stderr.
add_test(NAME cli.run_smooth COMMAND sh -c
  "\"$0\" run \"$1\" 2>/dev/null | cut -d, -f1-7 > \"$2.causal\" && \"$0\" run \"$1\" --smooth 2>\"$2.err\" > \"$2\" && cut -d, -f1-7 \"$2\" | cmp -s - \"$2.causal\" && echo 'same steps and local' && awk -F, 'NR>1 && $5 != \"\" && $8 == \"\" {bad=1} NR>1 && $8 != \"\" {n++} END {if (!bad && n > 100) print \"headings filled\"}' \"$2\" && grep -q 'smoothed forward and backward' \"$2.err\" && echo 'said on stderr'"
  ${WC} ${SAMPLE} ${CMAKE_CURRENT_BINARY_DIR}/run_smooth.csv)
set_tests_properties(cli.run_smooth PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION
  "same steps and local\nheadings filled\nsaid on stderr")
