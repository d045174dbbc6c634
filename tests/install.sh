#!/bin/sh
# install.sh MAKE B -- the build and the install behave as in a well-kept C
# library (run by `make test-install`, part of `make test`):
#   - `make install DESTDIR=D PREFIX=P` puts headers, both libraries
#     (static, shared with soname links), both .pc files and the CLI under
#     D/P, nothing outside D, and the .pc files say P; LIBDIR moves the
#     libraries and the .pc files' libdir; `make uninstall` removes it all;
#   - a program outside the tree built with only `pkg-config --cflags
#     --libs whitted_tools` against that copy renders on all cores with
#     progress, matches rt_render bit for bit and writes a PNG; so does
#     the same program linked against the installed static archives;
#   - CC, CPPFLAGS, CFLAGS, LDFLAGS reach every compile and link line;
#   - neither `make` nor `make install` runs a package manager.
set -u
MAKE=${1:?usage: install.sh MAKE B}
B=${2:?usage: install.sh MAKE B}
M="$MAKE --no-print-directory"
T=$(mktemp -d "${TMPDIR:-/tmp}/whitted-install.XXXXXX")
trap 'rm -rf "$T"' EXIT
P=/opt/whitted-install-test-$$
D=$T/dest
fails=0
pass() { echo "ok   $1"; }
fail() { echo "FAIL $1"; fails=$((fails + 1)); }
check() { if eval "$2"; then pass "$1"; else fail "$1"; return 1; fi; }

# A package manager that records being called, first in PATH.
mkdir -p "$T/fakebin"
for tool in apt-get apt sudo pip pip3 dpkg; do
  printf '#!/bin/sh\necho "%s $*" >> "%s/pm.log"\nexit 1\n' "$tool" "$T" > "$T/fakebin/$tool"
  chmod +x "$T/fakebin/$tool"
done

# ---- install into a staging directory
PATH="$T/fakebin:$PATH" $M install B="$B" DESTDIR="$D" PREFIX="$P" > "$T/install.log" 2>&1
check "make install DESTDIR PREFIX: exit 0" "[ $? -eq 0 ]" || cat "$T/install.log"
check "make install ran no package manager" "[ ! -e '$T/pm.log' ]"
for f in include/whitted.h include/whitted_tools.h lib/libwhitted.a lib/libwhitted_tools.a \
         lib/libwhitted.so lib/libwhitted.so.0 lib/libwhitted_tools.so lib/libwhitted_tools.so.0 \
         lib/pkgconfig/whitted.pc lib/pkgconfig/whitted_tools.pc bin/whitted; do
  check "installed $f" "[ -e '$D$P/$f' ]"
done
check "nothing written outside DESTDIR" "[ ! -e '$P' ]"
check "whitted.pc says prefix=$P" "grep -qx 'prefix=$P' '$D$P/lib/pkgconfig/whitted.pc'"
check "whitted_tools.pc says prefix=$P" "grep -qx 'prefix=$P' '$D$P/lib/pkgconfig/whitted_tools.pc'"
check "libwhitted_tools.so has soname libwhitted_tools.so.0" \
  "readelf -d '$D$P/lib/libwhitted_tools.so' | grep -q 'SONAME.*libwhitted_tools.so.0'"

# ---- a program outside the tree, against the staged copy, through pkg-config
PCP="$D$P/lib/pkgconfig"
pc() { PKG_CONFIG_PATH="$PCP" pkg-config --define-variable=prefix="$D$P" "$@"; }
check "pkg-config --variable=prefix whitted is $P" \
  "[ \"\$(PKG_CONFIG_PATH='$PCP' pkg-config --variable=prefix whitted)\" = '$P' ]"
