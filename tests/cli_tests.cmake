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
# --per-trace: the global heading per trace too, the trace named in its row.
add_test(NAME cli.eval_per_trace_heading COMMAND ${WC} eval ${SAMPLE} --per-trace)
set_tests_properties(cli.eval_per_trace_heading PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION
  "## Global heading per trace[^#]*\\| pocket: Thibaud_Nexus5_NoDist_FrontPocket +\\| nodist")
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

# One test per "CASE|ARGS|REGEX" item: `walkcompass ARGS`, its stderr (stdout thrown away) and
# then "exit=STATUS" must match REGEX; named cli.PREFIX_CASE, needing the fixture FIXTURE.
function(wc_stderr_cases prefix fixture)
  foreach(case IN LISTS ARGN)
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 name)
    list(GET parts 1 args)
    list(GET parts 2 regex)
    add_test(NAME cli.${prefix}_${name} COMMAND sh -c "\"$0\" ${args} 2>&1 >/dev/null; echo \"exit=$?\"" ${WC})
    set_tests_properties(cli.${prefix}_${name} PROPERTIES LABELS cli FIXTURES_REQUIRED ${fixture}
      PASS_REGULAR_EXPRESSION "${regex}")
  endforeach()
endfunction()

# Option values out of the settings' ranges (validate.hpp) are usage errors (exit code 2), named
# with the setting, the value and the range; the help shows the same range.
wc_stderr_cases(range no_fixture
  "palm_turn_lead|run ${SAMPLE} --palm-turn-lead 5|--palm-turn-lead: local.palm_turn_lead = 5: allowed \\[0, 2\\] s.*exit=2"
  "north_spread|run ${SAMPLE} --north-spread 150|--north-spread: global.robust.spread_scale_ut = 150: allowed \\[0, 100\\] uT.*exit=2"
  "lat|batch ${SAMPLE} -o ${CMAKE_CURRENT_BINARY_DIR}/range_lat --lat 95 --lon 0|--lat: site.lat_deg = 95: allowed \\[-90, 90\\] deg.*exit=2"
  "date|eval ${SAMPLE} --date 1850.5|--date: site.date_year = 1850.5: allowed \\[1900, 2100\\] decimal year.*exit=2"
  "lat_alone|run ${SAMPLE} --lat 45|--lat and --lon go together.*exit=2"
  "set_range|eval ${SAMPLE} --set local.trim_deg=-1|local.trim_deg = -1: allowed .0, 180. deg.*exit=2"
  "set_unknown|eval ${SAMPLE} --set local.nothing=1|--set: no setting 'local.nothing'.*exit=2")
# --version, and the exit codes: 0 ok, 1 some recordings failed, 2 bad input or usage (CLI11's
# own usage errors 105-109 included); --help documents them.
add_test(NAME cli.version COMMAND ${WC} --version)
set_tests_properties(cli.version PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION
  "^walkcompass ${PROJECT_VERSION}\n$")
add_test(NAME cli.help_exit_codes COMMAND ${WC} --help)
set_tests_properties(cli.help_exit_codes PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION
  "Exit codes: 0 success; 1 some recordings failed.*2 bad input or usage")
wc_stderr_cases(usage no_fixture
  "unknown_option|run ${SAMPLE} --no-such-option|The following argument was not expected: --no-such-option.*exit=2"
  "bad_choice|run ${SAMPLE} --north nowhere|--north: nowhere not in.*exit=2"
  "not_a_number|run ${SAMPLE} --palm-turn-lead soon|--palm-turn-lead.*soon.*exit=2")
add_test(NAME cli.usage_no_subcommand COMMAND sh -c "\"$0\" 2>&1; echo \"exit=$?\"" ${WC})
set_tests_properties(cli.usage_no_subcommand PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION
  "subcommand is required.*exit=2")
add_test(NAME cli.run_help_ranges COMMAND ${WC} run --help)
set_tests_properties(cli.run_help_ranges PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION
  "--palm-turn-lead.*allowed: \\[0, 2\\] s.*--anchor")

