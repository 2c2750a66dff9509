#!/bin/sh
# SPDX-License-Identifier: MIT
# Print the symbols libswingcore exports: every function declared (not
# static, not inline) in the installed headers, one per line, sorted. The
# headers are the documented API (core/swingcore.h includes each of them);
# whatever is declared elsewhere (core/base/linalg.h, *_internal.h, ...)
# stays inside the library, and so do the SUNDIALS functions it links in.
#
# The compiler itself lists the declarations (-aux-info), so a prototype
# split over lines or hidden behind a macro is found as the compiler sees
# it. Usage: exports.sh CC SRCDIR HEADER...
set -eu
cc=$1 srcdir=$2
shift 2
tmp=$(mktemp -d "${TMPDIR:-/tmp}/swl-exports.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
for h in "$@"; do
	case $h in *.h) ;; *) continue ;; esac
	printf '#include "%s"\n' "$h" >"$tmp/t.c"
	"$cc" -std=c11 -I"$srcdir" -fsyntax-only -aux-info "$tmp/aux" "$tmp/t.c"
	# Lines look like: /* core/base/quat.h:31:NC */ extern swl_quat swl_quat_mul (swl_quat, swl_quat);
	awk -v h="$h" '
		index($0, "/* ") != 1 { next }
		{ where = $2; sub(/:[0-9]+:[A-Za-z]+$/, "", where) }
		substr(where, length(where) - length(h) + 1) != h { next }
		/ static / || / inline / { next }
		{
			line = $0; sub(/^\/\*[^*]*\*\/ */, "", line)
			# The name is the identifier before the parameter list of
			# the declarator: the last "name (" before the final ");".
			if (match(line, /[A-Za-z_][A-Za-z0-9_]* \(/)) {
				name = substr(line, RSTART, RLENGTH - 2)
				print name
			}
		}' "$tmp/aux"
	# Data: the compiler lists functions only; an exported table is an
	# `extern` declaration of one name in the header itself.
	sed -n 's/^extern [^()]*[^A-Za-z0-9_]\([A-Za-z_][A-Za-z0-9_]*\) *\(\[[^]]*\]\)* *;.*$/\1/p' "$srcdir/$h"
done | LC_ALL=C sort -u
