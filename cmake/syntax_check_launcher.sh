#!/bin/sh
# CXX_COMPILER_LAUNCHER of the header checks (tests/CMakeLists.txt): runs the compile command it is
# given with -fsyntax-only, since what is checked is that a header parses and type-checks on its
# own, and no object file is needed; then leaves an empty file where the object would be, so
# that make does not check an unchanged header again. Parsing is most of a header's compile
# time, but code generation still took about 40 % of the heaviest ones (CLI11, json).
set -u
object=
previous=
for argument in "$@"; do
  if [ "$previous" = "-o" ]; then object=$argument; fi
  previous=$argument
done
"$@" -fsyntax-only || exit $?
if [ -n "$object" ]; then : > "$object"; fi
