# One Catch2 executable per source library (tests/<folder> tests the library of that folder;
# tests/tools runs the `jali` command), each test case registered with ctest. Helpers shared by
# several suites live in tests/support/. Catch2 v2.13 from Debian.
find_package(Catch2 2 REQUIRED)
include(Catch)
# The test JACK client (support/jack_player.h) and the server probe (support/jack_server.h).
pkg_check_modules(JACK REQUIRED IMPORTED_TARGET jack)

add_library(jali_catch_main OBJECT catch_main.cpp)
target_link_libraries(jali_catch_main PUBLIC Catch2::Catch2)

# The real-time probes (support/realtime_interposer.cpp): count what real-time scopes allocate
# and lock, for the suites that assert it is nothing.
add_library(jali_realtime_probes OBJECT support/realtime_interposer.cpp)
target_include_directories(jali_realtime_probes PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(jali_realtime_probes PUBLIC jali_rt ${CMAKE_DL_LIBS})

set(JALI_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)

# Registers the test cases of suite <name> that match <spec> (all when empty) with ctest, each
# named "<dir>: <test case>", with the given labels (a list) and, with LOCK, the
# devices_and_ports resource lock.
function(jali_register_tests name dir spec labels)
  cmake_parse_arguments(R "LOCK" "" "" ${ARGN})
  string(MAKE_C_IDENTIFIER "${name}_${spec}" list)
  set(properties TIMEOUT 600)
  if(R_LOCK)
    list(APPEND properties RESOURCE_LOCK devices_and_ports)
  endif()
  # An entry never passes without running its test case (catch_main.cpp): a run whose test spec
  # matches nothing fails, and so does every run of a suite with a test case name its entry
  # cannot select (a ';' splits the name here, in a CMake list; '\' and a leading '~' change
  # what Catch selects).
  catch_discover_tests(${name} TEST_PREFIX "${dir}: " TEST_SPEC ${spec} TEST_LIST ${list}
                       EXTRA_ARGS --warn NoAssertions PROPERTIES ${properties})
  # catch_discover_tests passes its properties on as one flat list, which cannot hold a list of
  # labels: they are set by a script of their own, run by ctest after the discovered tests.
  set(script ${CMAKE_CURRENT_BINARY_DIR}/${list}_labels.cmake)
  file(WRITE ${script} "if(${list})\n  set_tests_properties(\${${list}} PROPERTIES LABELS \"${labels}\")\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${script})
endfunction()

# jali_test_suite(<exe> <folder> [THREADED] [TAGGED] [RUNS_JALI] LIBS lib...): the Catch2
# executable of tests/<folder>; every test is labelled with its folder.
# - THREADED: the suite starts threads: its tests are labelled tsan (the ThreadSanitizer pass of
#   tools/scripts/test.sh runs ctest -L '^tsan$') and, as such suites also use devices (the JACK
#   server) and loopback ports, they run one at a time (RESOURCE_LOCK devices_and_ports), in
#   parallel with the other suites.
# - TAGGED: the same per test case, by its tags: [tsan] as a THREADED suite's test,
#   [devices_and_ports] only the lock.
# - RUNS_JALI: the tests run the `jali` binary (JALI_BINARY).
function(jali_test_suite name dir)
  cmake_parse_arguments(S "THREADED;TAGGED;RUNS_JALI" "" "LIBS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  add_executable(${name} ${srcs} $<TARGET_OBJECTS:jali_catch_main>)
  target_link_libraries(${name} PRIVATE Catch2::Catch2 ${S_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE JALI_TEST_DATA="${JALI_TEST_DATA}")
  if(S_RUNS_JALI)
    target_compile_definitions(${name} PRIVATE JALI_BINARY="$<TARGET_FILE:jali>")
    add_dependencies(${name} jali)
  endif()
  if(S_THREADED)
    jali_register_tests(${name} ${dir} "" "${dir};tsan" LOCK)
  elseif(S_TAGGED)
    # "~[.]": a test spec of its own would otherwise take in the hidden tests ([.sweep] ...).
    jali_register_tests(${name} ${dir} "[tsan]~[.]" "${dir};tsan" LOCK)
    jali_register_tests(${name} ${dir} "[devices_and_ports]~[tsan]~[.]" "${dir}" LOCK)
    jali_register_tests(${name} ${dir} "~[devices_and_ports]~[tsan]~[.]" "${dir}")
  else()
    jali_register_tests(${name} ${dir} "" "${dir}")
  endif()
endfunction()

# The pure libraries.
jali_test_suite(coarticulation_tests coarticulation LIBS jali_coarticulation)
jali_test_suite(analysis_tests analysis LIBS jali_analysis kissfft::kissfft-float PkgConfig::SNDFILE)
# The architecture: include lines against cmake/include_rules.txt.
jali_test_suite(architecture_tests architecture)
target_compile_definitions(architecture_tests PRIVATE JALI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The oscdump tests send with the sinks' Publisher.
jali_test_suite(net_tests net THREADED LIBS jali_net jali_sinks)
jali_test_suite(rt_tests rt THREADED LIBS jali_rt jali_realtime_probes)
jali_test_suite(pipeline_tests pipeline THREADED LIBS jali_pipeline)
jali_test_suite(formats_tests formats LIBS jali_formats)
# audio_tests hosts a real JACK client (libjack) that plays audio into the capture tests; the
# corpus audio it plays is read with jali_formats.
jali_test_suite(audio_tests audio THREADED LIBS jali_audio jali_rt jali_formats jali_realtime_probes PkgConfig::JACK)
jali_test_suite(sinks_tests sinks THREADED LIBS jali_sinks jali_rt nlohmann_json::nlohmann_json)
jali_test_suite(engine_tests engine THREADED LIBS jali_engine jali_net jali_realtime_probes PkgConfig::JACK)
jali_test_suite(speech_tests speech THREADED LIBS jali_speech jali_formats)
jali_test_suite(live_tests live THREADED LIBS jali_live jali_net jali_formats)
jali_test_suite(bench_tests bench THREADED LIBS jali_bench)
# The command line: the tests that play into the JACK server, receive the CLI's frames on UDP
# ports or run `jali bench` (SCHED_FIFO workers, a CPU held at SCHED_FIFO 99) are tagged
# [devices_and_ports] and share the threaded suites' lock (an OscReceiver fails a test case not
# tagged so, tools/osc_receiver.h); the file-only ones run free. libjack: the end-to-end delay
# measurement plays through a JACK client of its own (support/jack_player.h).
jali_test_suite(tools_tests tools TAGGED RUNS_JALI LIBS jali_bench jali_live jali_speech jali_audio
  jali_formats jali_pipeline jali_net jali_rt nlohmann_json::nlohmann_json PkgConfig::SNDFILE PkgConfig::JACK)

if(JALI_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/microbench/*.cpp)
  if(bench_srcs)
    add_executable(jali_microbench ${bench_srcs})
    target_link_libraries(jali_microbench PRIVATE jali_bench jali_pipeline jali_formats jali_net jali_analysis
      jali_coarticulation benchmark::benchmark benchmark::benchmark_main)
    target_include_directories(jali_microbench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(jali_microbench PRIVATE JALI_TEST_DATA="${JALI_TEST_DATA}")
  endif()
endif()

# libFuzzer targets (clang only), built and run by tools/scripts/fuzz.sh.
option(JALI_BUILD_FUZZERS "Build the libFuzzer targets in tests/fuzz (needs clang)" OFF)
if(JALI_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
