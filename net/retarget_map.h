#pragma once
// Retargeting maps: from a JALI frame (21 viseme weights, JA, LI, jaw) to the channels of a
// receiver's rig (VRM presets, ARKit blendshapes, Oculus visemes, or a user's own names).
//
// A map is a text file a user can copy and edit (format in docs/profiles.md):
//     # comment
//     A = 1.0*Ah + 0.9*Aa + 0.5*Uh          channel = sum of weight*source terms
//     sil = 1 - Ah - Aa - ...                a bare number is a constant term
// Sources: the viseme names in table order (coarticulation/viseme.h), JA, LI, jaw, and numbers.
// Each channel is clamped to 0..1. Loading validates everything and throws jali::InputError
// "file:line: what was expected"; applying it is one matrix-vector product per frame.
#include <Eigen/Core>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "coarticulation/vocabulary/frame.h"

namespace jali::net {

// Input vector layout: x = [visemes (table order), JA, LI, jaw, 1].
inline constexpr int kRetargetInputs = kVisemeCount + 4;
inline constexpr int kInputJa = kVisemeCount;
inline constexpr int kInputLi = kVisemeCount + 1;
inline constexpr int kInputJaw = kVisemeCount + 2;
inline constexpr int kInputOne = kVisemeCount + 3;
inline constexpr std::size_t kMaxChannelName = 63;

class RetargetMap {
 public:
  using Matrix = Eigen::Matrix<float, Eigen::Dynamic, kRetargetInputs, Eigen::RowMajor>;

  // Parses map text; `file` names it in error messages. Throws jali::InputError.
  static RetargetMap parse(std::string_view text, const std::string& file);
  // Reads and parses a file. Throws jali::InputError (also when the file cannot be read).
  static RetargetMap load(const std::string& path);

  std::size_t channels() const noexcept { return names_.size(); }
  const std::vector<std::string>& names() const noexcept { return names_; }
  const Matrix& matrix() const noexcept { return m_; }

 private:
  std::vector<std::string> names_;
  Matrix m_;
};

// Applies a map to frames. Holds its own input and output vectors, sized at construction, so
// apply() never allocates. One Retargeter per thread.
class Retargeter {
 public:
  explicit Retargeter(RetargetMap map);
  const RetargetMap& map() const noexcept { return map_; }
  // Channel values (0..1) in map order; valid until the next apply().
  std::span<const float> apply(const Frame& frame) noexcept;

 private:
  RetargetMap map_;
  Eigen::Matrix<float, kRetargetInputs, 1> x_;
  Eigen::VectorXf y_;
};

}  // namespace jali::net
