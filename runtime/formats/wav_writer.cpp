#include "runtime/formats/wav_writer.h"

#include <sndfile.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <utility>

#include "coarticulation/vocabulary/input_error.h"
#include "runtime/formats/staged_file.h"

namespace jali {

namespace {

// libsndfile's virtual I/O over a growing byte string: it writes the header, the samples, then
// seeks back to fill in the sizes when closed.
struct MemoryFile {
  std::string bytes;
  sf_count_t position = 0;
};

sf_count_t memory_length(void* user) {
  return static_cast<sf_count_t>(static_cast<MemoryFile*>(user)->bytes.size());
}

sf_count_t memory_seek(sf_count_t offset, int whence, void* user) {
  auto& f = *static_cast<MemoryFile*>(user);
  const sf_count_t base = whence == SEEK_SET   ? 0
                          : whence == SEEK_CUR ? f.position
                                               : static_cast<sf_count_t>(f.bytes.size());
  f.position = std::max<sf_count_t>(0, base + offset);
  return f.position;
}

sf_count_t memory_read(void* out, sf_count_t count, void* user) {
  auto& f = *static_cast<MemoryFile*>(user);
  const auto size = static_cast<sf_count_t>(f.bytes.size());
  const sf_count_t n = std::clamp<sf_count_t>(size - f.position, 0, count);
  if (n > 0) std::memcpy(out, f.bytes.data() + f.position, static_cast<std::size_t>(n));
  f.position += n;
  return n;
}

sf_count_t memory_write(const void* in, sf_count_t count, void* user) {
  auto& f = *static_cast<MemoryFile*>(user);
  const auto end = static_cast<std::size_t>(f.position + count);
  if (end > f.bytes.size()) f.bytes.resize(end);
  std::memcpy(f.bytes.data() + f.position, in, static_cast<std::size_t>(count));
  f.position += count;
  return count;
}

sf_count_t memory_tell(void* user) { return static_cast<MemoryFile*>(user)->position; }

std::string encode_wav(const std::string& path, std::span<const float> samples, int sample_rate) {
  SF_VIRTUAL_IO io{memory_length, memory_seek, memory_read, memory_write, memory_tell};
  MemoryFile memory;
  SF_INFO info{};
  info.samplerate = sample_rate;
  info.channels = 1;
  info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  std::unique_ptr<SNDFILE, int (*)(SNDFILE*)> file(sf_open_virtual(&io, SFM_WRITE, &info, &memory), sf_close);
  if (!file) throw InputError::at(path, 0, std::string("cannot encode WAV audio: ") + sf_strerror(nullptr));
  const auto frames = static_cast<sf_count_t>(samples.size());
  if (sf_writef_float(file.get(), samples.data(), frames) != frames)
    throw InputError::at(path, 0, std::string("cannot encode WAV audio: ") + sf_strerror(file.get()));
  file.reset();  // sf_close writes the final header sizes
  return std::move(memory.bytes);
}

}  // namespace

void write_wav_file(const std::string& path, std::span<const float> samples, int sample_rate) {
  const std::string bytes = encode_wav(path, samples, sample_rate);
  StagedFile file(path);
  file.append(bytes);
  file.commit();
}

}  // namespace jali
