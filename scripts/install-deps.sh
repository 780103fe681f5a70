#!/usr/bin/env bash
# Installs the Debian packages obsverify builds, tests and reports with. Idempotent and quiet
# when nothing is missing: it asks dpkg first and only calls apt-get for what is absent.
set -euo pipefail
packages=(
  build-essential cmake make pkg-config clang-format
  libsundials-dev    # CVODE references
  libeigen3-dev      # fixed-size state vectors, Jacobians
  libboost-dev       # Boost.Odeint steppers
  libfmt-dev         # formatting of tables
  libgtest-dev       # unit tests
  libbenchmark-dev   # bench/
  libcli11-dev       # command line
  libtomlplusplus-dev  # study and claim files
  nlohmann-json3-dev   # JSON output
  libfftw3-dev       # control spectra
  libopenmpi-dev openmpi-bin  # mpirun -n N: runs dealt over ranks (docs/mpi.md)
  gnuplot-nox        # report plots (SVG)
  pybind11-dev python3-dev python3-numpy  # the Python module (python/)
  python3-pytest     # its tests
  clang libclang-rt-14-dev  # fuzz/ (libFuzzer, ASan, UBSan runtimes): make fuzz
  chromium           # the report's browser check (tests/report_browser_check.py)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
