# The words every layer shares: media time, phonemes, visemes, frames, aligned speech, audio
# clips, input errors. Includes nothing of the project; every folder may include it.
jali_library(jali_vocabulary ${CMAKE_CURRENT_SOURCE_DIR})
