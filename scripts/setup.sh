# Shared set-up of scripts/demo, scripts/test, scripts/bench: the pinned Python environment in
# .venv, the release build and the packaged FMU. Sourced, not run.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
export CARGO_TERM_COLOR=never

# stage TEXT: a stage's header, with the seconds since the script started (where CI's time goes).
stage() {
  echo "== $* (at ${SECONDS} s)"
}

# ensure_venv [REQUIREMENTS]: the pinned environment of REQUIREMENTS (default requirements.txt,
# the whole test stack; scripts/demo passes requirements-demo.txt, what the demo needs).
ensure_venv() {
  local req=${1:-requirements.txt}
  local stamp=".venv/.$(basename "$req").sha"
  local want
  want=$(sha256sum "$req" | cut -d' ' -f1)
  if [ ! -x .venv/bin/python ] || [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
    stage "setting up .venv (pinned $req)"
    python3 -m venv .venv
    .venv/bin/python -m pip install --quiet --disable-pip-version-check -r "$req"
    echo "$want" > "$stamp"
  fi
  export PATH="$ROOT/.venv/bin:$PATH"
}

build_fmu() {
  stage "building (cargo build --release)"
  cargo build --release --locked --quiet
  ./target/release/hydrowave fmu --out target/fmu/HydroWave.fmu
  ./target/release/hydrowave header --out target/include/HydroWave_fmi2.h
  export HYDROWAVE_FMU="$ROOT/target/fmu/HydroWave.fmu"
  export HYDROWAVE_FMU3="$ROOT/target/fmu/HydroWave3.fmu"
  export HYDROWAVE_BIN="$ROOT/target/release/hydrowave"
}

# The Python package (pyproject.toml: maturin builds bindings/python) into .venv, as a user's
# `pip install .` installs it; maturin and the package's dependencies come pinned from the venv.
install_package() {
  stage "installing the Python package hydrowave (pip install .)"
  PYO3_PYTHON="$ROOT/.venv/bin/python" .venv/bin/python -m pip install --quiet --disable-pip-version-check \
    --no-deps --no-build-isolation --force-reinstall "$ROOT"
}

# Debian's chromium renders report.html in the tests (a real browser, headless).
ensure_chromium() {
  ensure_debian /usr/bin/chromium chromium
}

# ensure_debian FILE PACKAGE...: Debian's PACKAGEs, installed when FILE is missing and we may (root,
# as on CI); elsewhere the step that needs them says what is missing.
ensure_debian() {
  local file=$1
  shift
  if [ ! -e "$file" ] && [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    stage "installing Debian's $*"
    apt-get update -qq >/dev/null
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$@" >/dev/null
  fi
}

# SUNDIALS 6 (Debian's libsundials-dev): CVODE for the C model-exchange importer of the tests.
ensure_sundials() {
  ensure_debian /usr/include/cvode/cvode.h libsundials-dev
}

# The CVODE peer of scripts/bench links SUNDIALS and generates its bindings with libclang.
ensure_cvode_peer() {
  ensure_sundials
  ensure_debian /usr/include/clang-c/Index.h libclang-dev
}
