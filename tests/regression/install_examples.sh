#!/usr/bin/env bash
# The library as an outside project sees it: `cmake --install` of this build into a temporary
# prefix, examples/ configured and built against it with find_package (warnings as errors), each
# example run serially and on 2 ranks (they check their physics themselves), and a one-file
# program built with `pkg-config --cflags --libs ringpatch` whose version() must be the project's.
# Everything is written under a temporary directory; the source tree is only read.
source "$(dirname "$0")/lib.sh"
build=${RINGPATCH_BUILD_DIR:?RINGPATCH_BUILD_DIR: the build tree to install}
prefix="$work/prefix"
cxx=$(sed -n 's/^CMAKE_CXX_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt")
cxx=${cxx:-c++}
project_version=$(sed -n 's/^project(ringpatch VERSION \([0-9.]*\).*/\1/p' "$RINGPATCH_SOURCE_DIR/CMakeLists.txt")

cmake --install "$build" --prefix "$prefix" > "$work/install.log" 2>&1 ||
  { fail "cmake --install"; cat "$work/install.log"; finish; }
config=$(find "$prefix" -name ringpatchConfig.cmake)
libdir=$(cd "$(dirname "$config")/../.." && pwd)
for f in "$prefix/include/ringpatch/ringpatch.hpp" "$prefix/bin/ringpatch" "$config" \
  "$libdir/cmake/ringpatch/ringpatchConfigVersion.cmake" "$libdir/cmake/ringpatch/ringpatchTargets.cmake" \
  "$libdir/pkgconfig/ringpatch.pc"; do
  [ -f "$f" ] && pass "installed ${f#"$prefix"/}" || fail "not installed: ${f#"$prefix"/}"
done
ls "$libdir"/libringpatch.* > /dev/null 2>&1 && pass "installed the library" || fail "no libringpatch in $libdir"
"$prefix/bin/ringpatch" params | grep -q '^run.dt ' && pass "the installed program runs" ||
  fail "installed ringpatch params"
# The build's own flags (warnings as errors, -march=native, sanitizers) must not reach consumers.
if grep -E -q 'ringpatch_options|-Werror|-march|-fsanitize' "$libdir"/cmake/ringpatch/*.cmake "$libdir/pkgconfig/ringpatch.pc"; then
  fail "build-only options exported: $(grep -E -l 'ringpatch_options|-Werror|-march|-fsanitize' "$libdir"/cmake/ringpatch/*.cmake "$libdir/pkgconfig/ringpatch.pc")"
else
  pass "no build-only options exported"
fi

# examples/ as a project of its own, finding ringpatch in the prefix only.
generator=()
command -v ninja > /dev/null && generator=(-G Ninja)
if cmake -S "$RINGPATCH_SOURCE_DIR/examples" -B "$work/examples" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_CXX_FLAGS="-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Werror" > "$work/configure.log" 2>&1 &&
  cmake --build "$work/examples" -j 2 > "$work/build.log" 2>&1; then
  pass "examples built against the installed package"
else
  fail "examples configure/build"; cat "$work/configure.log" "$work/build.log" 2>/dev/null | tail -40; finish
fi
found=$(sed -n 's/^ringpatch_DIR:PATH=//p' "$work/examples/CMakeCache.txt")
[ "$found" = "$libdir/cmake/ringpatch" ] && pass "find_package used the temporary prefix" ||
  fail "find_package found ringpatch in '$found'"
for example in ring_epicycles custom_force; do
  for np in 0 2; do
    if [ "$np" = 0 ]; then out=$("$work/examples/$example" 2>&1); else
      out=$("$MPIEXEC" -np "$np" --oversubscribe "$work/examples/$example" 2>&1); fi
    code=$?
    echo "$out" | sed "s/^/  $example np=$np: /"
    [ $code = 0 ] && [ "$(echo "$out" | tail -1)" = OK ] && pass "$example on ${np/#0/1} rank(s)" ||
      fail "$example on ${np/#0/1} rank(s): exit $code"
  done
done

# pkg-config: one file, no CMake.
cat > "$work/hello.cpp" << 'CPP'
#include <ringpatch/ringpatch.hpp>
#include <cstdio>
int main(int argc, char** argv) {
  ringpatch::parallel::MpiSession mpi(argc, argv);
  const ringpatch::parallel::Communicator comm = ringpatch::parallel::Communicator::world();
  const ringpatch::Scene scene = ringpatch::Scene::from(ringpatch::config::Params::defaults());
  if (comm.is_root()) std::printf("%s %.6e\n", ringpatch::version().c_str(), scene.omega);
}
CPP
export PKG_CONFIG_PATH="$libdir/pkgconfig"
if flags=$(pkg-config --cflags --libs ringpatch) &&
  ${CMAKE_CXX_COMPILER_LAUNCHER:-} "$cxx" -std=c++20 "$work/hello.cpp" -o "$work/hello" $flags > "$work/pc.log" 2>&1; then
  pass "a program built with pkg-config --cflags --libs ringpatch"
  out=$("$work/hello")
  # Omega of the default patch: sqrt(GM / a^3) of Saturn at 136530 km.
  omega=$(awk 'BEGIN { printf "%.6e", sqrt(3.7931187e16 / 136530000.0 ^ 3) }')
  [ "$out" = "$project_version $omega" ] && pass "version() $out = the project's version, Omega right" ||
    fail "pkg-config program printed '$out', expected '$project_version $omega'"
  [ "$(pkg-config --modversion ringpatch)" = "$project_version" ] && pass "ringpatch.pc version $project_version" ||
    fail "ringpatch.pc version $(pkg-config --modversion ringpatch)"
else
  fail "pkg-config build"; cat "$work/pc.log"
fi
finish