mkdir -p "$T/app"
cp tests/install_app.c "$T/app/app.c"
CFL=$(pc --cflags whitted_tools) && LIBS=$(pc --libs whitted_tools)
check "pkg-config --cflags --libs whitted_tools" "[ $? -eq 0 ] && [ -n \"\$LIBS\" ]"
(cd "$T/app" && ${CC:-cc} -std=c99 -Wall -Wextra -Werror $CFL app.c -o app $LIBS) > "$T/cc.log" 2>&1
check "app builds against the installed .pc files (shared)" "[ $? -eq 0 ]" || cat "$T/cc.log"
LD_LIBRARY_PATH="$D$P/lib" "$T/app/app" "$T/app/out.png" > "$T/run.log" 2>&1
check "app renders on all cores with progress, equals rt_render, writes a PNG: $(cat "$T/run.log")" "[ $? -eq 0 ]"
LD_LIBRARY_PATH="$D$P/lib" ldd "$T/app/app" | grep libwhitted > "$T/ldd.log"
check "app loaded the installed libraries" "[ \$(grep -c . '$T/ldd.log') -eq 2 ] && ! grep -v '$D$P/lib/' '$T/ldd.log' | grep -q ."
check "out.png is a PNG" "[ \"\$(head -c 8 '$T/app/out.png' | od -An -tx1 | tr -d ' \n')\" = 89504e470d0a1a0a ]"
# Static: the archives by path, everything they need from
# `pkg-config --static` (Requires.private, Libs.private).
SLIBS=$(pc --static --libs whitted_tools | tr ' ' '\n' | grep -vxE -- '-lwhitted(_tools)?' | tr '\n' ' ')
(cd "$T/app" && ${CC:-cc} -std=c99 $CFL app.c -o app_static "$D$P/lib/libwhitted_tools.a" "$D$P/lib/libwhitted.a" \
  $SLIBS) > "$T/cc2.log" 2>&1
check "app links against the installed static archives" "[ $? -eq 0 ]" || cat "$T/cc2.log"
"$T/app/app_static" "$T/app/out2.png" > /dev/null 2>&1
check "static app runs" "[ $? -eq 0 ] && cmp -s '$T/app/out.png' '$T/app/out2.png'"

# ---- uninstall leaves no file
$M uninstall B="$B" DESTDIR="$D" PREFIX="$P" > /dev/null 2>&1
left=$(find "$D" ! -type d)
check "make uninstall removes every installed file${left:+ (left: $left)}" "[ -z \"$left\" ]"

# ---- LIBDIR
D2=$T/dest2
$M install B="$B" DESTDIR="$D2" PREFIX="$P" LIBDIR="$P/lib64" > /dev/null 2>&1
check "LIBDIR=$P/lib64: libraries and .pc files there" \
  "[ -e '$D2$P/lib64/libwhitted.so.0' ] && [ -e '$D2$P/lib64/pkgconfig/whitted.pc' ] && [ ! -e '$D2$P/lib' ]"
check "LIBDIR=$P/lib64: whitted.pc libdir=\${prefix}/lib64" \
  "grep -qx 'libdir=\${prefix}/lib64' '$D2$P/lib64/pkgconfig/whitted.pc'"
# The build's .pc files are back to the default prefix.
$M B="$B" "$B/whitted.pc" "$B/whitted_tools.pc" > /dev/null

# ---- every compile and link line carries the user's variables (dry run of
# a full build in a scratch build directory)
$M -n -B all B="$T/b" CC=cc-mark CPPFLAGS=-DCPP_MARK CFLAGS=-DCF_MARK LDFLAGS=-LLD_MARK > "$T/dry.log" 2>&1
grep -E '^(cc-mark|mpicc) ' "$T/dry.log" > "$T/lines.log"
check "dry run has compile and link lines" "[ \$(grep -c -- ' -c ' '$T/lines.log') -gt 20 ] && [ \$(grep -vc -- ' -c ' '$T/lines.log') -ge 3 ]"
check "CFLAGS on every compile and link line" "! grep -v -- '-DCF_MARK' '$T/lines.log' | grep -q ."
check "CPPFLAGS on every compile line" "! grep -- ' -c ' '$T/lines.log' | grep -v -- '-DCPP_MARK' | grep -q ."
check "LDFLAGS on every link line" "! grep -v -- ' -c ' '$T/lines.log' | grep -v -- '-LLD_MARK' | grep -q ."
check "-ffp-contract=off after CFLAGS on every compile line" \
  "! grep -- ' -c ' '$T/lines.log' | grep -v -- '-DCF_MARK.*-ffp-contract=off' | grep -q ."
check "-MMD -MP on every compile line" "! grep -- ' -c ' '$T/lines.log' | grep -v -- '-MMD -MP' | grep -q ."

# ---- no package manager in make or make install; deps has one (the control)
$M -n -B all install B="$T/b" DESTDIR="$T/d3" > "$T/dry2.log" 2>&1
check "make and make install (dry run) name no package manager" "! grep -qE 'apt-get|pip |dpkg' '$T/dry2.log'"
$M -n deps PKG_CONFIG=false > "$T/dry3.log" 2>&1
check "make deps does (the control)" "grep -q 'apt-get' '$T/dry3.log'"

if [ "$fails" -ne 0 ]; then echo "install: $fails failed"; exit 1; fi
echo "install: all passed"
