#pragma once
// Writing mono audio as a 16-bit PCM WAV file (`jali say --wav`). The file is encoded in memory
// by libsndfile, then written through a StagedFile (staged_file.h), like every other output:
// a failure leaves neither a temporary nor a half-written file.
#include <span>
#include <string>

namespace jali {

// Throws InputError naming `path` if the audio cannot be encoded or the file written.
void write_wav_file(const std::string& path, std::span<const float> samples, int sample_rate);

}  // namespace jali
