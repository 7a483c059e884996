#!/bin/sh
# keep_manifest.sh BUILD_DIR COMMAND [ARG...]
#
# Runs COMMAND (a `cmake --install` or a `cpack` of BUILD_DIR, for the tests Install.*)
# and then puts back BUILD_DIR/install_manifest.txt as it was: both rewrite it with the
# files they installed, and the manifest of a real install is what uninstalls it
# (docs/INSTALL.md). The tests that use it share a RESOURCE_LOCK, so they take turns.
build=$1
shift
manifest="$build/install_manifest.txt"
saved="$build/install_manifest.txt.kept-by-test"
had=0
if [ -f "$manifest" ]; then
  cp -p "$manifest" "$saved" && had=1
fi
"$@"
rc=$?
if [ "$had" = 1 ]; then
  mv -f "$saved" "$manifest"
else
  rm -f "$manifest"
fi
exit "$rc"
