// `jali render AUDIO [--phonemes FILE | --transcript FILE | --text "..."]`: the offline path.
// Reads the audio, gets aligned phonemes (tools/render_speech.h: from a file, from a transcript,
// or recognized in the audio when neither is given), runs the same VoicePipeline the streaming
// engine runs (fed the whole file), and writes sparse animator-editable curves (JSON, Maya MEL)
// or per-frame values (CSV, TSV); docs/render.md describes each format.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <map>
#include <string>

#include "runtime/formats/audio_file.h"
#include "runtime/formats/csv_exporter.h"
#include "runtime/formats/json_exporter.h"
#include "runtime/formats/mel_exporter.h"
#include "runtime/formats/output_file.h"
#include "runtime/pipeline/offline_render.h"
#include "tools/command.h"
#include "tools/progress_line.h"
#include "tools/render_speech.h"

namespace {

void print_summary(std::FILE* out, const jali::RenderResult& r, const std::string& audio_path,
                   const jali::AudioClip& clip) {
  std::fprintf(out, "audio      %s: %.3f s, %d Hz, %s%s\n", audio_path.c_str(), r.duration,
               clip.sample_rate, clip.source_format.c_str(),
               clip.source_channels > 1 ? " (down-mixed to mono)" : "");
  std::fprintf(out, "phonemes   %zu events, %zu words, %.3f s of speech (pauses excluded)\n",
               r.phoneme_count, r.word_count, r.speech_seconds);
  std::fprintf(out, "model      %zu articulations, %zu keys on %d viseme curves",
               r.articulations.size(), r.viseme_key_count, jali::kVisemeCount);
  std::fprintf(out, " = %.1f keys per second of speech\n", r.keys_per_speech_second());
  std::fprintf(out, "jali       JA/LI %s; %zu JA keys, %zu LI keys; mean JA %.3f, mean LI %.3f\n",
               r.jali_source.c_str(), r.ja_key_count, r.li_key_count, r.mean_ja, r.mean_li);
  if (r.hf_band_hz) {
    const auto [low, high] = *r.hf_band_hz;
    // docs/analysis.md: 8-20 kHz, or the highest band the sample rate allows, stated in the output.
    const bool full = low == 8000.0 && high == 20000.0;
    std::fprintf(out, "hf band    %.1f - %.1f Hz (high-frequency intensity for LI; %s)\n", low, high,
                 full ? "8-20 kHz" : ("8-20 kHz does not fit " + std::to_string(clip.sample_rate) +
                                      " Hz audio: the highest band it allows").c_str());
  } else {
    std::fprintf(out, "hf band    none (JA/LI not measured from the audio)\n");
  }
  std::fprintf(out, "frames     %zu at %.6g fps\n", r.frames.size(), r.fps);
  // The visemes that carry most of the performance, by peak weight.
  std::multimap<float, int, std::greater<>> peaks;
  for (int v = 0; v < jali::kVisemeCount; ++v) {
    float peak = 0.0f;
    for (const auto& f : r.frames) peak = std::max(peak, f.visemes[v]);
    if (peak > 0.0f) peaks.emplace(peak, v);
  }
  std::fprintf(out, "peaks     ");
  int shown = 0;
  for (auto [peak, v] : peaks) {
    if (shown++ == 8) break;
    const auto name = jali::viseme_name(static_cast<jali::Viseme>(v));
    std::fprintf(out, " %.*s %.2f", static_cast<int>(name.size()), name.data(), peak);
  }
  std::fprintf(out, "\n");
  if (r.counters.phonemes_rejected)
    std::fprintf(out, "warning    %llu phoneme events rejected by the solver\n",
                 static_cast<unsigned long long>(r.counters.phonemes_rejected));
}

void print_audit(std::FILE* out, const jali::AuditSummary& a) {
  std::fprintf(out, "audit      %-40s  held / checked   share\n", "constraint");
  for (const auto& row : a.rows) {
    // A constraint with nothing to check in this speech (no f or v, say) has no share.
    char share[16] = "    n/a";
    if (row.checked) std::snprintf(share, sizeof share, "%6.1f %%", 100.0 * row.held / row.checked);
    std::fprintf(out, "audit      %-40s %5zu / %-7zu %s\n", row.name.c_str(), row.held, row.checked, share);
  }
  for (const auto& miss : a.misses) std::fprintf(out, "audit      miss: %s\n", miss.c_str());
}

// The render in --format: json (curves), csv / tsv (per frame) or mel (Maya keys at `fps`).
std::string format_render(const std::string& format, const jali::RenderResult& result, jali::MelOptions mel,
                          double fps, bool with_frames) {
  if (format == "csv") return jali::frames_to_csv(result.frames);
  if (format == "tsv") return jali::frames_to_tsv(result.frames);
  if (format == "mel") {
    mel.fps = fps;
    return jali::channels_to_mel(result.channels, mel);
  }
  return jali::render_to_json(result, with_frames);
}

int run_render(int argc, char** argv) {
  CLI::App app{"Render aligned speech to JALI viseme curves (offline)", "jali render"};
  std::string audio_path, phoneme_path, transcript_path, text, speech_model, recognizer, out_path,
      format = "json", stats = "global";
  jali::RenderOptions options;
  bool with_frames = false, summary = false, audit = false, constant_jali = false;
  std::optional<float> ja, li;
  jali::MelOptions mel;
  app.add_option("AUDIO", audio_path, "speech audio file (WAV, FLAC, ...; read with libsndfile)")->required();
  auto* phonemes_opt = app.add_option("--phonemes", phoneme_path,
                                      "aligned phonemes: Praat TextGrid (MFA) or JSON lines (with no phoneme "
                                      "source, the words are recognized from the audio)");
  auto* transcript_opt = app.add_option(
      "--transcript", transcript_path,
      "a text file with what is said: phonemes from espeak-ng, aligned to the audio by pocketsphinx");
  auto* text_opt = app.add_option("--text", text, "the same, with the text on the command line");
  phonemes_opt->excludes(transcript_opt)->excludes(text_opt);
  transcript_opt->excludes(text_opt);
  app.add_option("--speech-model", speech_model,
                 "pocketsphinx model directory for --transcript / --text / recognition (default: Debian's "
                 "pocketsphinx-en-us, /usr/share/pocketsphinx/model/en-us)")
      ->excludes(phonemes_opt);
  app.add_option("--recognizer", recognizer,
                 "audio only: recognition settings, key=value,... (docs/recognition.md, \"Audio only\")")
      ->excludes(phonemes_opt)
      ->excludes(transcript_opt)
      ->excludes(text_opt);
  app.add_option("--fps", options.fps, "frames per second of per-frame output")->check(CLI::Range(1.0, 1000.0));
  app.add_option("--format", format, "output format: json (curves), csv / tsv (per frame), mel (Maya)")
      ->check(CLI::IsMember({"json", "csv", "tsv", "mel"}));
  app.add_option("-o,--output", out_path, "output file ('-' = stdout; default stdout unless --summary/--audit)");
  app.add_flag("--frames", with_frames, "json: include per-frame values");
  app.add_option("--ja", ja, "JA (jaw) override for the whole clip, 0..1")->check(CLI::Range(0.0, 1.0));
  app.add_option("--li", li, "LI (lip) override for the whole clip, 0..1")->check(CLI::Range(0.0, 1.0));
  app.add_flag("--constant-jali", constant_jali, "no audio-driven JA/LI: the paper's Fig. 4 values 0.333/0.5");
  app.add_option("--stats", stats, "JA/LI statistics: over the whole clip (paper) or running (as streaming)")
      ->check(CLI::IsMember({"global", "running"}));
  app.add_flag("--summary", summary, "print a short summary to stderr (stdout when no output is written)");
  app.add_flag("--audit", audit, "check the articulation constraints at every bilabial, labiodental, sibilant");
  app.add_option("--mel-node", mel.node, "mel: rig node to key");
  app.add_option("--mel-prefix", mel.attribute_prefix, "mel: prefix of the keyed attribute names");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  jali::cli::ProgressLine progress("jali render");
  const jali::AudioClip clip = jali::read_audio_file(audio_path);
  const jali::AlignedSpeech speech = jali::cli::render_speech(
      clip, {phoneme_path, transcript_path, text, speech_model, recognizer}, progress);
  options.ja_override = ja;
  options.li_override = li;
  options.audio_driven_jali = !constant_jali;
  options.stats = stats == "running" ? jali::StatsMode::Running : jali::StatsMode::Global;
  options.audit = audit;
  progress.update("rendering", -1.0);
  const jali::RenderResult result = jali::render_aligned_speech(clip, speech, options);
  progress.clear();
  // Broken audio is worth a warning whatever was asked for (the frames there are silence).
  if (result.counters.nonfinite_samples > 0)
    std::fprintf(stderr, "jali render: warning: %s: %llu NaN/Inf audio samples analysed as silence\n",
                 audio_path.c_str(), static_cast<unsigned long long>(result.counters.nonfinite_samples));
  if (result.counters.pulses_dropped > 0)
    std::fprintf(stderr, "jali render: warning: %llu motion-curve pulses did not fit the frame sampler; frames near them are wrong\n",
                 static_cast<unsigned long long>(result.counters.pulses_dropped));

  const bool write = !out_path.empty() || (!summary && !audit);
  if (write) jali::write_output(out_path, format_render(format, result, mel, options.fps, with_frames));
  std::FILE* report = write && (out_path.empty() || out_path == "-") ? stderr : stdout;
  if (summary) print_summary(report, result, audio_path, clip);
  if (audit && result.audit) print_audit(report, *result.audit);
  return 0;
}

const jali::cli::CommandRegistration kRegistration{
    "render", "render aligned speech to sparse JALI curves / per-frame values (offline)", run_render};

}  // namespace
