#pragma once
// A Praat TextGrid as written in the file: tiers of intervals or points, with the line where
// each item starts (for error messages). Reading only checks the syntax and that every time
// is a finite number; what the times mean (order, overlaps, tier roles) is checked by
// the phoneme reader for the tiers it uses, so a broken tier that nobody uses cannot fail a file.
// Load time only; throws InputError.
#include <string>
#include <string_view>
#include <vector>

namespace jali {

struct TextGridInterval {
  double xmin = 0.0;  // seconds
  double xmax = 0.0;  // seconds
  std::string text;   // UTF-8 label, "" = empty
  long line = 0;      // line of the interval's xmin
  long text_line = 0; // line where its label starts
};

struct TextGridPoint {
  double time = 0.0;  // seconds
  std::string mark;
  long line = 0;
};

struct TextGridTier {
  enum class Kind { Interval, Point };
  Kind kind = Kind::Interval;  // "IntervalTier" / "TextTier" (Praat's name for point tiers)
  std::string name;
  double xmin = 0.0;
  double xmax = 0.0;
  long line = 0;  // line of the tier's class
  std::vector<TextGridInterval> intervals;  // IntervalTier
  std::vector<TextGridPoint> points;        // TextTier
};

struct TextGrid {
  enum class Format { Long, Short };
  Format format = Format::Long;
  double xmin = 0.0;
  double xmax = 0.0;
  std::vector<TextGridTier> tiers;
};

// Parses the long or the short text format (told apart by whether the first value after the
// header carries its `xmin =` label). Long format: every value must carry its own label
// (`xmax = 1.5`, `intervals: size = 3`), so a missing or misplaced line is reported where it
// happens. Short format: values only. `!` comments are allowed in both.
// `origin` names the text in messages ("talk.TextGrid:14: expected ...").
TextGrid parse_textgrid_structure(std::string_view utf8_text, const std::string& origin);

}  // namespace jali
