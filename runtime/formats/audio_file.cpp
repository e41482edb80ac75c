#include "runtime/formats/audio_file.h"

#include <sndfile.h>

#include <filesystem>
#include <memory>

#include "coarticulation/vocabulary/input_error.h"

namespace jali {

namespace {

std::string describe_format(int format) {
  SF_FORMAT_INFO info{};
  std::string out;
  // SFC_GET_FORMAT_INFO looks a format value up (SFC_GET_FORMAT_MAJOR would take an index).
  info.format = format & SF_FORMAT_TYPEMASK;
  if (sf_command(nullptr, SFC_GET_FORMAT_INFO, &info, sizeof(info)) == 0) out = info.name;
  info = SF_FORMAT_INFO{};
  info.format = format & SF_FORMAT_SUBMASK;
  if (sf_command(nullptr, SFC_GET_FORMAT_INFO, &info, sizeof(info)) == 0) {
    if (!out.empty()) out += ", ";
    out += info.name;
  }
  return out;
}

}  // namespace

AudioClip read_audio_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError::at(path, 0, "no such audio file");
  if (std::filesystem::is_directory(path, ec))
    throw InputError::at(path, 0, "expected an audio file, found a directory");

  SF_INFO info{};
  std::unique_ptr<SNDFILE, int (*)(SNDFILE*)> file(sf_open(path.c_str(), SFM_READ, &info), sf_close);
  if (!file)
    throw InputError::at(path, 0,
                         std::string("not a readable audio file (") + sf_strerror(nullptr) + ")");
  if (info.channels < 1 || info.frames < 0)
    throw InputError::at(path, 0, "audio file declares no channels");
  if (info.samplerate < 8000 || info.samplerate > 192000)
    throw InputError::at(path, 0,
                         "sample rate " + std::to_string(info.samplerate) +
                             " Hz is outside the supported 8000..192000 Hz");

  AudioClip clip;
  clip.sample_rate = info.samplerate;
  clip.source_channels = info.channels;
  clip.source_format = describe_format(info.format);

  const auto frames = static_cast<std::size_t>(info.frames);
  std::vector<float> interleaved(frames * static_cast<std::size_t>(info.channels));
  const sf_count_t got = sf_readf_float(file.get(), interleaved.data(), info.frames);
  if (got < 0 || static_cast<std::size_t>(got) != frames)
    throw InputError::at(path, 0,
                         "audio data ends early: read " + std::to_string(got) + " of " +
                             std::to_string(frames) + " frames");

  clip.samples.resize(frames);
  const int ch = info.channels;
  for (std::size_t i = 0; i < frames; ++i) {
    float sum = 0.0f;
    for (int c = 0; c < ch; ++c) sum += interleaved[i * ch + c];
    clip.samples[i] = sum / static_cast<float>(ch);
  }
  return clip;
}

}  // namespace jali