# ---- bad input (docs/bad-input.md): one test per row of its matrix --------------------------
# The cases are written by tests/cli/make_bad_inputs.sh from the committed sample (see there for
# what each folder holds and at which lines).
set(BAD ${CMAKE_CURRENT_BINARY_DIR}/bad_inputs)
add_test(NAME cli.bad_inputs_setup COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/make_bad_inputs.sh
  ${SAMPLE} ${BAD} ${FORMATS}/ms-ilc/5dda333c9191710006b5732a.txt)
set_tests_properties(cli.bad_inputs_setup PROPERTIES LABELS cli FIXTURES_SETUP bad_inputs)
# "CASE|ARGS|REGEX" (wc_stderr_cases).
set(WC_BAD_CASES
  "rows_counted|run ${BAD}/rows -o ${BAD}/rows.csv|accelerometer: read 3000, used 2992, rejected 8.*2 x non-finite value, lines 5, 9: non-finite value 'NaN' in column 'y'.*3 x wrong field count, lines 12, 20, 25: expected 4 fields \\(t,x,y,z\\), found 5 \\(decimal commas\\? numbers need a decimal point\\).*1 x duplicated timestamp, line 30: .*\\(the first is kept\\).*1 x time goes backwards, line 40: .*1 x truncated last line, line 3001: .*\\(last line, no line end: truncated\\?\\).*exit=0"
  "rows_strict|run ${BAD}/rows --strict -o ${BAD}/rows_strict.csv|error: [^\n]*rows/accelerometer.csv:5: non-finite value 'NaN' in column 'y'.*exit=2"
  "empty|run ${BAD}/empty|error: [^\n]*empty/accelerometer.csv: empty file.*exit=2"
  "header_only|run ${BAD}/header_only|accelerometer.csv: no data rows \\(header only\\).*exit=2"
  "bom_crlf|run ${BAD}/bom_crlf -o ${BAD}/bom.csv|accelerometer: read 1999, used 1999, rejected 0.*exit=0"
  "gap_reset|run ${BAD}/gap -o ${BAD}/gap.csv|accelerometer gap of 3.006[0-9]* s before t = 53.00[0-9]* s: estimator state reset.*warning: accelerometer: 1 gap longer than 1 s.*1 reset\\(s\\) by a sensor gap.*exit=0"
  "rate_change|run ${BAD}/rate -o ${BAD}/rate.csv|warning: accelerometer: sampling rate changes 1 time [^\n]*: 198.6 Hz -> 104.2 Hz after t = 59.9[0-9]* s.*[1-9][0-9]* heel strikes.*exit=0"
  "clock_jump|run ${BAD}/clock_jump -o ${BAD}/clock_jump.csv|accelerometer: read 23683, used 23484, rejected 199.*199 x time goes backwards, lines 11918, .*warning: accelerometer: clock jumps back by 29.99[0-9]* s at [^\n]*clock_jump/accelerometer.csv:11918 .*exit=0"
  "saturation|run ${SAMPLE} -o ${BAD}/sample.csv|warning: accelerometer y saturated: 45 samples at 19.5531 m/s\\^2 in 26 runs \\(longest 3\\): the sensor clips there.*exit=0"
  "still|run ${BAD}/still -o ${BAD}/still.csv|0 heel strikes.*no steps found.*exit=0"
  "no_gyro|run ${BAD}/no_gyro -o ${BAD}/no_gyro.csv|has no gyroscope: degraded mode.*[1-9][0-9]* heel strikes, [1-9][0-9]* with a walking direction.*exit=0"
  "no_mag|run ${BAD}/no_mag -o ${BAD}/no_mag.csv|has no magnetometer: local walking direction only.*[1-9][0-9]* heel strikes, [1-9][0-9]* with a walking direction.*exit=0"
  "raw_rows|run ${BAD}/raw/ilc.txt -o ${BAD}/raw.csv|ms-ilc recording.*accelerometer: read 49, used 47, rejected 2.*1 x non-finite value, line 29: non-finite value 'NaN' in column 4 \\(y\\).*1 x malformed number, line 43: malformed number '1.2.3' in column 3 \\(x\\).*exit=0"
  "raw_strict|run ${BAD}/raw/ilc.txt --strict|error: [^\n]*raw/ilc.txt:29: non-finite value 'NaN' in column 4 \\(y\\).*exit=2"
  "info_counts|info ${BAD}/rows|rows: accelerometer: read 3000, used 2992, rejected 8.*exit=0"
  "info_strict|info --strict ${BAD}/rows|rows/accelerometer.csv:5: non-finite.*exit=2"
  "eval_counts|eval ${BAD}/rows ${SAMPLE}|walkcompass eval: [^\n]*rows: accelerometer: read 3000, used 2992, rejected 8.*input, all recordings: accelerometer: read 26683, used 26675, rejected 8.*2 evaluated, 0 failed.*exit=0"
  "eval_strict|eval --strict ${BAD}/rows ${SAMPLE}|cannot read trace: [^\n]*rows/accelerometer.csv:5: non-finite.*1 evaluated, 1 failed.*exit=1")
