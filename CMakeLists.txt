cmake_minimum_required(VERSION 3.25)
project(jali-rt VERSION 0.1.0 LANGUAGES C CXX)

# One library per folder (docs/architecture.md); which folder may include which is written
# once, in cmake/include_rules.txt, and checked by the include_rules test.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(JALI_BUILD_TESTS "Build the Catch2 test suites" ON)
option(JALI_BUILD_BENCHMARKS "Build the Google Benchmark microbenchmarks" ON)
set(JALI_SANITIZE "" CACHE STRING "Sanitizers for every target: '', 'address,undefined' or 'thread'")

if(JALI_SANITIZE)
  add_compile_options(-fsanitize=${JALI_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=${JALI_SANITIZE})
endif()
add_compile_options(-Wall -Wextra -Wpedantic)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(EmbedText)
include(JaliLibrary)

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(kissfft REQUIRED CONFIG COMPONENTS SHARED float)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
pkg_check_modules(PORTAUDIO REQUIRED IMPORTED_TARGET portaudio-2.0)
pkg_check_modules(RTAUDIO REQUIRED IMPORTED_TARGET rtaudio)
pkg_check_modules(ESPEAK_NG REQUIRED IMPORTED_TARGET espeak-ng)
# Debian's pocketsphinx.pc names /usr/include/sphinxbase, which the multiarch sphinxbase package
# moved; keep only the include directories that exist.
pkg_check_modules(POCKETSPHINX REQUIRED pocketsphinx sphinxbase)
add_library(pocketsphinx_deps INTERFACE)
foreach(dir IN LISTS POCKETSPHINX_INCLUDE_DIRS)
  if(EXISTS "${dir}")
    target_include_directories(pocketsphinx_deps SYSTEM INTERFACE "${dir}")
  endif()
endforeach()
target_link_libraries(pocketsphinx_deps INTERFACE ${POCKETSPHINX_LINK_LIBRARIES})

# Header-only lock-free queues from Debian (moodycamel).
add_library(moodycamel INTERFACE)
target_include_directories(moodycamel SYSTEM INTERFACE /usr/include/concurrentqueue /usr/include/readerwriterqueue)

add_subdirectory(coarticulation)
add_subdirectory(analysis)
add_subdirectory(net)
add_subdirectory(runtime)
add_subdirectory(tools)

if(JALI_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
