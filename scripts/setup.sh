# Shared set-up of scripts/demo, scripts/test, scripts/bench: the pinned Python environment in
# .venv, the release build and the packaged FMU. Sourced, not run.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
export CARGO_TERM_COLOR=never

# ensure_venv [REQUIREMENTS]: the pinned environment of REQUIREMENTS (default requirements.txt,
# the whole test stack; scripts/demo passes requirements-demo.txt, what the demo needs).
ensure_venv() {
  local req=${1:-requirements.txt}
  local stamp=".venv/.$(basename "$req").sha"
  local want
  want=$(sha256sum "$req" | cut -d' ' -f1)
  if [ ! -x .venv/bin/python ] || [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
    echo "== setting up .venv (pinned $req)"
    python3 -m venv .venv
    .venv/bin/python -m pip install --quiet --disable-pip-version-check -r "$req"
    echo "$want" > "$stamp"
  fi
  export PATH="$ROOT/.venv/bin:$PATH"
}

build_fmu() {
  echo "== building (cargo build --release)"
  cargo build --release --locked --quiet
  ./target/release/hydrowave fmu --out target/fmu/HydroWave.fmu
  ./target/release/hydrowave header --out target/include/HydroWave_fmi2.h
  export HYDROWAVE_FMU="$ROOT/target/fmu/HydroWave.fmu"
  export HYDROWAVE_FMU3="$ROOT/target/fmu/HydroWave3.fmu"
  export HYDROWAVE_BIN="$ROOT/target/release/hydrowave"
}

# Debian's chromium renders report.html in the tests (a real browser, headless). Installed only
# where missing and only when we may (root, as on CI); elsewhere the test says it is missing.
ensure_chromium() {
  if ! command -v chromium >/dev/null 2>&1 && [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    echo "== installing Debian's chromium (report.html test)"
    apt-get update -qq >/dev/null
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
  fi
}

# The CVODE peer of scripts/bench links the system SUNDIALS 6 and generates its bindings with
# libclang: Debian's libsundials-dev and libclang-dev, installed where missing and where we may.
ensure_sundials() {
  if [ ! -e /usr/include/cvode/cvode.h ] && [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    echo "== installing Debian's libsundials-dev and libclang-dev (CVODE peer)"
    apt-get update -qq >/dev/null
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libsundials-dev libclang-dev >/dev/null
  fi
}
