# The JALI model, pure: no I/O, threads or clocks. Model tables live in data/ and are
# embedded at build time (jali_embed_text), so the library reads no files.
add_subdirectory(vocabulary)
jali_library(jali_coarticulation ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jali_coarticulation PUBLIC jali_vocabulary)
foreach(table arpabet.tsv ipa.tsv espeak.tsv function_words.txt visemes.tsv viseme_parts.tsv
              onsets.tsv)
  string(REPLACE "." "_" symbol ${table})
  jali_embed_text(TARGET jali_coarticulation FILE ${CMAKE_CURRENT_SOURCE_DIR}/data/${table}
                  SYMBOL ${symbol})
endforeach()
