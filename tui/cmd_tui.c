/* SPDX-License-Identifier: MIT */
/* swinglab tui / swinglab replay FILE: the terminal interface (app.h). */
#include <config.h>

#include <errno.h>
#include <libgen.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "io/datadir.h"
#include "io/portspec.h"
#include "io/recording.h"
#include "io/transport.h"
#include "io/xdg.h"
#include "tui/app.h"
#include "tui/commands/commands.h"
#include "tui/demo.h"
#include "tui/cmdtable.h"
#include "tui/settings.h"

struct dirs {
	char buf[APP_MAX_DIRS][PATH_MAX];
	int n;
	char user[PATH_MAX];   /* the user's folder: exports go there */
	char settings[PATH_MAX]; /* the settings file */
	swl_session calib;     /* --calibration's fits (opt.calib points here) */
	recording_node_calib fits[SWL_MAX_NODES];
};

enum mode { MODE_TUI, MODE_REPLAY, MODE_DEMO };

static const char *const tui_hands[] = {"right", "left", NULL};

/* The options of tui, replay and demo: one set of rows, three tables. */
static const cmdtable_opt tui_opts[] = {
	{CT_FILE("--recordings", "DIR",
		 "list the recordings in DIR (repeatable; replaces the default folders: the installed recordings "
		 "(the source tree's when run from its build tree) and $XDG_DATA_HOME/swinglab, else "
		 "~/.local/share/swinglab, the user's folder, where CSV exports are written)"), .repeat = 1},
	{CT_STRING("--port", "PORT[=PLACEMENT][,device=D][,baud=N][,configure=no]", NULL,
		   "live on PORT (/dev/ttyUSB0, serial:NAME, tty:PATH for pseudo-terminals). Repeat for "
		   "several ports, one live session of all of them on the session screen (a row per port "
		   "and per node; Enter places a node); v there opens its live view, every node of every port "
		   "with its own rate in the plots, phases, card, history and session file (p comes back to "
		   "the rows). =PLACEMENT places the port's node; device=, baud=, configure=no set this port "
		   "alone"), .short_name = 'p', .repeat = 1},
	{CT_STRING("--device", "D", "auto", "what ports that do not say speak: auto (recognised from the bytes) or "
					  "a device name of the port syntax")},
	{CT_INT("--baud", "N", 50, 20000000L, CMDTABLE_STR(TRANSPORT_DEFAULT_BAUD), "baud",
		"line speed of ports that do not say (USB CDC ignores it)")},
	{CT_FLAG("--no-configure", "send nothing to the sensors of ports that do not say")},
	{CT_STRING("--club", "NAME", NULL, "live: the club of this run, one of the settings' (driver, wood3, iron5, "
					"iron7, iron9, wedge) at its standard length; the settings' club otherwise")},
	{CT_CHOICE("--handedness", "H", tui_hands, NULL,
		   "live: the golfer's handedness for this run (the settings' otherwise)")},
	{CT_STRING("--add-port", "PORT", NULL,
		   "list PORT on the start screen with the nodes it hears, as for the ports found (repeatable; "
		   "for ports the system does not list: tty:PATH, an rfcomm link)"), .repeat = 1},
	{CT_FILE("--calibration", "CAL",
		 "live: the nodes' offsets fitted to CAL, a recording of their calibration motion (swinglab "
		 "calibrate): the live orientations subtract them, the session file keeps them")},
	{CT_STRING("--golfer", "NAME", NULL, "live: who swings, in the session file (the history groups by it)")},
	{CT_STRING("--note", "TEXT", NULL, "live: a note of the golfer's in the session file")},
	{CT_DOUBLE("--speed", "X", 0.01, 1000, "1", "", "replay and demo speed at start")},
	{CT_INT("--frames", "N", 1, 1000000000L, NULL, "", "exit after N redraws (for tests and timing)")},
	{CT_FLAG("--ascii", "ASCII plots and boxes (no braille, no box characters)")},
	{CT_FLAG("--no-color", "no colours (also when NO_COLOR is set)")},
	{CT_FLAG("--no-colour", "the same as --no-color")},
	{CT_FILE("--stats", "FILE", "when the live view or the session screen closes, write its latency "
				    "figures (frame arrival to screen: mean, p50, p95, p99, max) to FILE as 'key value' "
				    "lines (for benchmarks)")},
};

#define TUI_EPILOG                                                                                      \
	"\nKeys: ? or F1 in the interface shows every key. The settings (o: level,\n"                    \
	"handedness, club and length, units, plots, colours) are kept in\n"                               \
	"$XDG_CONFIG_HOME/swinglab/settings.conf, else ~/.config/swinglab/settings.conf.\n"

static int tui_exec(const cmdtable_args *a);

const cmdtable_command cmd_tui_table = {
	.name = "tui",
	.synopsis = "[OPTIONS]",
	.about = "The terminal interface: ports and recordings, live view, replay,\n"
		 "simulations, settings. When a USB serial port is present, the live view\n"
		 "opens on it (q leads back to the start screen). 'swinglab [OPTIONS]' is the same.\n",
	.opts = tui_opts,
	.n_opts = CT_COUNT(tui_opts),
	.epilog = TUI_EPILOG,
	.exec = tui_exec,
};

