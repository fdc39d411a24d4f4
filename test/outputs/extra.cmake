# test_outputs extras: the railcosim command end to end (exit codes, run + report) and, when Debian's
# chromium is installed, a headless-browser check of the report (tools/check-report.sh).
if(TARGET railcosim)
  # test_outputs runs the program itself (cli_output_faults_test.cpp: resource limits, kills, locks).
  target_compile_definitions(test_outputs PRIVATE RAILCOSIM_CLI="$<TARGET_FILE:railcosim>")
  add_dependencies(test_outputs railcosim)
  set(_rc_out ${PROJECT_BINARY_DIR}/test-outputs-cli)
  add_test(NAME cli_run_writes_results_and_report
    COMMAND sh -c "$<TARGET_FILE:railcosim> run ${PROJECT_SOURCE_DIR}/scenarios/paper/attack-train3.yaml --out ${_rc_out}/attack-train3 --force | grep -q 'report:  ${_rc_out}/attack-train3/report.html' && test -f ${_rc_out}/attack-train3/summary.json")
  add_test(NAME cli_existing_output_exits_3
    COMMAND sh -c "mkdir -p ${_rc_out}/exists; $<TARGET_FILE:railcosim> run ${PROJECT_SOURCE_DIR}/scenarios/paper/no-attack.yaml --out ${_rc_out}/exists; test $? -eq 3")
  add_test(NAME cli_invalid_scenario_exits_2_and_writes_nothing
    COMMAND sh -c "printf 'simulation:\\n  duration: 10\\n  duration: 20\\n' > ${_rc_out}-dup.yaml; $<TARGET_FILE:railcosim> run ${_rc_out}-dup.yaml --out ${_rc_out}/dup 2> ${_rc_out}-dup.err; test $? -eq 2 && test ! -e ${_rc_out}/dup && grep -q '^${_rc_out}-dup.yaml:3:3: error: duplicate key' ${_rc_out}-dup.err")
  set_tests_properties(cli_existing_output_exits_3 PROPERTIES DEPENDS cli_run_writes_results_and_report)
  # A run with warnings still exits 0 and says so on stderr; summary.json lists them.
  add_test(NAME cli_run_with_warnings_exits_0_and_prints_them
    COMMAND sh -c "$<TARGET_FILE:railcosim> run ${PROJECT_SOURCE_DIR}/scenarios/what-if/realistic-gsmr.yaml --out ${_rc_out}/warned --force 2> ${_rc_out}-warned.err && grep -q '^railcosim: warning: diverged: The run diverged at t = ' ${_rc_out}-warned.err && grep -q '\"code\": \"queue_drops\"' ${_rc_out}/warned/summary.json")
  # `railcosim report` on a truncated timeseries.csv: exit 2, file:line: error:, no report.
  add_test(NAME cli_report_of_a_damaged_folder_exits_2_with_file_and_line
    COMMAND sh -c "rm -rf ${_rc_out}/damaged && cp -r ${_rc_out}/attack-train3 ${_rc_out}/damaged && rm ${_rc_out}/damaged/report.html && head -c 5000 ${_rc_out}/attack-train3/timeseries.csv > ${_rc_out}/damaged/timeseries.csv && $<TARGET_FILE:railcosim> report ${_rc_out}/damaged 2> ${_rc_out}-damaged.err; test $? -eq 2 && grep -q '^${_rc_out}/damaged/timeseries.csv:[0-9]*: error: the file ends inside a line' ${_rc_out}-damaged.err && test ! -e ${_rc_out}/damaged/report.html")
  set_tests_properties(cli_report_of_a_damaged_folder_exits_2_with_file_and_line PROPERTIES DEPENDS cli_run_writes_results_and_report)
  find_program(RAILCOSIM_CHROMIUM NAMES chromium chromium-browser)
  if(RAILCOSIM_CHROMIUM)
    add_test(NAME report_renders_in_headless_chromium
      COMMAND ${PROJECT_SOURCE_DIR}/tools/check-report.sh ${_rc_out}/attack-train3/report.html)
    set_tests_properties(report_renders_in_headless_chromium PROPERTIES DEPENDS cli_run_writes_results_and_report TIMEOUT 300)
  endif()
endif()
# A line of 10^4 followers (sparse network, linear set-up): the scenario validates and runs with
# the command line, and every train is in summary.json. The scenario comes from scale_benchmark,
# which is built in the release presets only.
if(TARGET railcosim AND TARGET scale_benchmark)
  set(_big ${PROJECT_BINARY_DIR}/test-outputs-cli/chain-10000)
  add_test(NAME cli_ten_thousand_followers_validate_and_run
    COMMAND sh -c "$<TARGET_FILE:scale_benchmark> --write-scenario 10000 --duration 2 --sampling-period 0.1 --record-period 1 > ${_big}.yaml && $<TARGET_FILE:railcosim> validate ${_big}.yaml | grep -q '10000 followers' && $<TARGET_FILE:railcosim> run ${_big}.yaml --no-report --out ${_big} --force > /dev/null && grep -q '\"outcome\": \"completed\"' ${_big}/summary.json && test $(grep -c '\"samples\": 20,' ${_big}/summary.json) -ge 10000")
  set_tests_properties(cli_ten_thousand_followers_validate_and_run PROPERTIES TIMEOUT 300)
endif()
