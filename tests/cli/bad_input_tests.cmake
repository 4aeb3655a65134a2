# The bad-input matrix for outputs and sites (docs/bad-input.md): one CTest test per case of
# tests/cli/bad_input_case.sh, each checking the exit code, the message, that the recording is
# unchanged and that an earlier output survives a failed run. Label "cli".
set(WC_BAD_INPUT_CASES
  run_onto_accelerometer run_onto_meta run_onto_truth run_onto_trace_dir run_onto_other_file
  run_onto_sidecar run_rerun_in_trace run_failed_keeps_earlier run_strict_keeps_earlier
  run_full_disk run_stdout_full run_no_directory run_sigterm_removes_temp
  convert_onto_itself convert_strict_keeps_trace convert_full_disk_keeps_trace batch_onto_input
  eval_json_full_disk zip_same_as_folder zip_entry_outside unknown_csv_points_to_columns
  run_accel_spike run_accel_burst_16g run_low_confidence_counted hwa_onto_input
  run_gyro_stops run_gyro_one_row run_gyro_5hz run_accel_in_g run_gyro_in_degrees run_mag_zeros
  run_mag_in_nt run_mag_flipped run_healthy_no_health_warning)
foreach(case IN LISTS WC_BAD_INPUT_CASES)
  add_test(NAME cli.output_${case} COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_input_case.sh
    $<TARGET_FILE:walkcompass_cli> ${PROJECT_SOURCE_DIR}/data/sample
    ${CMAKE_CURRENT_BINARY_DIR}/bad_input_cases ${case})
  set_tests_properties(cli.output_${case} PROPERTIES LABELS cli
    PASS_REGULAR_EXPRESSION "case ${case} passed" FAIL_REGULAR_EXPRESSION "FAILED")
endforeach()