wc_stderr_cases(bad bad_inputs ${WC_BAD_CASES})
# What the output CSV (stdout) holds in these cases (tests/cli/check_steps.sh): "CASE|TRACE|CHECK|REGEX".
set(WC_BAD_OUTPUT
  "still_header_only|${BAD}/still|header_only|^1 line\\(s\\)\ncheck header_only passed"
  "no_gyro_flag_2|${BAD}/no_gyro|flag2|steps flagged 2\ncheck flag2 passed"
  "no_mag_no_heading|${BAD}/no_mag|no_heading|, 0 with a heading\ncheck no_heading passed"
  "gap_flag_4|${BAD}/gap|flag4|^1 step\\(s\\) flagged 4, the last at t = 53\\.[0-9]+\ncheck flag4 passed")
foreach(case IN LISTS WC_BAD_OUTPUT)
  string(REPLACE "|" ";" parts "${case}")
  list(GET parts 0 name)
  list(GET parts 1 trace)
  list(GET parts 2 check)
  list(GET parts 3 regex)
  add_test(NAME cli.bad_${name} COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_steps.sh ${WC} ${trace} ${check})
  set_tests_properties(cli.bad_${name} PROPERTIES LABELS cli FIXTURES_REQUIRED bad_inputs
    PASS_REGULAR_EXPRESSION "${regex}")
endforeach()
# eval --drop-sensor: the table says what was dropped, and dropping the gyroscope changes it.
add_test(NAME cli.eval_drop_gyroscope COMMAND sh -c
  "a=$(\"$0\" eval \"$1\" 2>/dev/null) && b=$(\"$0\" eval \"$1\" --drop-sensor gyroscope 2>/dev/null) && echo \"$b\" | head -1 && [ \"$a\" != \"$b\" ] && echo differs" ${WC} ${SAMPLE})
set_tests_properties(cli.eval_drop_gyroscope PROPERTIES LABELS cli
  PASS_REGULAR_EXPRESSION "gyroscope dropped\\).*differs")

# ---- any CSV file with --columns (docs/formats.md, "Any CSV file") -----------------------------
# The committed sample written as one wide CSV file (tests/cli/make_wide_csv.sh: time in ms, one
# axis negated, sensors interleaved with empty cells; and a ';' + decimal-comma copy) reads back
# to exactly the same step CSV as the sample itself.
set(WIDE ${CMAKE_CURRENT_BINARY_DIR}/wide_csv)
set(WIDE_MAP "t=time_ms:ms,ax=acc_x,ay=-acc_y_neg,az=acc_z,gx=gyr_x,gy=gyr_y,gz=gyr_z,mx=mag_x,my=mag_y,mz=mag_z")
add_test(NAME cli.columns_setup COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/make_wide_csv.sh ${SAMPLE} ${WIDE})
set_tests_properties(cli.columns_setup PROPERTIES LABELS cli FIXTURES_SETUP wide_csv)
foreach(f walk walk_semicolon)
  add_test(NAME cli.columns_same_as_native_${f} COMMAND sh -c
    "\"$0\" run \"$1\" 2>/dev/null > \"$3.native\" && \"$0\" run \"$2\" --columns \"$4\" 2>/dev/null > \"$3.csv\" && [ -s \"$3.csv\" ] && cmp \"$3.native\" \"$3.csv\" && echo identical"
    ${WC} ${SAMPLE} ${WIDE}/${f}.csv ${WIDE}/${f}_steps ${WIDE_MAP})
  set_tests_properties(cli.columns_same_as_native_${f} PROPERTIES LABELS cli FIXTURES_REQUIRED wide_csv
    PASS_REGULAR_EXPRESSION "identical")
