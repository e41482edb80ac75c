#pragma once
// The signals a long-running command (`jali live`, `jali stream`, `jali say`) answers while it
// runs: SIGINT and SIGTERM end the run (the command still writes its outputs, then exits 130),
// SIGUSR1 asks for a statistics line. The handlers only set flags; the command's control thread
// polls them. Install one at a time, on the control thread.
namespace jali::cli {

class RunSignals {
 public:
  // Installs the SIGINT / SIGTERM handler, and the SIGUSR1 one when `statistics_on_usr1`.
  explicit RunSignals(bool statistics_on_usr1);
  ~RunSignals();  // restore()
  RunSignals(const RunSignals&) = delete;
  RunSignals& operator=(const RunSignals&) = delete;

  // Puts the default dispositions back. Idempotent.
  void restore() noexcept;

  // SIGINT or SIGTERM arrived.
  bool interrupted() const noexcept;
  // SIGUSR1 arrived since the last call.
  bool take_statistics_request() noexcept;

 private:
  bool statistics_on_usr1_;
  bool installed_ = true;
};

}  // namespace jali::cli
