#pragma once
// A whole clip of speech audio in memory: mono float samples at the rate they were stored
// at. What the file readers produce and the offline pipeline and recognizers consume.
#include <string>
#include <vector>

namespace jali {

struct AudioClip {
  std::vector<float> samples;  // mono
  int sample_rate = 0;         // Hz, as stored in the file (never resampled)
  int source_channels = 0;     // channels in the file before down-mixing
  std::string source_format;   // e.g. "WAV PCM 16-bit"

  double duration_seconds() const {
    return sample_rate > 0 ? static_cast<double>(samples.size()) / sample_rate : 0.0;
  }
};

}  // namespace jali
