# One Catch2 executable per source folder (tests mirror the source tree), each test case
# registered with ctest. Catch2 v2.13 from Debian.
find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(jali_catch_main OBJECT catch_main.cpp)
target_link_libraries(jali_catch_main PUBLIC Catch2::Catch2)

set(JALI_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)

add_library(jali_runtime_all INTERFACE)
target_link_libraries(jali_runtime_all INTERFACE jali_bench jali_live jali_engine jali_speech jali_sinks
  jali_audio jali_formats jali_pipeline jali_net jali_rt)

# jali_test_suite(<exe> <folder> [LABELS threaded] [LOCK_TAGGED] LIBS lib...): each test is
# labelled with its folder; the ThreadSanitizer pass of test.sh runs the suites marked threaded
# (runtime, net).
function(jali_test_suite name dir)
  cmake_parse_arguments(S "LOCK_TAGGED" "" "LABELS;LIBS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  add_executable(${name} ${srcs} $<TARGET_OBJECTS:jali_catch_main>)
  target_link_libraries(${name} PRIVATE Catch2::Catch2 ${S_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    JALI_TEST_DATA="${JALI_TEST_DATA}"
    JALI_BINARY="$<TARGET_FILE:jali>")
  add_dependencies(${name} jali)
  # Suites that start threads also use devices (the JACK server) and loopback ports: their
  # tests run one at a time (RESOURCE_LOCK), in parallel with the other suites. LOCK_TAGGED: of
  # this suite, only the tests tagged [devices_and_ports] take the lock.
  # An entry never passes without running its test case (catch_main.cpp): a run whose test spec
  # matches nothing fails, and so does every run of a suite with a test case name its entry
  # cannot select (a ';' splits the name here, in a CMake list; '\' and a leading '~' change
  # what Catch selects).
  set(discover TEST_PREFIX "${dir}: " EXTRA_ARGS --warn NoAssertions)
  set(lock RESOURCE_LOCK devices_and_ports)
  if("threaded" IN_LIST S_LABELS)
    catch_discover_tests(${name} ${discover} PROPERTIES TIMEOUT 600 LABELS ${dir} ${lock})
  elseif(S_LOCK_TAGGED)
    # "~[.]": a test spec of its own would otherwise take in the hidden tests ([.sweep] ...).
    catch_discover_tests(${name} ${discover} TEST_SPEC "[devices_and_ports]~[.]" PROPERTIES TIMEOUT 600 LABELS ${dir} ${lock})
    catch_discover_tests(${name} ${discover} TEST_SPEC "~[devices_and_ports]~[.]" PROPERTIES TIMEOUT 600 LABELS ${dir})
  else()
    catch_discover_tests(${name} ${discover} PROPERTIES TIMEOUT 600 LABELS ${dir})
  endif()
endfunction()

jali_test_suite(coarticulation_tests coarticulation LIBS jali_coarticulation)
# The architecture: include lines against cmake/include_rules.txt.
jali_test_suite(architecture_tests architecture)
target_compile_definitions(architecture_tests PRIVATE JALI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
jali_test_suite(analysis_tests analysis LIBS jali_analysis jali_coarticulation kissfft::kissfft-float PkgConfig::SNDFILE)
jali_test_suite(sources_tests sources LIBS jali_runtime_all)
jali_test_suite(net_tests net LABELS threaded LIBS jali_net jali_sinks)
# runtime_tests hosts a real JACK client (libjack) that plays audio into the capture tests.
pkg_check_modules(JACK REQUIRED IMPORTED_TARGET jack)
jali_test_suite(runtime_tests runtime LABELS threaded LIBS jali_runtime_all PkgConfig::JACK)
jali_test_suite(speech_tests speech LABELS threaded LIBS jali_runtime_all)
# The CLI tests: those that play into the JACK server, receive the CLI's frames on UDP ports or
# run `jali bench` (SCHED_FIFO workers, a CPU held at SCHED_FIFO 99) are tagged
# [devices_and_ports] and share the threaded suites' lock (an OscReceiver fails a test case not
# tagged so, tools/osc_receiver.h); the file-only ones run free. libjack: the end-to-end delay
# measurement plays through a JACK client of its own (runtime/jack_player.h).
jali_test_suite(tools_tests tools LOCK_TAGGED LIBS jali_runtime_all nlohmann_json::nlohmann_json PkgConfig::SNDFILE PkgConfig::JACK)

if(JALI_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  if(bench_srcs)
    add_executable(jali_microbench ${bench_srcs})
    target_link_libraries(jali_microbench PRIVATE jali_runtime_all benchmark::benchmark benchmark::benchmark_main)
    target_compile_definitions(jali_microbench PRIVATE JALI_TEST_DATA="${JALI_TEST_DATA}")
  endif()
endif()

# libFuzzer targets (clang only), built and run by tools/scripts/fuzz.sh.
option(JALI_BUILD_FUZZERS "Build the libFuzzer targets in tests/fuzz (needs clang)" OFF)
if(JALI_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
