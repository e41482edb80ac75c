// `jali analyze AUDIO [--step S] [--format tsv|json] [-o OUT]`: per-frame F0, intensity and
// high-frequency intensity (analysis/feature_extractor.h; docs/analysis.md), for checking
// the analysis against Praat or feeding other tools.
//
// tsv: `# ...` header comments (source, down-mix, band, settings), then the column line
// `t f0 intensity_db hf_intensity_db` (tab separated; t = frame centre in seconds, f0 = 0
// when unvoiced; -300 = Praat's digital-silence floor). Written as every command writes its
// output (jali::write_output): staged beside OUT and renamed, so a failed run leaves nothing
// half-written.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/analyse_clip.h"
#include "runtime/formats/audio_file.h"
#include "runtime/formats/output_file.h"
#include "coarticulation/vocabulary/input_error.h"
#include "tools/command.h"

namespace {

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// What `jali analyze` writes, whatever the format.
struct AnalysisReport {
  const std::string& audio_path;
  const jali::AudioClip& clip;
  const jali::AnalysisSummary& summary;
  const std::vector<jali::FeatureFrame>& frames;
  double step;
  bool single_pass;
};

std::string analysis_tsv(const AnalysisReport& r) {
  const jali::AudioClip& clip = r.clip;
  const jali::AnalysisSummary& s = r.summary;
  std::ostringstream out;
  out << "# jali analyze " << r.audio_path << "\n";
  out << "# source: " << clip.source_format << ", " << clip.sample_rate << " Hz, " << clip.source_channels
      << (clip.source_channels == 1 ? " channel" : " channels, down-mixed to mono") << ", "
      << clip.samples.size() << " samples\n";
  out << "# hf band: " << fixed(s.hf_low_hz, 1) << " - " << fixed(s.hf_high_hz, 1) << " Hz\n";
  out << "# step: " << r.step << " s; pitch 75-600 Hz at " << fixed(s.pitch_rate_hz, 1) << " Hz; "
      << (r.single_pass ? "single pass (running peak)" : "two passes (whole-file peak)") << "\n";
  out << "# nonfinite samples (analysed as 0): " << s.nonfinite_samples
      << "; clipped samples: " << s.clipped_samples << "\n";
  out << "t\tf0\tintensity_db\thf_intensity_db\n";
  for (const auto& f : r.frames)
    out << fixed(f.t.seconds, 4) << '\t' << fixed(f.f0_hz, 2) << '\t' << fixed(f.intensity_db, 2) << '\t'
        << fixed(f.hf_intensity_db, 2) << '\n';
  return out.str();
}

std::string analysis_json(const AnalysisReport& r) {
  const jali::AudioClip& clip = r.clip;
  const jali::AnalysisSummary& s = r.summary;
  nlohmann::json j;
  j["source"] = {{"path", r.audio_path},
                 {"format", clip.source_format},
                 {"sample_rate", clip.sample_rate},
                 {"channels", clip.source_channels},
                 {"downmixed", clip.source_channels > 1},
                 {"samples", clip.samples.size()}};
  j["hf_band_hz"] = {s.hf_low_hz, s.hf_high_hz};
  j["step"] = r.step;
  j["pitch_rate_hz"] = s.pitch_rate_hz;
  j["passes"] = r.single_pass ? 1 : 2;
  j["nonfinite_samples"] = s.nonfinite_samples;
  j["clipped_samples"] = s.clipped_samples;
  auto& rows = j["frames"] = nlohmann::json::array();
  for (const auto& f : r.frames)
    rows.push_back({{"t", f.t.seconds},
                    {"f0", f.f0_hz},
                    {"voiced", f.voiced},
                    {"intensity_db", f.intensity_db},
                    {"hf_intensity_db", f.hf_intensity_db}});
  std::ostringstream out;
  out << j.dump(1) << '\n';
  return out.str();
}

int analyze_main(int argc, char** argv) {
  CLI::App app{"Per-frame F0, intensity and high-frequency intensity of a speech file "
               "(Praat-compatible: To Pitch 75-600 Hz, To Intensity 100 Hz)"};
  std::string audio_path, out_path, format = "tsv";
  double step = 0.01;
  bool single_pass = false;
  app.add_option("AUDIO", audio_path, "speech audio (WAV, FLAC, ... anything libsndfile reads)")->required();
  app.add_option("--step", step, "frame step in seconds (0.001 .. 0.05)")->check(CLI::Range(0.001, 0.05));
  app.add_option("--format", format, "tsv or json")->check(CLI::IsMember({"tsv", "json"}));
  app.add_option("-o,--output", out_path, "output file (default: standard output)");
  app.add_flag("--single-pass", single_pass,
               "analyse as a stream would (silence threshold against the running peak) instead of "
               "two passes with the whole file's peak, as Praat does");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  const jali::AudioClip clip = jali::read_audio_file(audio_path);
  jali::FeatureConfig config;
  config.sample_rate = clip.sample_rate;
  config.step = step;
  try {
    config.validate();
  } catch (const std::invalid_argument& e) {
    throw jali::InputError::at(audio_path, 0, e.what());
  }
  jali::AnalysisSummary s;
  const std::vector<jali::FeatureFrame> frames = jali::analyse_clip(clip.samples, config, !single_pass, &s);
  const bool downmixed = clip.source_channels > 1;
  if (downmixed)
    std::fprintf(stderr, "jali analyze: note: %s has %d channels, down-mixed to mono (mean)\n",
                 audio_path.c_str(), clip.source_channels);
  if (s.nonfinite_samples > 0)
    std::fprintf(stderr, "jali analyze: warning: %lld NaN/Inf samples analysed as 0\n",
                 static_cast<long long>(s.nonfinite_samples));

  const AnalysisReport report{audio_path, clip, s, frames, step, single_pass};
  jali::write_output(out_path, format == "tsv" ? analysis_tsv(report) : analysis_json(report));
  return 0;
}

const jali::cli::CommandRegistration registration{
    "analyze", "per-frame F0, intensity and high-frequency intensity of an audio file", analyze_main};

}  // namespace
