# test_outputs extras: the railcosim command end to end (exit codes, run + report) and, when Debian's
# chromium is installed, a headless-browser check of the report (tools/check-report.sh).
if(TARGET railcosim)
  # test_outputs runs the program itself (cli_output_faults_test.cpp: resource limits, kills, locks).
  target_compile_definitions(test_outputs PRIVATE RAILCOSIM_CLI="$<TARGET_FILE:railcosim>")
  # exports_test.cpp reads results.mat and packets.pcap back with matio and libpcap
  # (railcosim_outputs itself only dlopens them).
  target_link_libraries(test_outputs PRIVATE PkgConfig::RAILCOSIM_MATIO PkgConfig::RAILCOSIM_PCAP)
  add_dependencies(test_outputs railcosim)
  set(_rc_out ${PROJECT_BINARY_DIR}/test-outputs-cli)
  # The attack on train 3, whose folder and stdout (${_rc_out}-attack-train3.out) the tests below read.
  add_test(NAME cli_run_writes_results_and_report
    COMMAND sh -c "$<TARGET_FILE:railcosim> run ${PROJECT_SOURCE_DIR}/scenarios/paper/attack-train3.yaml --out ${_rc_out}/attack-train3 --force > ${_rc_out}-attack-train3.out && grep -q '^report:  ${_rc_out}/attack-train3/report.html$' ${_rc_out}-attack-train3.out && test -f ${_rc_out}/attack-train3/summary.json")
  set_tests_properties(cli_run_writes_results_and_report PROPERTIES FIXTURES_SETUP rc_attack_train3)
  # stdout: the five lines of the result (outputs/run_result_text.h) in order, then the files.
  add_test(NAME cli_run_prints_the_five_line_result_then_the_files
    COMMAND sh -c "test \"$(cut -d: -f1 ${_rc_out}-attack-train3.out | tr '\\n' ' ')\" = 'outcome errors packets drops detection results report ' && grep -q '^outcome: completed, 100 s simulated, 3 followers, ideal network; warnings: none$' ${_rc_out}-attack-train3.out && grep -q '^detection: 1 of 1 cut-off detected (delay 0.002 s), 0 missed; 0 false alarms$' ${_rc_out}-attack-train3.out")
  set_tests_properties(cli_run_prints_the_five_line_result_then_the_files PROPERTIES FIXTURES_REQUIRED rc_attack_train3)
  # libpcap and libmatio (and their chains: libdbus, libsystemd, HDF5, ...) are dlopened by the
  # runs that write packets.pcap or results.mat (outputs/pcap_library.h, matio_library.h), not
  # loaded by every process at start-up.
  add_test(NAME cli_start_up_loads_neither_libpcap_nor_libmatio
    COMMAND sh -c "ldd $<TARGET_FILE:railcosim> > ${PROJECT_BINARY_DIR}/test-outputs-cli-ldd.out && grep -q 'libc[.]so' ${PROJECT_BINARY_DIR}/test-outputs-cli-ldd.out && ! grep -E 'lib(pcap|matio|hdf5|dbus-1|systemd)[.]' ${PROJECT_BINARY_DIR}/test-outputs-cli-ldd.out")
  # --version: the version summary.json records.
  add_test(NAME cli_version_is_the_one_in_summary_json
    COMMAND sh -c "out=\"$($<TARGET_FILE:railcosim> --version)\" && v=\"$(echo \"$out\" | sed -n 's/^railcosim \\([^ ][^ ]*\\)$/\\1/p')\" && test -n \"$v\" && grep -q \"^  .railcosim_version.: .$v.,$\" ${_rc_out}/attack-train3/summary.json")
  set_tests_properties(cli_version_is_the_one_in_summary_json PROPERTIES FIXTURES_REQUIRED rc_attack_train3)
  # outputs.files and --no-report: only the files written are listed.
  add_test(NAME cli_run_lists_only_the_files_it_wrote
    COMMAND sh -c "$<TARGET_FILE:railcosim> run ${PROJECT_SOURCE_DIR}/scenarios/paper/no-attack.yaml --set simulation.duration=5 --set 'outputs.files=[timeseries]' --no-report --out ${_rc_out}/fewer --force > ${_rc_out}-fewer.out && grep -q '^results: ${_rc_out}/fewer/ (timeseries.csv, scenario.yaml, summary.json)$' ${_rc_out}-fewer.out && ! grep -q 'packets.csv\\|events.csv\\|report.html\\|report.md\\|^report:' ${_rc_out}-fewer.out && test ! -e ${_rc_out}/fewer/packets.csv")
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
  set_tests_properties(cli_report_of_a_damaged_folder_exits_2_with_file_and_line PROPERTIES FIXTURES_REQUIRED rc_attack_train3)
  # `report DIR --figures OUT`: the files it lists exist, and report.html is left as it was.
  add_test(NAME cli_report_figures_lists_the_files_and_leaves_the_report
    COMMAND sh -c "rm -rf ${_rc_out}/figures-run ${_rc_out}/figures && cp -r ${_rc_out}/attack-train3 ${_rc_out}/figures-run && cp ${_rc_out}/figures-run/report.html ${_rc_out}-figures-report.html && $<TARGET_FILE:railcosim> report ${_rc_out}/figures-run --figures ${_rc_out}/figures > ${_rc_out}-figures.out && grep -q '^figure:  ${_rc_out}/figures/.*[.]svg$' ${_rc_out}-figures.out && for f in $(sed -n 's/^figure:  //p' ${_rc_out}-figures.out); do test -s $f || exit 1; done && cmp -s ${_rc_out}-figures-report.html ${_rc_out}/figures-run/report.html")
  set_tests_properties(cli_report_figures_lists_the_files_and_leaves_the_report PROPERTIES FIXTURES_REQUIRED rc_attack_train3)
  # `report DIR --figures LINK`, LINK a symbolic link to a folder, was refused as "exists and is not
  # a folder" (exit 3); it writes into the link's target, the link kept, as `report DIR` does.
  add_test(NAME cli_report_figures_writes_through_a_link_to_a_folder
    COMMAND sh -c "rm -rf ${_rc_out}/fig-link-run ${_rc_out}/fig-link-target ${_rc_out}/fig-link && cp -r ${_rc_out}/attack-train3 ${_rc_out}/fig-link-run && mkdir ${_rc_out}/fig-link-target && ln -s fig-link-target ${_rc_out}/fig-link && $<TARGET_FILE:railcosim> report ${_rc_out}/fig-link-run --figures ${_rc_out}/fig-link > ${_rc_out}-fig-link.out && test -L ${_rc_out}/fig-link && test -s ${_rc_out}/fig-link-target/fig10-position-error.svg && grep -qx 'figure:  ${_rc_out}/fig-link/fig10-position-error.svg' ${_rc_out}-fig-link.out")
  set_tests_properties(cli_report_figures_writes_through_a_link_to_a_folder PROPERTIES FIXTURES_REQUIRED rc_attack_train3)
  # One command for the paper's figure set of a scenario: `run --figures`; a folder that is not
  # ours is refused before the run (exit 3, no run folder, the folder untouched).
  add_test(NAME cli_run_figures_writes_the_papers_figure_set_in_one_command
    COMMAND sh -c "rm -rf ${_rc_out}/fig-run ${_rc_out}/fig-set ${_rc_out}/fig-mine ${_rc_out}/fig-run2 && $<TARGET_FILE:railcosim> run ${PROJECT_SOURCE_DIR}/scenarios/paper/attack-train3.yaml --out ${_rc_out}/fig-run --figures ${_rc_out}/fig-set > /dev/null && for f in fig09-velocity-error fig10-position-error fig11-velocity fig12-position fig13-trigger-interval; do test -s ${_rc_out}/fig-set/$f.svg || exit 1; done && mkdir -p ${_rc_out}/fig-mine && echo mine > ${_rc_out}/fig-mine/notes.txt && { $<TARGET_FILE:railcosim> run ${PROJECT_SOURCE_DIR}/scenarios/paper/attack-train3.yaml --out ${_rc_out}/fig-run2 --figures ${_rc_out}/fig-mine 2> ${_rc_out}-fig-mine.err; test $? -eq 3; } && test ! -e ${_rc_out}/fig-run2 && test \"$(cat ${_rc_out}/fig-mine/notes.txt)\" = mine && grep -q 'did not write figures into' ${_rc_out}-fig-mine.err")
  # `run --out X --figures X`: refused before the run (it ran, wrote X whole, then exited 3).
  add_test(NAME cli_run_figures_into_the_run_folder_is_refused_before_the_run
    COMMAND sh -c "rm -rf ${_rc_out}/fig-same && { $<TARGET_FILE:railcosim> run ${PROJECT_SOURCE_DIR}/scenarios/paper/no-attack.yaml --set simulation.duration=1 --out ${_rc_out}/fig-same --figures ${_rc_out}/fig-same/ 2> ${_rc_out}-fig-same.err; test $? -eq 3; } && test ! -e ${_rc_out}/fig-same && grep -q \"is the run's own folder (--out ${_rc_out}/fig-same)\" ${_rc_out}-fig-same.err")
  # The run's report is the one `report DIR` makes of its folder, with outputs.files leaving out
  # timeseries.csv (the run's report had the time plots, the folder's did not).
  add_test(NAME cli_run_report_is_the_report_of_its_folder_without_timeseries
    COMMAND sh -c "rm -rf ${_rc_out}/no-ts ${_rc_out}/no-ts-copy && $<TARGET_FILE:railcosim> run ${PROJECT_SOURCE_DIR}/scenarios/paper/attack-train3.yaml --set simulation.duration=40 --set 'outputs.files=[events, packets]' --out ${_rc_out}/no-ts > /dev/null && cp -r ${_rc_out}/no-ts ${_rc_out}/no-ts-copy && $<TARGET_FILE:railcosim> report ${_rc_out}/no-ts-copy > /dev/null && cmp ${_rc_out}/no-ts/report.md ${_rc_out}/no-ts-copy/report.md && cmp ${_rc_out}/no-ts/report.html ${_rc_out}/no-ts-copy/report.html && grep -q 'timeseries.csv was not written' ${_rc_out}/no-ts/report.html")
  # tools/check-output-identity.sh: a copy of the binary under another path writes the same files
  # (the version, wall time and binary path masked); a run with another seed is told apart (exit
  # 1, the differing files named: on the realistic network the seed changes the data files too).
  add_test(NAME identity_check_finds_a_binary_and_its_copy_identical
    COMMAND sh -c "mkdir -p ${_rc_out}/identity && cp $<TARGET_FILE:railcosim> ${_rc_out}/identity/railcosim-copy && ${PROJECT_SOURCE_DIR}/tools/check-output-identity.sh --base $<TARGET_FILE:railcosim> --new ${_rc_out}/identity/railcosim-copy ${PROJECT_SOURCE_DIR}/scenarios/paper/attack-train3.yaml > ${_rc_out}-identity.out && grep -q '^attack-train3: 8 files, identical$' ${_rc_out}-identity.out && grep -q '^1 scenarios, 8 files compared, 0 differing, 0 failed runs, 0 not compared$' ${_rc_out}-identity.out")
  # The same binary with another version string (what two builds of one source differ by).
  add_test(NAME identity_check_masks_the_version
    COMMAND sh -c "mkdir -p ${_rc_out}/identity && ${PROJECT_SOURCE_DIR}/test/outputs/copy-with-other-version.py $<TARGET_FILE:railcosim> ${_rc_out}/identity/railcosim-other-version && ${PROJECT_SOURCE_DIR}/tools/check-output-identity.sh --base $<TARGET_FILE:railcosim> --new ${_rc_out}/identity/railcosim-other-version ${PROJECT_SOURCE_DIR}/scenarios/paper/attack-train3.yaml > ${_rc_out}-identity-version.out && grep -q '^attack-train3: 8 files, identical$' ${_rc_out}-identity-version.out")
  add_test(NAME identity_check_tells_another_seed_apart
    COMMAND sh -c "RAILCOSIM=$<TARGET_FILE:railcosim> ${PROJECT_SOURCE_DIR}/tools/check-output-identity.sh --base $<TARGET_FILE:railcosim> --new ${PROJECT_SOURCE_DIR}/test/outputs/run-with-seed-2.sh ${PROJECT_SOURCE_DIR}/scenarios/what-if/realistic-gsmr.yaml > ${_rc_out}-identity-seed.out; test $? -eq 1 && grep -q '^realistic-gsmr: 8 files, DIFFERENT: .*packets.csv.*timeseries.csv' ${_rc_out}-identity-seed.out")
  find_program(RAILCOSIM_CHROMIUM NAMES chromium chromium-browser)
  if(RAILCOSIM_CHROMIUM)
    add_test(NAME report_renders_in_headless_chromium
      COMMAND ${PROJECT_SOURCE_DIR}/tools/check-report.sh ${_rc_out}/attack-train3/report.html)
    set_tests_properties(report_renders_in_headless_chromium PROPERTIES FIXTURES_REQUIRED rc_attack_train3 TIMEOUT 300)
  endif()
  # The report of 50 trains (scenarios/what-if/fifty-trains.yaml) must fit the page as well. Not
  # in the sanitizer build: a check of the page, and the run alone took a minute there
  # (ShippedScenarios runs fifty-trains under the sanitizers too).
  if(RAILCOSIM_CHROMIUM AND NOT RAILCOSIM_SANITIZE)
    add_test(NAME cli_run_fifty_trains
      COMMAND $<TARGET_FILE:railcosim> run ${PROJECT_SOURCE_DIR}/scenarios/what-if/fifty-trains.yaml --out ${_rc_out}/fifty-trains --force)
    set_tests_properties(cli_run_fifty_trains PROPERTIES FIXTURES_SETUP rc_fifty_trains TIMEOUT 300)
    add_test(NAME report_of_fifty_trains_renders_in_headless_chromium
      COMMAND ${PROJECT_SOURCE_DIR}/tools/check-report.sh ${_rc_out}/fifty-trains/report.html)
    set_tests_properties(report_of_fifty_trains_renders_in_headless_chromium PROPERTIES FIXTURES_REQUIRED rc_fifty_trains TIMEOUT 300)
  endif()
