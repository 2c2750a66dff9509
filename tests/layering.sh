#!/bin/sh
# SPDX-License-Identifier: MIT
# The architecture, checked on the sources: core/ computes (no curses, no
# ports, no io/ or tui/ headers, and it never prints or reads the
# environment: messages go through swl_log, settings through parameters);
# io/ converts the world into samples (no curses, no tui/ headers); only
# io/serial.c includes libserialport; curses only in tui/. Every check walks
# the layer's subfolders: core/ is split by domain (base, sensor, swing,
# physics, kalman, synth) and tui/ keeps its batch commands apart, and a
# check that read only the top folder would pass on a moved file unseen.
. "$top_srcdir/tests/lib.sh"
plan 12
cd "$top_srcdir" || exit 1
# The C sources of a layer, every subfolder included, in a stable order.
sources() { find "$1" -name '*.[ch]' -type f | LC_ALL=C sort; }
core_src=$(sources core); io_src=$(sources io); tui_src=$(sources tui)
# The code of a C file without its comments and string literals.
code() { awk -f "$top_srcdir/tests/code.awk" "$@"; }
hits=$(code $core_src | grep -E ':[0-9]+: .*#include *[<"](n?curses|ncursesw/|libserialport|io/|tui/)')
if [ -z "$hits" ]; then ok "core/ includes no curses, port, io/ or tui/ header"; else fail "core/ includes: $hits"; fi
hits=$(code $core_src | grep -E ':[0-9]+: .*(\b(printf|fprintf|vfprintf|puts|fputs|putchar|perror|getenv|secure_getenv)[[:space:]]*\(|\bstd(err|out)\b)')
if [ -z "$hits" ]; then ok "core/ never prints nor reads the environment"; else fail "core/ prints: $hits"; fi
hits=$(code $io_src | grep -E ':[0-9]+: .*#include *[<"](n?curses|ncursesw/|tui/)')
if [ -z "$hits" ]; then ok "io/ includes no curses or tui/ header"; else fail "io/ includes: $hits"; fi
hits=$(code $core_src $io_src $tui_src | grep -E ':[0-9]+: .*#include *<libserialport\.h>' | grep -v '^io/serial\.c:')
if [ -z "$hits" ]; then ok "only io/serial.c includes libserialport"; else fail "libserialport outside io/serial.c: $hits"; fi
n=$(code $(echo "$tui_src" | grep '\.c$') | grep -cE ':[0-9]+: .*#include *[<"](n?curses|ncursesw/)')
if [ "$n" -gt 0 ]; then ok "the interface (tui/) is where curses is ($n includes)"; else fail "no curses include found in tui/"; fi
# Inside core/, the base (errors, samples, quaternions, numbers) depends on
# no other domain: everything else builds on it.
hits=$(code $(echo "$core_src" | grep '^core/base/') | grep -E ':[0-9]+: .*#include *"core/' | grep -vE '#include *"core/base/')
if [ -z "$hits" ]; then ok "core/base/ includes only core/base/ headers"; else fail "core/base/ includes: $hits"; fi
# Every core/ source is in a domain folder, none left at the top but the
# umbrella header.
top=$(echo "$core_src" | grep -E '^core/[^/]+$' | grep -v '^core/swingcore\.h$')
if [ -z "$top" ]; then ok "every core/ source is in a domain folder"; else fail "core/ sources outside a domain folder: $top"; fi
# The walk sees files in subfolders (a check on a flat list would not).
n=$(echo "$core_src" | grep -c '^core/[^/]*/')
if [ "$n" -gt 0 ]; then ok "the checks read $n sources in core/'s subfolders"; else fail "no source found in core/'s subfolders"; fi
# One orchestrator: core/swing/analysis.h alone wires fusion, the swing
# detector and the joints; the interface and the commands feed it and
# show what it says.
hits=$(code $tui_src | grep -E ':[0-9]+: .*\b(swl_fusion_(new|update|update_raw)|swl_phase_(new|add|finish)|swl_joint_(init|calibrate|shift_address)|swl_metrics_compute)[[:space:]]*\(')
if [ -z "$hits" ]; then ok "tui/ wires no fusion, detector, joints or metrics (swl_analysis does)"
else fail "tui/ wires the pipeline itself: $hits"; fi
# One clock: io/hostclock.c alone reads the host's clocks (core reads
# none; io/ and tui/ ask hostclock), so a port and a screen see one time.
hits=$(code $core_src $io_src $tui_src | grep -E ':[0-9]+: .*\b(clock_gettime|gettimeofday)[[:space:]]*\(' | grep -v '^io/hostclock\.c:')
if [ -z "$hits" ]; then ok "only io/hostclock.c reads the host's clocks"
else fail "clocks read outside io/hostclock.c: $hits"; fi
# Every source names its licence (LICENSE: MIT) in its first lines.
hits=$(for f in $core_src $io_src $tui_src $(find tests -name '*.[ch]' -o -name '*.sh' | LC_ALL=C sort); do
	head -n 3 "$f" | grep -q 'SPDX-License-Identifier: MIT' || echo "$f"; done)
if [ -z "$hits" ]; then ok "every source carries its SPDX licence line"; else fail "no SPDX line in: $hits"; fi
# The check itself sees what it must: a printing line, a commented one.
printf 'int f(void) { fprintf(stderr, "x"); return 0; }\n/* fprintf(stderr) in a comment */\n' >"$scratch/p.c"
n=$(code "$scratch/p.c" | grep -cE '\bfprintf[[:space:]]*\(')
if [ "$n" -eq 1 ]; then ok "the check finds code, not comments"; else fail "the check found $n lines (want 1)"; fi
