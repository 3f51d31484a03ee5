# Sourced by the build scripts: compile through ccache when it is installed, so a rebuild — a second clone, a CI
# run after a developer's build, the sanitizer build after a change to one file — compiles only what changed.
# Paths are taken relative to the checkout and the folder is left out of the hash, so clones anywhere share it.
launcher=()
if command -v ccache >/dev/null; then
  export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1 CCACHE_MAXSIZE="${CCACHE_MAXSIZE:-5G}"
  # The test programs' precompiled header (tests/CMakeLists.txt) is cached only with this sloppiness.
  export CCACHE_SLOPPINESS="${CCACHE_SLOPPINESS:-pch_defines,time_macros}"
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