endif()
# A line of 10^4 followers (sparse network, linear set-up): the scenario validates and runs with
# the command line, and every train is in summary.json with 21 decisions (the hello at t = 0 and
# the 20 evaluations at 0.1 .. 2 s). The scenario comes from scale_benchmark,
# which is built in the release presets only.
if(TARGET railcosim AND TARGET scale_benchmark)
  set(_big ${PROJECT_BINARY_DIR}/test-outputs-cli/chain-10000)
  add_test(NAME cli_ten_thousand_followers_validate_and_run
    COMMAND sh -c "mkdir -p ${PROJECT_BINARY_DIR}/test-outputs-cli && $<TARGET_FILE:scale_benchmark> --write-scenario 10000 --duration 2 --sampling-period 0.1 --record-period 1 > ${_big}.yaml && $<TARGET_FILE:railcosim> validate ${_big}.yaml | grep -q '10000 followers' && $<TARGET_FILE:railcosim> run ${_big}.yaml --no-report --out ${_big} --force > /dev/null && grep -q '\"outcome\": \"completed\"' ${_big}/summary.json && test $(grep -c '\"samples\": 21,' ${_big}/summary.json) -ge 10000")
  set_tests_properties(cli_ten_thousand_followers_validate_and_run PROPERTIES TIMEOUT 300)
  # tools/bench/scale-side-by-side.sh: its ratios, figures per doubling, real-time factors, RSS
  # fit and speed-ups follow from the medians it prints (small runs of the benchmark, 3 rounds).
  add_test(NAME scale_side_by_side_summary_follows_from_its_medians
    COMMAND python3 ${PROJECT_SOURCE_DIR}/test/outputs/check-scale-side-by-side.py
            ${PROJECT_SOURCE_DIR}/tools/bench/scale-side-by-side.sh $<TARGET_FILE:scale_benchmark>)
endif()
# packets.pcap through the Wireshark dissector (tools/wireshark/railcosim.lua), when Debian's
# tshark is installed (optional: PcapExport.TheWiresharkDissectorNamesTheFields is skipped without).
find_program(RAILCOSIM_TSHARK_PROGRAM tshark)
if(RAILCOSIM_TSHARK_PROGRAM)
  target_compile_definitions(test_outputs PRIVATE RAILCOSIM_TSHARK="${RAILCOSIM_TSHARK_PROGRAM}")
endif()
