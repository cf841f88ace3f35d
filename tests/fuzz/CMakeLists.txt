# libFuzzer targets, one per reader entry (reader_entry.cc): fuzz_<name>. Configured only with MOCAP_FUZZ
# (preset `fuzz`); ./run.sh fuzz builds and runs them (tools/fuzz.sh).
set(mocap_fuzz_entry_names c3d trc bvh asf amc rig_json model_json scenario_json take markers_csv angles_csv
    qualisys toml openpose osim index_bin template_json png_blobs)
add_custom_target(fuzz_targets)
foreach(entry IN LISTS mocap_fuzz_entry_names)
  add_executable(fuzz_${entry} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_target.cc)
  target_compile_definitions(fuzz_${entry} PRIVATE MOCAP_FUZZ_ENTRY="${entry}")
  target_link_libraries(fuzz_${entry} PRIVATE mocap_fuzz_entries)
  target_link_options(fuzz_${entry} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzz_targets fuzz_${entry})
endforeach()
