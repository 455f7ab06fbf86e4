#!/usr/bin/env bash
# Installs what vkcurves needs on Debian 12 (as root or with sudo), then runs one job:
#   scripts/setup.sh example   render an example scene to all-kinds.png
#   scripts/setup.sh test      run the whole test suite on lavapipe with validation on
#   scripts/setup.sh           only install
set -euo pipefail
cd "$(dirname "$0")/.."

# Vulkan loader, lavapipe (Mesa's software driver), the Khronos validation layer, shaderc and
# the static glslang/SPIRV-Tools archives that Debian's libshaderc.so needs at link time
# (see build-support/shaderc-debian-link), vulkaninfo for diagnosis, and NumPy, with which a
# test loads `eval --format npy` output, the X server and input tool (Xvfb, xdotool) with
# which the `vkcurves view` tests open windows and drag points, and Chromium, in which a test
# opens `vkcurves test --html`'s page headless (scripts/review-page.py).
packages=(libvulkan1 mesa-vulkan-drivers vulkan-validationlayers vulkan-tools
          libshaderc-dev glslang-dev spirv-tools pkg-config gcc g++ python3-numpy
          xvfb xdotool chromium)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo=""
  if [ "$(id -u)" != 0 ]; then sudo="sudo"; fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if ! command -v cargo >/dev/null; then
  if [ -x "$HOME/.cargo/bin/cargo" ]; then
    export PATH="$HOME/.cargo/bin:$PATH"
  else
    echo "setup: no Rust toolchain; installing rustup (stable) for this user"
    if ! command -v curl >/dev/null; then
      sudo=""; if [ "$(id -u)" != 0 ]; then sudo="sudo"; fi
      $sudo apt-get install -y -qq curl ca-certificates
    fi
    curl -sSf https://sh.rustup.rs | sh -s -- -y --profile minimal -c clippy,rustfmt
    export PATH="$HOME/.cargo/bin:$PATH"
  fi
fi

# Always use lavapipe unless the caller chose a driver: results and references are made there.
export VK_DRIVER_FILES="${VK_DRIVER_FILES:-/usr/share/vulkan/icd.d/lvp_icd.x86_64.json}"
# Mesa compiles shaders at first use; its disk cache makes later runs start faster.
export MESA_SHADER_CACHE_DIR="${MESA_SHADER_CACHE_DIR:-$PWD/target/mesa-shader-cache}"

case "${1:-}" in
  example)
    cargo build --release --locked
    ./target/release/vkcurves render scenes/all-kinds.toml -o all-kinds.png
    echo "setup: wrote all-kinds.png"
    ;;
  test)
    export VKCURVES_VALIDATION=1
    # Lints run where the toolchain has them (rustup's default profile does); the tests always run.
    if cargo fmt --version >/dev/null 2>&1; then cargo fmt --all -- --check
    else echo "setup: rustfmt not installed, skipping the format check"; fi
    if cargo clippy --version >/dev/null 2>&1; then cargo clippy --locked --all-targets -- -D warnings
    else echo "setup: clippy not installed, skipping lints"; fi
    cargo test --locked
    ;;
  "") ;;
  *) echo "usage: scripts/setup.sh [example|test]" >&2; exit 2 ;;
esac