endforeach()
# batch --columns: both wide CSV files run in parallel, each output the same as the sample's.
add_test(NAME cli.columns_batch COMMAND sh -c
  "rm -rf \"$3\"; \"$0\" batch \"$2/walk.csv\" \"$2/walk_semicolon.csv\" -o \"$3\" --columns \"$4\" -q && \"$0\" run \"$1\" 2>/dev/null > \"$3.native\" && cmp \"$3.native\" \"$3/walk.csv\" && cmp \"$3.native\" \"$3/walk_semicolon.csv\" && echo 'both identical'"
  ${WC} ${SAMPLE} ${WIDE} ${WIDE}/batch_out ${WIDE_MAP})
set_tests_properties(cli.columns_batch PROPERTIES LABELS cli FIXTURES_REQUIRED wide_csv
  PASS_REGULAR_EXPRESSION "2 recordings: 2 ok, 0 failed.*both identical")
# "CASE|ARGS|REGEX" (wc_stderr_cases).
set(WC_COLUMNS_CASES
  "run_report|run ${WIDE}/walk.csv --columns ${WIDE_MAP} -o ${WIDE}/run.csv|csv recording.*ay = -'acc_y_neg': sign flipped.*not used: columns not in --columns: 'label'.*accelerometer: read 23683, used 23683, rejected 0.*gyroscope: read 23625, used 23625.*magnetometer: read 5903, used 5903.*exit=0"
  "missing_axes|run ${WIDE}/walk.csv --columns t=time_ms:ms,ax=acc_x|error: --columns: ax, ay and az are required.*exit=2"
  "unknown_column|run ${WIDE}/walk.csv --columns t=time:ms,ax=acc_x,ay=acc_y,az=acc_z|error: [^\n]*walk.csv:1: t=time: no column 'time' in the header \\(its columns: 'time_ms', 'acc_x'.*exit=2"
  "unknown_unit|run ${WIDE}/walk.csv --columns t=time_ms:hours,ax=acc_x,ay=acc_y_neg,az=acc_z|error: --columns: [^\n]*unknown unit 'hours' for t \\(s, ms, us, ns\\).*exit=2")
wc_stderr_cases(columns wide_csv ${WC_COLUMNS_CASES})
add_test(NAME cli.columns_info COMMAND ${WC} info ${WIDE}/walk_semicolon.csv --columns ${WIDE_MAP})
set_tests_properties(cli.columns_info PROPERTIES LABELS cli FIXTURES_REQUIRED wide_csv
  PASS_REGULAR_EXPRESSION "format: +csv \\(--columns t=time_ms:ms,.*clock: +column 'time_ms' in ms, minus the first row's.*accelerometer +23683 samples.*200\\.0 Hz.*semicolons: numbers read with a decimal point or a decimal comma")
add_test(NAME cli.columns_help COMMAND ${WC} run --help)
set_tests_properties(cli.columns_help PROPERTIES LABELS cli
  PASS_REGULAR_EXPRESSION "--columns.*KEY=COLUMN\\[:UNIT\\].*--columns t=timestamp_ms:ms,ax=acc_x:g")

