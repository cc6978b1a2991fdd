# libFuzzer programs, one per reader (the `fuzz` preset: clang with -fsanitize=fuzzer-no-link,address,
# undefined on everything, -fsanitize=fuzzer on these). readers.hpp holds what each one does; a
# crash, hang, leak, sanitizer report or any exception but InputError is a finding. scripts/fuzz runs
# them; tests/fuzz_regressions_test.cpp replays every finding in the normal builds.
set(GDCBF_FUZZ_READERS mdp_json prism drn grid_map gen_spec dataset_triples solution train_config dataset_h5 checkpoint_h5)
foreach(reader IN LISTS GDCBF_FUZZ_READERS)
  add_executable(fuzz_${reader} fuzz_target.cpp)
  target_compile_definitions(fuzz_${reader} PRIVATE GDCBF_FUZZ_READER="${reader}")
  target_link_libraries(fuzz_${reader} PRIVATE gdcbf::tabular gdcbf::neural)
  target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
endforeach()