const cmdtable_command cmd_replay_table = {
	.name = "replay",
	.synopsis = "FILE [OPTIONS]",
	.about = "The interface opened on the recording FILE (.swrec).\n",
	.opts = tui_opts,
	.n_opts = CT_COUNT(tui_opts),
	.min_args = 1,
	.max_args = 1,
	.epilog = TUI_EPILOG,
	.exec = tui_exec,
};

const cmdtable_command cmd_demo_table = {
	.name = "demo",
	.synopsis = "[OPTIONS]",
	.about = "The live interface fed by a simulated node that plays the bundled\n"
		 "recordings/demo.swrec as protocol v1 frames over a pseudo-terminal,\n"
		 "through the same transport and frame parser as hardware (--speed X plays\n"
		 "it X times faster). The session is recorded to the user's folder.\n"
		 "'swinglab demo --headless --help': the same without the interface.\n",
	.opts = tui_opts,
	.n_opts = CT_COUNT(tui_opts),
	.epilog = TUI_EPILOG,
	.exec = tui_exec,
};

static void add_dir(struct dirs *d, const char *path)
{
	if (d->n >= APP_MAX_DIRS || !path || !*path)
		return;
	for (int i = 0; i < d->n; i++)
		if (strcmp(d->buf[i], path) == 0)
			return;
	snprintf(d->buf[d->n++], PATH_MAX, "%s", path);
}

static void user_dir(struct dirs *d)
{
	char data[PATH_MAX - 16]; /* room for "/swinglab" */
	if (xdg_data_home(data, sizeof data) == 0)
		snprintf(d->user, sizeof d->user, "%s/swinglab", data);
}

/* The default folders: the bundled recordings (the source tree's from the
 * build tree, else the installed ones: io/datadir.h), then the user's own
 * folder, which is listed even before it exists: new recordings go there. */
static void default_dirs(struct dirs *d)
{
	char path[PATH_MAX];
	if (datadir_find(DATADIR_RECORDINGS, path, sizeof path) == 0)
		add_dir(d, path);
	user_dir(d);
	add_dir(d, d->user);
}


/* demo.swrec in the first recordings folder that has one. */
static int find_demo(const struct dirs *d, char *out, size_t len)
{
	for (int i = 0; i < d->n; i++) {
		snprintf(out, len, "%s/demo.swrec", d->buf[i]);
		if (access(out, R_OK) == 0)
			return 0;
	}
	return demo_find_recording(out, len); /* $SWINGLAB_RECORDINGS, installed */
}

/* A recording that cannot be opened is said here, with its cause, before
 * the terminal is taken over. Returns 0 or 1 (printed). */
static int check_replay_file(const char *path)
{
	char err[RECORDING_MSG_LEN];
	recording_reader *r = NULL;
	if (access(path, R_OK) != 0) {
		fprintf(stderr, "swinglab replay: %s: cannot read the file: %s\n", path, strerror(errno));
		return 1;
	}
	if (recording_open(path, 0, &r, err, sizeof err) < 0) {
		fprintf(stderr, "swinglab replay: %s\n", err);
		return 1;
	}
	recording_close(r);
	return 0;
}

/* -p/--port (repeated, with per-port settings) and the session's
 * defaults for ports that do not say; --club and --handedness. One bare
 * port is the live view's (app_opts.port); anything more is a session.
 * Returns 0, or 2 after a usage message naming the option. */
static int port_options(const cmdtable_args *a, app_opts *opt)
{
	char err[2 * PORTSPEC_PORT_LEN + 200];
	int n = cmdtable_given(a, "--port");
	if (n > PORTSPEC_MAX)
		return cmdtable_usage_error(a, "at most %d ports", PORTSPEC_MAX);
	for (int i = 0; i < n; i++)
		if (portspec_parse(cmdtable_nth(a, "--port", i), &opt->port_specs[i], err, sizeof err) < 0)
			return cmdtable_usage_error(a, "--port: %s", err);
	const device_ops *dev = NULL;
	if (portspec_device(cmdtable_string(a, "--device"), &dev, err, sizeof err) < 0)
		return cmdtable_usage_error(a, "--device: %s", err);
	portspec_defaults(opt->port_specs, n, dev, cmdtable_long(a, "--baud"), !cmdtable_given(a, "--no-configure"));
	if (portspec_check(opt->port_specs, n, err, sizeof err) < 0)
		return cmdtable_usage_error(a, "--port: %s", err);
	opt->n_port_specs = n;
	const portspec *p0 = &opt->port_specs[0];
	if (n == 1 && !p0->placement && !p0->dev_set && !p0->baud_set && !p0->configure_set &&
	    !cmdtable_given(a, "--device") && !cmdtable_given(a, "--baud") && !cmdtable_given(a, "--no-configure"))
		opt->port = p0->port;
	const char *club = cmdtable_string(a, "--club");
	if (club && settings_club_index(club) < 0)
		return cmdtable_usage_error(a, "--club '%s': one of driver, wood3, iron5, iron7, iron9, wedge", club);
	opt->club = club;
	opt->handedness_set = cmdtable_given(a, "--handedness") > 0;
	opt->handedness = cmdtable_choice(a, "--handedness") == 1 ? SWL_LEFT_HANDED : SWL_RIGHT_HANDED;
	return 0;
}

