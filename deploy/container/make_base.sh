#!/usr/bin/env bash
# Makes a local Debian 12 base image from Debian's archive, for machines that
# reach no image registry: debootstrap --variant=minbase bookworm, trimmed
# (no apt lists, docs, man pages, locales), then `docker import`.
# Cached: the rootfs tarball is kept under $QUADSWARM_CACHE (default
# /var/cache/quadswarm), so a second run only re-imports it, and an image that
# already exists is left alone. Prints the image name on stdout.
#
#   deploy/container/make_base.sh [IMAGE]      (default quadswarm-base:bookworm)
#   docker build --build-arg BASE=quadswarm-base:bookworm -f deploy/container/Dockerfile .
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../lib.sh"  # help_if_asked
help_if_asked "$@"
IMAGE="${1:-quadswarm-base:bookworm}"
CACHE="${QUADSWARM_CACHE:-/var/cache/quadswarm}"
MIRROR="${DEBIAN_MIRROR:-http://deb.debian.org/debian}"
TARBALL="$CACHE/bookworm-minbase.tar"
DOCKER="${DOCKER:-$(command -v /usr/bin/docker || echo docker)}"

if "$DOCKER" image inspect "$IMAGE" >/dev/null 2>&1; then echo "$IMAGE"; exit 0; fi
[ "$(id -u)" -eq 0 ] || { echo "make_base: debootstrap needs root" >&2; exit 1; }
command -v debootstrap >/dev/null || { echo "make_base: debootstrap not installed (apt-get install debootstrap)" >&2; exit 1; }
mkdir -p "$CACHE"
if [ ! -s "$TARBALL" ]; then
  ROOTFS="$(mktemp -d "$CACHE/rootfs.XXXXXX")"
  trap 'rm -rf "$ROOTFS"' EXIT
  echo "make_base: debootstrap --variant=minbase bookworm (a few minutes, once)" >&2
  debootstrap --variant=minbase bookworm "$ROOTFS" "$MIRROR" > "$CACHE/debootstrap.log" 2>&1 \
    || { echo "make_base: debootstrap failed, see $CACHE/debootstrap.log" >&2; exit 1; }
  # The same trimming as the official -slim images: apt lists and caches,
  # documentation, man pages, locales; and apt's own config for that.
  rm -rf "$ROOTFS"/var/lib/apt/lists/* "$ROOTFS"/var/cache/apt/*.bin "$ROOTFS"/var/cache/apt/archives/*.deb \
         "$ROOTFS"/usr/share/doc/* "$ROOTFS"/usr/share/man/* "$ROOTFS"/usr/share/info/* "$ROOTFS"/var/log/*.log
  find "$ROOTFS"/usr/share/locale -mindepth 1 -maxdepth 1 ! -name 'locale.alias' -exec rm -rf {} +
  cat > "$ROOTFS/etc/dpkg/dpkg.cfg.d/docker-slim" <<'CFG'
path-exclude /usr/share/doc/*
path-include /usr/share/doc/*/copyright
path-exclude /usr/share/man/*
path-exclude /usr/share/info/*
path-exclude /usr/share/locale/*
CFG
  printf 'APT::Install-Recommends "false";\nAPT::Install-Suggests "false";\n' > "$ROOTFS/etc/apt/apt.conf.d/90no-recommends"
  tar -C "$ROOTFS" --numeric-owner -cf "$TARBALL.tmp" . && mv "$TARBALL.tmp" "$TARBALL"
fi
"$DOCKER" import --change 'CMD ["bash"]' "$TARBALL" "$IMAGE" >/dev/null
echo "$IMAGE"
