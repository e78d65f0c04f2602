# Sourced by the build scripts (test.sh, fuzz.sh, cross.sh, board.sh): settings shared by every
# build tree. Defines gw_cmake_args, extra arguments for `cmake --preset`.
#
# Compiler cache: when ccache is installed (scripts/deps.sh installs it), every compile goes
# through it, with one cache for all build trees and clones of this machine
# (/var/cache/graspwatch/ccache; paths under the clone are hashed relative to it, so a fresh
# clone in another folder still hits for most objects). It only skips recompiling a
# translation unit whose preprocessed source and flags were compiled before: a missing header or
# package still fails. GW_CCACHE=0 turns it off.
gw_cmake_args=()
if [ "${GW_CCACHE:-1}" != 0 ] && command -v ccache >/dev/null 2>&1; then
  export CCACHE_DIR="${CCACHE_DIR:-/var/cache/graspwatch/ccache}"
  export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}" CCACHE_NOHASHDIR=1
  export CCACHE_MAXSIZE="${CCACHE_MAXSIZE:-10G}"
  mkdir -p "$CCACHE_DIR"
  gw_cmake_args+=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
else
  gw_cmake_args+=(-DCMAKE_C_COMPILER_LAUNCHER= -DCMAKE_CXX_COMPILER_LAUNCHER=)
fi
