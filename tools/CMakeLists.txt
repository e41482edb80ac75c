# The `jali` command line: main.cpp dispatches to one file per subcommand (*_command.cpp).
add_subdirectory(bench)
file(GLOB JALI_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(jali ${JALI_TOOL_SOURCES})
target_include_directories(jali PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(jali PRIVATE jali_bench jali_live jali_engine jali_speech jali_sinks jali_audio
  jali_formats jali_pipeline jali_net jali_rt CLI11::CLI11 nlohmann_json::nlohmann_json)
