#pragma once
// Writing JSON lines of phoneme events (schema: docs/phoneme-events.md), the files
// read_phoneme_events_jsonl* (phoneme_events_jsonl.h) reads back: `jali say --phonemes-out` and
// `jali stream --phonemes-out`. The text is returned whole; write it with write_output
// (output_file.h), which stages it so a failure leaves no half-written file.
#include <span>
#include <string>
#include <string_view>

#include "coarticulation/vocabulary/aligned_speech.h"
#include "coarticulation/vocabulary/phoneme.h"

namespace jali {

// One line per event of `speech`, in Apple notation (paper Table 4; pauses as "sil"), each
// vowel with its "stress", each phoneme of a word with "word", "word_index" (its index in
// speech.words) and "destressed"; times in seconds, exact (the shortest decimal that reads back
// as the same double). `comment`, if not empty, is written first as a '#' line.
//   {"phoneme":"p","notation":"apple","start":0.04,"end":0.08,"word":"Peter","word_index":0,"destressed":false}
std::string phoneme_events_to_jsonl(const AlignedSpeech& speech, std::string_view comment = {});

// Recognized events: one line per event, its ARPAbet label with stress ("AH1"; pauses "sil"),
// start and end, and "available" = `available_seconds[i]`, the media time the recognizer had it
// (one per event); "stress_known":false on events whose stress the source did not know; times to
// the microsecond, no words.
//   {"phoneme":"AA0","start":0.037812,"end":0.187812,"available":0.313469,"stress_known":false}
// Throws std::invalid_argument unless there is one available time per event.
std::string recognized_events_to_jsonl(std::span<const PhonemeEvent> events,
                                       std::span<const double> available_seconds);

}  // namespace jali
