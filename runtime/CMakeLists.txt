# The runtime, one library per folder; cmake/include_rules.txt says which folder may include
# which, and the include_rules test checks every include line against it.
add_subdirectory(rt)
add_subdirectory(pipeline)
add_subdirectory(formats)
add_subdirectory(audio)
add_subdirectory(sinks)
add_subdirectory(engine)
add_subdirectory(speech)
add_subdirectory(live)