# ---- walkcompass convert PATH -o DIR ---------------------------------------------------------
# Bad rows are counted as by run; with --strict nothing is written; the recording itself is
# refused as DIR; meta.json keeps where the trace came from.
set(WC_CONVERT_CASES
  "counts|convert ${BAD}/rows -o ${BAD}/rows_converted|written as [^\n]*rows_converted \\(walkcompass trace format v1\\).*accelerometer: read 3000, used 2992, rejected 8.*exit=0"
  "strict|convert --strict ${BAD}/rows -o ${BAD}/rows_strict_converted|error: [^\n]*rows/accelerometer.csv:5: non-finite value 'NaN' in column 'y'.*exit=2"
  "onto_itself|convert ${BAD}/no_mag -o ${BAD}/no_mag|error: [^\n]*no_mag: is the recording itself: write the trace elsewhere.*exit=2")
wc_stderr_cases(convert bad_inputs ${WC_CONVERT_CASES})
add_test(NAME cli.convert_strict_writes_nothing COMMAND sh -c
  "rm -rf \"$1\"; \"$0\" convert --strict \"$2\" -o \"$1\" 2>/dev/null; test -e \"$1\" || echo nothing written"
  ${WC} ${BAD}/rows_strict_nothing ${BAD}/rows)
set_tests_properties(cli.convert_strict_writes_nothing PROPERTIES LABELS cli FIXTURES_REQUIRED bad_inputs
  PASS_REGULAR_EXPRESSION "nothing written")
# A raw MS ILC file: the trace has every stream, the truth from the waypoints, and its meta.json
# says where it came from; `info` reads it as a walkcompass trace.
add_test(NAME cli.convert_ms_ilc COMMAND sh -c
  "rm -rf \"$2\"; \"$0\" convert \"$1\" -o \"$2\" 2>/dev/null && ls \"$2\" | tr '\\n' ' ' && grep -o 'walkcompass convert from ms-ilc recording [^;]*' \"$2/meta.json\" && \"$0\" info \"$2\" 2>/dev/null | grep -E '^(format|truth):'"
  ${WC} ${FORMATS}/ms-ilc/5dda333c9191710006b5732a.txt ${CMAKE_CURRENT_BINARY_DIR}/convert_ms_ilc)
set_tests_properties(cli.convert_ms_ilc PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION
  "accelerometer.csv gyroscope.csv magnetometer.csv meta.json truth.csv walkcompass convert from ms-ilc recording 5dda333c9191710006b5732a.txt.*format: +walkcompass \\(detected\\).*truth: +yes, [0-9]+ rows")
# Any CSV file through --columns, converted, runs to the sample's output byte for byte.
add_test(NAME cli.convert_columns_round_trip COMMAND sh -c
  "rm -rf \"$2\"; \"$0\" convert \"$1\" --columns \"$3\" -o \"$2\" 2>/dev/null && \"$0\" run \"$2\" 2>/dev/null > \"$2.steps\" && \"$0\" run \"$4\" 2>/dev/null | cmp - \"$2.steps\" && echo identical"
  ${WC} ${WIDE}/walk.csv ${WIDE}/walk_converted ${WIDE_MAP} ${SAMPLE})
set_tests_properties(cli.convert_columns_round_trip PROPERTIES LABELS cli FIXTURES_REQUIRED wide_csv
  PASS_REGULAR_EXPRESSION "identical")

# ---- walkcompass convert: a raw recording and the trace converted from it evaluate the same ----
# (tests/cli/convert_eval_same.sh; the raw readers against the corpus's own traces are the real
# tests RawReadersEqualNative.*, tests/real/raw_readers_real_test.cpp.)
set(EVAL_RVN ${CMAKE_CURRENT_SOURCE_DIR}/cli/convert_eval_same.sh)
add_test(NAME cli.convert_eval_same_fixture COMMAND sh ${EVAL_RVN} ${WC}
  ${FORMATS}/ms-ilc/5dda333c9191710006b5732a.txt ${CMAKE_CURRENT_BINARY_DIR}/rvn_fixture)
