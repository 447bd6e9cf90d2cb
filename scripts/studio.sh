#!/usr/bin/env bash
# The README's quick start: installs what the studio's window needs on Debian or Ubuntu, then
# runs the studio. With a display it opens the window as usual. Without one ($DISPLAY and
# $WAYLAND_DISPLAY unset, e.g. over ssh or in a container) it runs the studio under
# `xvfb-run -a`, evolves a few generations, saves a screenshot and exits, so the command
# always ends.
#
#   scripts/studio.sh [STUDIO OPTIONS]      e.g. scripts/studio.sh --env double-ridge --seed 3
#
# Settings (environment variables):
#   HEXEVO_CARGO_PROFILE  cargo profile to build (default release; `dev` for a debug build)
#   HEXEVO_GENERATIONS    generations to evolve when headless (default 30)
#   HEXEVO_SCREENSHOT     where the headless screenshot goes (default runs/studio-screenshot.png)
set -euo pipefail
cd "$(dirname "$0")/.."

# lavapipe (Mesa's software Vulkan, so no GPU is needed) and the Vulkan loader; Xvfb and
# xauth for a virtual display; the X client libraries winit loads when it opens a window.
packages=(mesa-vulkan-drivers libvulkan1 xvfb xauth libxkbcommon-x11-0 libxcursor1 libxrandr2
  libxi6 libx11-xcb1)
if command -v apt-get >/dev/null && command -v dpkg-query >/dev/null; then
  missing=()
  for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
      missing+=("$p")
    fi
  done
  if ((${#missing[@]})); then
    sudo=()
    if [[ $(id -u) -ne 0 ]]; then
      sudo=(sudo)
    fi
    echo "+ apt-get install ${missing[*]}" >&2
    "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update
    "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive \
      apt-get install -y --no-install-recommends "${missing[@]}"
  fi
else
  echo "no apt-get here: install these (or your system's equivalents) yourself: ${packages[*]}" >&2
fi

profile=${HEXEVO_CARGO_PROFILE:-release}
cargo build --profile "$profile"

if [[ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]]; then
  exec cargo run --profile "$profile" -- studio "$@"
fi

generations=${HEXEVO_GENERATIONS:-30}
screenshot=${HEXEVO_SCREENSHOT:-runs/studio-screenshot.png}
mkdir -p "$(dirname "$screenshot")"
# Where XDG_RUNTIME_DIR is unset (a fresh root shell), the studio makes a private one
# itself (hexevo::app::RuntimeDir), so nothing prints an "error" on a good start.
echo "no display: running the studio under xvfb-run for $generations generations" >&2
xvfb-run -a -s "-screen 0 1280x800x24" cargo run --profile "$profile" -- studio \
  --autostart --exit-after-generations "$generations" --screenshot "$screenshot" "$@"
echo "screenshot of the studio: $screenshot" >&2
