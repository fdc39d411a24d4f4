# libFuzzer targets (RAILCOSIM_FUZZ, preset `fuzz`; run them with tools/fuzz.sh). Each target is
# one fuzz_<name>.cpp with LLVMFuzzerTestOneInput, seeded from corpus/<name>/.
foreach(target fuzz_scenario_loader fuzz_message_codec fuzz_run_folder)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${target} PRIVATE railcosim_warnings)
endforeach()
target_link_libraries(fuzz_scenario_loader PRIVATE railcosim_scenarios)
target_link_libraries(fuzz_message_codec PRIVATE railcosim_net)
target_link_libraries(fuzz_run_folder PRIVATE railcosim_outputs)

# Writes the seed corpus (encoded messages, a short run's summary.json and CSV heads, resolved
# shipped scenarios) into test/fuzz/corpus/; run once by hand, its output is committed.
add_executable(fuzz_corpus_gen corpus_gen.cpp)
target_link_libraries(fuzz_corpus_gen PRIVATE railcosim_outputs railcosim_warnings)
target_link_options(fuzz_corpus_gen PRIVATE -fsanitize=address,undefined)