set_tests_properties(cli.convert_eval_same_fixture PROPERTIES LABELS cli
  PASS_REGULAR_EXPRESSION "same table")
# The whole MS ILC recording of the shared data, with the corpus trace's meta.json beside it:
# 17 scored headings. Skipped (exit 77) without the shared data.
set(SHARED ${PROJECT_SOURCE_DIR}/../shared/data)
add_test(NAME cli.convert_eval_same_ms_ilc COMMAND sh ${EVAL_RVN} ${WC}
  ${SHARED}/formats/ms-ilc/5dda333c9191710006b5732a.txt ${CMAKE_CURRENT_BINARY_DIR}/rvn_ms_ilc
  ${SHARED}/real/ms-ilc/site1_B1_5dda333c9191710006b5732a/meta.json)
set_tests_properties(cli.convert_eval_same_ms_ilc PROPERTIES LABELS "cli;real" SKIP_RETURN_CODE 77
  PASS_REGULAR_EXPRESSION "same table.*\\| ms-ilc +\\| palm +\\| dist +\\| complementary(\\+robust)? +\\| +1 \\| +17 \\|")


# ---- walkcompass eval: generalisation (docs/research/generalisation.md) ----------------------
# Nothing could be scored: every truth row of a copy of the sample is rejected (local direction
# of length 2), each named with file and line; eval says so and exits 1.
set(NOSCORE ${CMAKE_CURRENT_BINARY_DIR}/eval_nothing_scored)
add_test(NAME cli.eval_nothing_scored COMMAND sh -c
  "rm -rf \"$2\" && mkdir -p \"$2\" && cp \"$1\"/*.csv \"$1\"/meta.json \"$2\"/ && printf 't,walk_heading_deg,valid,local_x,local_y,local_z\\n0,10,1,0,2,0\\n0.1,10,1,0,2,0\\n' > \"$2\"/truth.csv && \"$0\" eval \"$2\" 2>&1; echo exit=$?"
  ${WC} ${SAMPLE} ${NOSCORE})
set_tests_properties(cli.eval_nothing_scored PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION
  "truth: read 2, used 0, rejected 2.*implausible truth, lines 2, 3: local_x,local_y,local_z must be a unit vector.*nothing could be scored \\(no valid truth row.*1 evaluated \\(1 with nothing scored\\).*2 truth row\\(s\\) rejected.*error: nothing could be scored.*exit=1")
# The phone compass column, --by-walker and --remount on the sample (pocket, one walker).
add_test(NAME cli.eval_generalisation COMMAND sh -c
  "\"$0\" eval \"$1\" --by-walker --remount 2 --remount-seed 3 2>/dev/null; echo exit=$?" ${WC} ${SAMPLE})
set_tests_properties(cli.eval_generalisation PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION
  "phone compass, deg.*## Re-mounting \\(2 rotations, seed 3\\).*\\| pocket +\\| classifier +\\| +1 \\| +2 \\|.*\\| pocket +\\| meta +\\| +1 \\| +2 \\|.*exit=0")
# simulate --population: N trace directories, one per walker, that eval scores per placement.
set(POP ${CMAKE_CURRENT_BINARY_DIR}/sim_population)
add_test(NAME cli.simulate_population COMMAND sh -c
  "rm -rf \"$1\" && \"$0\" simulate --population 4 --seed 5 --path stand:1,walk:12,stand:1 -o \"$1\" 2>&1 && ls \"$1\" | tr '\\n' ' ' && \"$0\" eval \"$1\" --placement meta 2>/dev/null | grep -E '^\\| sim-population +\\| [a-z]+ +\\| walkcompass'"
  ${WC} ${POP})
set_tests_properties(cli.simulate_population PROPERTIES LABELS cli PASS_REGULAR_EXPRESSION
  "wrote 4 walkers.*pop-0001-palm pop-0002-pocket pop-0003-swing pop-0004-ear .*sim-population +\\| ear .*sim-population +\\| palm .*sim-population +\\| pocket .*sim-population +\\| swing ")