static int tui_exec(const cmdtable_args *a)
{
	const char *cmd = a->cmd->name;
	int mode = a->cmd == &cmd_demo_table ? MODE_DEMO : a->cmd == &cmd_replay_table ? MODE_REPLAY : MODE_TUI;
	char demo[PATH_MAX];
	app_opts opt;
	memset(&opt, 0, sizeof opt);
	opt.speed = cmdtable_double(a, "--speed");
	opt.color = !cmdtable_given(a, "--no-color") && !cmdtable_given(a, "--no-colour");
	opt.ascii = cmdtable_given(a, "--ascii");
	opt.frames = cmdtable_long(a, "--frames");
	if (port_options(a, &opt) != 0)
		return 2;
	opt.stats_path = cmdtable_string(a, "--stats");
	opt.golfer = cmdtable_string(a, "--golfer");
	opt.note = cmdtable_string(a, "--note");
	opt.replay = mode == MODE_REPLAY ? a->argv[0] : NULL;
	if (cmdtable_given(a, "--add-port") > APP_MAX_PORTS)
		return cmdtable_usage_error(a, "at most %d --add-port ports", APP_MAX_PORTS);
	if (cmdtable_given(a, "--recordings") > APP_MAX_DIRS)
		return cmdtable_usage_error(a, "at most %d --recordings folders", APP_MAX_DIRS);
	for (int i = 0; i < cmdtable_given(a, "--add-port"); i++)
		opt.extra_ports[opt.n_extra_ports++] = cmdtable_nth(a, "--add-port", i);
	struct dirs *d = calloc(1, sizeof *d);
	if (!d)
		return cmdtable_fail(a, "out of memory");
	int status = 1;
	for (int i = 0; i < cmdtable_given(a, "--recordings"); i++)
		add_dir(d, cmdtable_nth(a, "--recordings", i));
	const char *cal = cmdtable_string(a, "--calibration");
	if (cal) {
		char cerr[600];
		int fitted = recording_fit_calibration(cal, &d->calib, d->fits, cerr, sizeof cerr);
		if (fitted <= 0) {
			fprintf(stderr, "swinglab %s: %s\n", cmd, cerr);
			goto out;
		}
		opt.calib = d->calib.nodes;
		opt.n_calib = d->calib.n_nodes;
	}
	if (opt.replay && check_replay_file(opt.replay) != 0)
		goto out;
	if (d->n == 0)
		default_dirs(d);
	for (int i = 0; i < d->n; i++)
		opt.dirs[i] = d->buf[i];
	opt.n_dirs = d->n;
	if (mode == MODE_DEMO) {
		if (find_demo(d, demo, sizeof demo) != 0) {
			fprintf(stderr, "swinglab demo: no demo.swrec in the recordings folders%s%s\n",
				d->n ? ", first " : "", d->n ? d->buf[0] : "");
			status = 1;
			goto out;
		}
		opt.demo = demo;
	}
	user_dir(d);
	opt.out_dir = d->user[0] ? d->user : NULL;
	if (settings_default_path(d->settings, sizeof d->settings) == 0)
		opt.settings_path = d->settings;
	/* Plain `swinglab`: straight to the live view when a USB serial
	 * port is there (a node or a base station); legacy ports without a
	 * USB id are only listed. */
	char usb_port[128];
	transport_port_info *ports = NULL;
	opt.n_ports = -1;
	if (mode == MODE_TUI && !opt.port && !opt.n_port_specs && !opt.replay) {
		char perr[TRANSPORT_MSG_LEN];
		int np = transport_list_ports(&ports, perr, sizeof perr);
		if (np >= 0) {
			/* The start screen shows this list (no second look). */
			opt.ports = ports;
			opt.n_ports = np;
		}
		for (int i = 0; i < np; i++)
			if (ports[i].usb_vid >= 0) {
				snprintf(usb_port, sizeof usb_port, "%s", ports[i].name);
				opt.port = usb_port;
				opt.port_auto = 1;
				break;
			}
	}
	status = app_run(&opt);
	free(ports);
out:
	free(d);
	return status;
}

int cmd_tui(int argc, char **argv)
{
	return cmdtable_run(&cmd_tui_table, argc, argv);
}

int cmd_replay(int argc, char **argv)
{
	return cmdtable_run(&cmd_replay_table, argc, argv);
}

int cmd_demo(int argc, char **argv)
{
	/* Without the interface, the same pipeline prints counters
	 * (tui/cmd_demo.c, its own table). */
	for (int i = 1; i < argc; i++)
		if (strcmp(argv[i], "--headless") == 0)
			return demo_headless(argc, argv);
	return cmdtable_run(&cmd_demo_table, argc, argv);
}
