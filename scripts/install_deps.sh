#!/usr/bin/env bash
# Installs the Debian packages tethys needs, if any is missing (run as root on Debian 12).
set -euo pipefail
packages=(build-essential cmake ninja-build pkg-config libeigen3-dev libsundials-dev libyaml-cpp-dev
          libcli11-dev nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev clang-format
          python3-matplotlib python3-numpy python3-dev pybind11-dev python3-pybind11 python3-pandas
          python3-pytest python3-dask python3-distributed python3-xarray python3-netcdf4 python3-yaml)
# Node.js and npm build the viewer page (viewer/, three.js bundled by esbuild): from Debian
# unless a node is already installed.
command -v node >/dev/null && command -v npm >/dev/null || packages+=(nodejs npm)
# `install_deps.sh fuzz` and `test`: also clang and its sanitizer/fuzzer runtimes (make fuzz, and
# make test's sanitizer pass).
if [ "${1:-}" = fuzz ] || [ "${1:-}" = test ]; then packages+=(clang libclang-rt-14-dev); fi
# `install_deps.sh test`: also the headless browser of the viewer's checks (make test, validate),
# and pyflakes, the Python linter of make test (python_lint).
if [ "${1:-}" = test ]; then packages+=(chromium chromium-driver python3-selenium python3-pyflakes); fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# viewer/node_modules from viewer/package-lock.json (the npm registry; nothing at run time).
npm_install() {
  local here
  here="$(cd "$(dirname "$0")/.." && pwd)"
  if [ ! -f "$here/viewer/node_modules/.package-lock.json" ] ||
     [ "$here/viewer/package-lock.json" -nt "$here/viewer/node_modules/.package-lock.json" ]; then
    echo "tethys: installing the viewer's npm packages (npm ci in viewer/)"
    (cd "$here/viewer" && npm ci --no-audit --no-fund --loglevel=error)
  fi
}
if [ ${#missing[@]} -eq 0 ]; then
  npm_install
  exit 0
fi
echo "tethys: installing missing Debian packages: ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null; then SUDO=sudo; else
    echo "tethys: run as root (or install them yourself): apt-get install ${missing[*]}" >&2; exit 1; fi
else
  SUDO=
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
npm_install
