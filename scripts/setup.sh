#!/usr/bin/env bash
# Installs every Debian package cartpend needs to build, run and test.
# Idempotent and quiet when everything is already there. Run as root.
set -euo pipefail

PKGS=(
  build-essential cmake pkg-config git
  libsundials-dev          # CVODE/CVODES/KINSOL: ODE integration, sensitivities, Newton
  liblapack-dev libblas-dev # dense eigenvalues (dgeev/dhseqr) for Jacobians and companion matrices
  nettle-dev               # SHA-256 of case files (provenance, result cache)
  libyaml-dev              # case files (YAML, with line/column marks for errors)
  libcairo2-dev libpango1.0-dev   # figures (PNG/SVG/PDF) and text typesetting
  libosmesa6-dev libegl-dev libegl-mesa0 libgl-dev libgles-dev  # off-screen GL back ends
  libpng-dev               # frame encoding
  pngcheck poppler-utils tidy     # tests: PNG validity, PDF fonts, HTML validity
  chromium fonts-dejavu-core      # browser test of the report; deterministic fonts

)

missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "setup: need root to install: ${missing[*]}" >&2
  exit 1
fi
echo "setup: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq >/dev/null
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
