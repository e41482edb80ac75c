# libFuzzer targets (clang only). Built by tools/scripts/fuzz.sh, which configures the project in
# build/fuzz with clang, -DJALI_BUILD_FUZZERS=ON and ASan+UBSan, and runs each target for a
# bounded time on a copy of its seed corpus (tests/fuzz/corpus/<target without fuzz_>).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "JALI_BUILD_FUZZERS needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
foreach(target fuzz_osc_decode fuzz_ingest fuzz_retarget_map fuzz_phoneme_jsonl fuzz_textgrid)
  add_executable(${target} ${CMAKE_CURRENT_SOURCE_DIR}/${target}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
foreach(target fuzz_osc_decode fuzz_ingest fuzz_retarget_map)
  target_link_libraries(${target} PRIVATE jali_net)
endforeach()
foreach(target fuzz_phoneme_jsonl fuzz_textgrid)
  target_link_libraries(${target} PRIVATE jali_formats)
endforeach()
