#!/bin/sh
# SPDX-License-Identifier: MIT
# The start screen over ports that speak different things (tmux): a
# protocol v1 node-sim lists its node; where no node answers, the port's
# bytes say what it speaks (io/devdetect.h): WitMotion packets (written
# here from the protocol's packet layout, not by our own encoder),
# text that is nothing known, and silence, each said under its port.
# Space picks several ports and Enter opens one live session of them on
# the session screen.
# The ports' paths are read off the screen whole: keep them short
# whatever $TMPDIR is (tests/lib.sh).
short_scratch=1
. "$top_srcdir/tests/lib.sh"
. "$top_srcdir/tests/tuilib.sh"
plan 5

nodes_recording "$scratch/two.swrec" lead_wrist thorax
for i in 1 2; do
	"$SWINGLAB" node-sim "$scratch/two.swrec" --loop --nodes $i --link "$scratch/v$i" > /dev/null 2>&1 &
	echo $! >> "$scratch/pids"
done
# fake_port LINK KIND: a pseudo-terminal at LINK writing, until killed,
# WitMotion packets at 200 Hz (acceleration, angular rate, field: 0x55,
# type, four int16 LE words, the low byte of the sum of the ten bytes
# before), a modem's chatter, or nothing.
fake_port() {
	python3 - "$1" "$2" <<'PY' > /dev/null 2>&1 &
import os, struct, sys, time
link, kind = sys.argv[1], sys.argv[2]
master, slave = os.openpty()
os.set_blocking(master, False)
os.symlink(os.ttyname(slave), link)
def packet(kind_byte, words):
    body = bytes([0x55, kind_byte]) + struct.pack('<4h', *words)
    return body + bytes([sum(body) & 0xFF])
i = 0
while True:
    if kind == 'witmotion':
        out = packet(0x51, (10, -20, 2048, 2500)) + packet(0x52, (i % 300, 5, -5, 0)) + packet(0x54, (300, -120, 40, 0))
    elif kind == 'text':
        out = b'AT+OK hello from something else %d\r\n' % i
    else:
        out = b''
    try:
        if out:
            os.write(master, out)
    except (BlockingIOError, OSError):
        pass
    i += 1
    time.sleep(0.005)
PY
	echo $! >> "$scratch/pids"
	wait_for 10 test -e "$1"
}
fake_port "$scratch/wit" witmotion
fake_port "$scratch/text" text
fake_port "$scratch/quiet" silent
wait_for 10 test -e "$scratch/v1" && wait_for 10 test -e "$scratch/v2"

add=""
for p in v1 v2 wit text quiet; do add="$add --add-port tty:$scratch/$p"; done
tui_start "$SWINGLAB --recordings $scratch $add"
# The line under port P (the line after its own).
under() { pane | grep -A1 -F "Port tty:$scratch/$1" | tail -n 1; }
under_has() { under "$1" | grep -Eq -- "$2"; }
if wait_for 15 under_has v1 "node 1 lead_wrist" && wait_for 15 under_has v2 "node 2 thorax"; then
	ok "the protocol v1 ports list their nodes"
else fail "the protocol v1 ports list their nodes"; pane | sed 's/^/# | /'; fi
if wait_for 15 under_has wit "speaks witmotion \([0-9]+ messages\)"; then
	ok "the WitMotion port: speaks witmotion"
else fail "the WitMotion port: speaks witmotion"; pane | sed 's/^/# | /'; fi
if wait_for 15 under_has text "speaks nothing known \([0-9]+ bytes\): name its device with -p PORT,device=D"; then
	ok "the chattering port: speaks nothing known, with the hint"
else fail "the chattering port: speaks nothing known, with the hint"; pane | sed 's/^/# | /'; fi
if wait_for 15 under_has quiet "silent for 3 s: name its device"; then
	ok "the silent port: silent for 3 s, with the hint"
else fail "the silent port: silent for 3 s, with the hint"; pane | sed 's/^/# | /'; fi

# select P: Down until the selected line (">") is port P's.
selected_is() { pane | grep -q "^ >.*Port tty:$scratch/$1"; }
select_port() {
	for _ in $(seq 1 30); do
		selected_is "$1" && return 0
		keys Down
		wait_for 2 pane_has ">" || true
		sleep 0.1
	done
	selected_is "$1"
}
select_port v1 && keys Space && wait_for 5 sh -c "'$TMUX_BIN' -L '$tmux_sock' capture-pane -p -t t | grep -q '^ >\*.*Port tty:$scratch/v1'"
select_port v2 && keys Space
keys Enter
if screen_is "Ports 2" && screen_re "port 1 tty:$scratch/v1: swinglab, connected" &&
	screen_re "port 2 tty:$scratch/v2: swinglab, connected" &&
	screen_re "node 1 +lead_wrist +1 " && screen_re "node 2 +thorax +2 "; then
	ok "Space picks two ports, Enter opens one session of both"
else fail "Space picks two ports, Enter opens one session of both"; pane | sed 's/^/# | /'; fi
keys q
screen_is "Recordings in" >/dev/null
keys q
screen_is "exit status 0" >/dev/null
for pid in $(cat "$scratch/pids"); do kill "$pid" 2>/dev/null; done
wait 2>/dev/null
