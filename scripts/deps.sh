#!/usr/bin/env bash
# Install the Debian 12 packages TrajFill needs (as root, or through sudo).
set -euo pipefail
PKGS=(cmake ninja-build g++ pkgconf
      qt6-base-dev libqcustomplot-dev libqcustomplot2.1-qt6 libeigen3-dev
      libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev nlohmann-json3-dev parallel
      xvfb xauth x11-utils fonts-dejavu-core locales clang-format
      dpkg-dev desktop-file-utils shared-mime-info)
missing=()
for p in "${PKGS[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if ((${#missing[@]})); then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
# A comma-decimal locale for tests/fill/param_locale_test.cpp (it skips without one).
if ! locale -a 2>/dev/null | grep -qi '^de_DE\.utf-\?8$'; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO sed -i 's/^# *de_DE.UTF-8/de_DE.UTF-8/' /etc/locale.gen && $SUDO locale-gen
fi
