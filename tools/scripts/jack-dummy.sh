# Sourced by the test scripts: start_jack_dummy starts a JACK server with the dummy driver
# (48 kHz, 256-frame periods) unless one already runs, and stops it when the shell exits;
# stop_jack_dummy stops the one it started. The server's output goes to $JALI_JACKD_LOG
# (default /tmp/jali-jackd.log).
start_jack_dummy() {
  if command -v jack_lsp >/dev/null && jack_lsp >/dev/null 2>&1; then
    echo "jack: a server is already running"
    return 0
  fi
  local log=${JALI_JACKD_LOG:-/tmp/jali-jackd.log}
  export JACK_NO_AUDIO_RESERVATION=1
  jackd --no-realtime -d dummy -r 48000 -p 256 >"$log" 2>&1 &
  JALI_JACKD_PID=$!
  trap 'stop_jack_dummy' EXIT
  for _ in $(seq 50); do
    jack_lsp >/dev/null 2>&1 && { echo "jack: dummy server up (pid $JALI_JACKD_PID)"; return 0; }
    sleep 0.1
  done
  echo "jack: the dummy server did not start; see $log" >&2
  cat "$log" >&2
  return 1
}

stop_jack_dummy() {
  [ -n "${JALI_JACKD_PID:-}" ] || return 0
  # jackd releases its socket and shared memory on SIGTERM before it exits: once waited for,
  # the next start_jack_dummy finds no server.
  kill "$JALI_JACKD_PID" 2>/dev/null || true
  wait "$JALI_JACKD_PID" 2>/dev/null || true
  JALI_JACKD_PID=
}
