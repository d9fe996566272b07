#!/usr/bin/env bash
# Installs every Debian package cartpend needs to build, run and test.
# Idempotent and quiet when everything is already there. Run as root.
set -euo pipefail

PKGS=(
  build-essential cmake pkg-config git bc
  g++                      # libstdc++'s std::to_chars: shortest round-trip digits of CSV numbers (src/util/dtoa.cc, linked statically)
  clang                    # CI builds with clang too: the code must stay warning-free under both compilers; libFuzzer harnesses (tests/fuzz)
  time                     # tests/hostile: GNU time measures each hostile input's run time and peak memory
  libsundials-dev          # CVODE: ODE integration (src/ode.c)
  liblapack-dev libblas-dev # dense eigenvalues (dgeev/dhseqr) for Jacobians and companion matrices
  libfftw3-dev             # harmonic balance: FFTs of the alternating frequency-time residual
  nettle-dev               # SHA-256 of case files (provenance, result cache)
  libyaml-dev              # case files (YAML, with line/column marks for errors)
  libcairo2-dev libpango1.0-dev   # figures (PNG/SVG/PDF) and text typesetting
  libosmesa6-dev libegl-dev libegl-mesa0 libgl-dev libgles-dev  # off-screen GL back ends
  libpng-dev               # PNG reading (tests and checks of the frames)
  libdeflate-dev           # frame encoding: DEFLATE about twice as fast as zlib at level 1 (pngio.h)
  libcmark-dev             # the report's copy of docs/theory.md, Markdown rendered to HTML (CommonMark reference library)
  pngcheck poppler-utils tidy     # tests: PNG validity, PDF fonts, HTML validity
  libxml2-dev              # figure tests: parse the SVG output as XML
  chromium fonts-dejavu-core      # browser test of the report; deterministic fonts
  nodejs                   # runs the browser test (tests/browser, Playwright driving chromium)
  slurm-wlm munge          # Slurm test: a one-node cluster (slurmctld, slurmd, munged) on localhost
  python3                  # bench/compare.sh only (timings and old/new comparison, standard library)

)

missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
# npm: Debian's own package only where the installed nodejs does not bring one
command -v npm >/dev/null 2>&1 || missing+=(npm)
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup: need root to install: ${missing[*]}" >&2
    exit 1
  fi
  echo "setup: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq >/dev/null
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# The browser test's driver: playwright-core from npm, pinned by
# tests/browser/package-lock.json.  It drives /usr/bin/chromium; no browser
# is ever downloaded.  Skipped when already installed at the locked version.
browser_dir="$(cd "$(dirname "$0")/.." && pwd)/tests/browser"
want=$(grep -A1 '"node_modules/playwright-core"' "$browser_dir/package-lock.json" |
  sed -n 's/.*"version": "\(.*\)".*/\1/p')
have=$(sed -n 's/.*"version": "\(.*\)".*/\1/p' "$browser_dir/node_modules/playwright-core/package.json" 2>/dev/null | head -1 || true)
if [ -n "$want" ] && [ "$want" != "$have" ]; then
  echo "setup: installing playwright-core $want into tests/browser/node_modules" >&2
  (cd "$browser_dir" && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error >&2)
fi
