#!/usr/bin/env bash
# The Debian package as a user gets it: built with CPack, installed with apt (which pulls in its Depends), run from
# /usr/bin on the bundled example with nothing but what it installed, then removed. Also checks that an installed
# program reads its templates from the share/keysketch beside its bin/, not from the source tree it was built in.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
rm -f build/keysketch_*.deb
(cd build && cpack -G DEB >/dev/null)
deb=$(ls "$PWD"/build/keysketch_*_amd64.deb)
fail() { echo "package test: $*" >&2; exit 1; }

export DEBIAN_FRONTEND=noninteractive
apt-get install -y -qq --no-install-recommends "$deb" >/dev/null || fail "apt cannot install $deb"
trap 'apt-get remove -y -qq keysketch >/dev/null' EXIT
work=$(mktemp -d)
cd "$work"
version=$(grep -oP 'project\(KeySketch VERSION \K[0-9.]+' "$OLDPWD/CMakeLists.txt")
[[ $(keysketch --version) == "keysketch $version" ]] || fail "keysketch --version says '$(keysketch --version)'"
[[ -f /usr/share/applications/keysketch.desktop && -f /usr/share/icons/hicolor/scalable/apps/keysketch.svg ]] ||
  fail "no desktop entry or icon"
keysketch reconstruct /usr/share/keysketch/examples/jumping-jacks/*.json -o jumping.glb >/dev/null ||
  fail "the installed keysketch does not reconstruct the installed example"
[[ -s jumping.glb ]] || fail "no animation written"
QT_QPA_PLATFORM=offscreen keysketch-app /usr/share/keysketch/examples/jumping-jacks.keysketch --export app.bvh \
  >/dev/null 2>&1 || fail "the installed app does not export the installed example"
[[ $(grep -c '^Frame Time' app.bvh) == 1 ]] || fail "the app's export is no BVH"

# The package's files unpacked elsewhere, less one template: that template is then missing, so the program reads
# the share/keysketch beside it.
dpkg-deb -x "$deb" root
rm root/usr/share/keysketch/templates/stick.json
if out=$(root/usr/bin/keysketch reconstruct --template stick /usr/share/keysketch/examples/jumping-jacks/01.json \
    -o x.json 2>&1); then
  fail "an unpacked keysketch found a template its share/keysketch does not have"
fi
[[ $out == *"$work/root/usr/share/keysketch/templates"* ]] || fail "the message does not name the unpacked templates: $out"
echo "package test: $(basename "$deb") installs, runs, and reads its own share/keysketch"
