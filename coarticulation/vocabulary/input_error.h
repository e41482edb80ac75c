#pragma once
// Errors in what a user hands us (files, options, addresses, maps). Thrown only at
// configuration and load time; the CLI prints what() as one line and exits non-zero.
// The message always names the file, the place (line, or byte/sample offset) and what was
// expected, e.g. "talk.TextGrid:14: expected 'xmax = <number>', found 'xmax ='".
//
// It lives in net, the lowest layer that reports user input errors (addresses, --profile,
// retargeting maps), so net depends on nothing above it; runtime and tools use the same type
// (runtime/input_error.h) and one catch handles every layer's input errors.
#include <stdexcept>
#include <string>

namespace jali {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;

  // "file:line: message" (line 0 = the file as a whole: "file: message").
  static InputError at(const std::string& file, long line, const std::string& message) {
    return InputError(line > 0 ? file + ":" + std::to_string(line) + ": " + message
                               : file + ": " + message);
  }
};

}  // namespace jali
