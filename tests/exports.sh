#!/bin/sh
# SPDX-License-Identifier: MIT
# libswingcore exports its documented API and nothing else (issue 22):
# the functions and tables of the installed headers, listed from those
# headers by core/exports.sh at build time. Private helpers (linear
# algebra, growth, the anti-alias filter, *_internal.h) and the SUNDIALS
# code linked into the library are not reachable by a front end: a program
# that includes core/swingcore.h links and runs against the shared library,
# one that calls a private helper does not link.
. "$top_srcdir/tests/lib.sh"
plan 6
so="$top_builddir/.libs/libswingcore.so"
sym="$top_builddir/core/swingcore.sym"
if [ ! -f "$so" ]; then
	for i in 1 2 3 4 5 6; do skip "no shared library built (configure --disable-shared)"; done
	exit 0
fi
scratch=$(mktemp -d "${TMPDIR:-/tmp}/swl-exports.XXXXXX")
trap 'rm -rf "$scratch"' EXIT
nm -D --defined-only "$so" | awk '{ print $3 }' | LC_ALL=C sort >"$scratch/exported"
LC_ALL=C sort "$sym" >"$scratch/api"
d=$(comm -3 "$scratch/exported" "$scratch/api" | tr -d '\t' | tr '\n' ' ')
[ -z "$d" ] && ok "the library exports exactly the $(wc -l <"$scratch/api") symbols of the installed headers" ||
	fail "exported and API differ: $d"
other=$(grep -v '^swl_' "$scratch/exported" | head -5 | tr '\n' ' ')
[ -z "$other" ] && ok "every exported symbol is swl_*: no SUNDIALS, no libc" || fail "exported: $other"
grep -qx swl_analysis_run "$scratch/exported" && grep -qx swl_pend_param_table "$scratch/exported" &&
	ok "the API's functions and tables are exported (swl_analysis_run, swl_pend_param_table)" ||
	fail "an API symbol is missing from the exports"
if grep -qx -e swl_linalg_solve -e CVodeCreate "$scratch/exported"; then
	fail "a private helper or SUNDIALS is exported"
else
	ok "private helpers and SUNDIALS stay inside (swl_linalg_solve, CVodeCreate)"
fi
# The compiler and, in a sanitizer build (configure --enable-asan/ubsan),
# its flags: a front end of an instrumented library links the runtime too.
cc=${CC:-cc}
san=${SAN_CFLAGS:-}
cat >"$scratch/front.c" <<'C'
#include "core/swingcore.h"
#include <stdio.h>
int main(void)
{
	swl_quat q = swl_quat_from_yaw(0.5);
	printf("%.3f\n", swl_quat_angle(q));
	return 0;
}
C
if "$cc" $san -std=c11 -I"$top_srcdir" "$scratch/front.c" -o "$scratch/front" -L"$top_builddir/.libs" -lswingcore -lm \
	2>"$scratch/err" && out=$(LD_LIBRARY_PATH="$top_builddir/.libs" "$scratch/front") && [ "$out" = 0.500 ]; then
	ok "a front end of core/swingcore.h links and runs against the shared library"
else
	fail "the front end did not build or run: $(head -3 "$scratch/err") $out"
fi
cat >"$scratch/private.c" <<'C'
#include "core/base/linalg.h"
int main(void)
{
	double a[1] = {2.0}, b[1] = {4.0};
	int piv[1];
	return swl_linalg_solve(a, 1, piv, b, 1e-12);
}
C
if "$cc" $san -std=c11 -I"$top_srcdir" "$scratch/private.c" -o "$scratch/private" -L"$top_builddir/.libs" -lswingcore -lm \
	2>"$scratch/err2"; then
	fail "a program calling the private swl_linalg_solve linked"
else
	grep -q "undefined reference to .swl_linalg_solve" "$scratch/err2" &&
		ok "a program calling a private helper does not link (undefined swl_linalg_solve)" ||
		fail "the private program failed for another reason: $(head -3 "$scratch/err2")"
fi
