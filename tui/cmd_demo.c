/* SPDX-License-Identifier: MIT */
/* swinglab demo --headless: the demo pipeline without the interface
 * (see tui/demo.h). */
#include <config.h>

#include <errno.h>
#include <limits.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "core/base/error.h"
#include "io/datadir.h"
#include "io/liverec.h"
#include "io/nodesim.h"
#include "io/xdg.h"
#include "io/recording.h"
#include "tui/stopsig.h"
#include "tui/demo.h"
#include "tui/cmdtable.h"

static volatile sig_atomic_t demo_stop;

static void on_signal(int sig)
{
	(void)sig;
	demo_stop = 1;
}

static int is_file(const char *p)
{
	struct stat st;
	return stat(p, &st) == 0 && S_ISREG(st.st_mode);
}

int demo_find_recording(char *out, size_t len)
{
	const char *env = getenv("SWINGLAB_RECORDINGS");
	if (env && *env) {
		snprintf(out, len, "%s/demo.swrec", env);
		if (is_file(out))
			return 0;
	}
	char dir[PATH_MAX];
	if (datadir_find(DATADIR_RECORDINGS, dir, sizeof dir) != 0)
		return -1;
	snprintf(out, len, "%s/demo.swrec", dir);
	return is_file(out) ? 0 : -1;
}

/* $XDG_DATA_HOME/swinglab/sessions (~/.local/share/...), made if needed;
 * else $TMPDIR or /tmp. */
static void session_path(char *out, size_t len)
{
	char dir[PATH_MAX] = "", data[PATH_MAX - 16]; /* room for "/swinglab" */
	if (xdg_data_home(data, sizeof data) == 0)
		snprintf(dir, sizeof dir, "%s/swinglab", data);
	if (dir[0]) {
		xdg_make_dirs(dir);
		size_t l = strlen(dir);
		snprintf(dir + l, sizeof dir - l, "/sessions");
		if (mkdir(dir, 0755) != 0 && errno != EEXIST)
			dir[0] = '\0';
	}
	if (!dir[0] || access(dir, W_OK) != 0) {
		const char *tmp = getenv("TMPDIR");
		snprintf(dir, sizeof dir, "%s", tmp && *tmp ? tmp : "/tmp");
	}
	time_t now = time(NULL);
	struct tm tm;
	char stamp[32] = "session";
	if (localtime_r(&now, &tm))
		strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tm);
	snprintf(out, len, "%s/demo-%s.swrec", dir, stamp);
}

static const cmdtable_opt headless_opts[] = {
	{CT_FLAG("--headless", "without the interface (this command)")},
	{CT_DOUBLE("--speed", "X", 0.01, 1000, "1", "", "play X times faster than real time")},
	{CT_OPEN("--seconds", "S", 0, 1e9, NULL, "s", "stop after S seconds (default: at the end of the recording)")},
	{CT_FILE("--output", "FILE", "the session file (default: a new file in $XDG_DATA_HOME/swinglab/sessions, "
				     "else ~/.local/share/...)"), .short_name = 'o'},
};

static int headless_exec(const cmdtable_args *a);

const cmdtable_command cmd_demo_headless_table = {
	.name = "demo --headless",
	.synopsis = "[--speed X] [--seconds S] [-o FILE] [RECORDING]",
	.about = "The demo without the interface: a simulated node in this process plays\n"
		 "RECORDING (default: the bundled recordings/demo.swrec, or demo.swrec in\n"
		 "$SWINGLAB_RECORDINGS) as protocol v1 frames on a pseudo-terminal; it is\n"
		 "read back through the tty: transport and the frame parser, as hardware\n"
		 "is, and recorded into a session file. stdout: the session file's path,\n"
		 "then one line of live counters about 4 times a second, then a final line.\n",
	.opts = headless_opts,
	.n_opts = CT_COUNT(headless_opts),
	.max_args = 1,
	.exec = headless_exec,
};

typedef struct demo_thread {
	nodesim *ns;
	atomic_int stop;
	atomic_int done;
	int status;
} demo_thread;

static void *demo_serve(void *arg)
{
	demo_thread *t = arg;
	t->status = nodesim_run(t->ns, &t->stop);
	atomic_store(&t->done, 1);
	return NULL;
}

static void print_counters(const liverec *lr, double el, const char *tag)
{
	const live *l = liverec_live(lr);
	const protocol_counters *c = live_counters(l);
	printf("%s t=%.2fs samples=%ld frames=%llu crc_errors=%llu garbage_bytes=%llu lost=%llu",
	       tag, el, liverec_samples(lr), (unsigned long long)c->frames_ok,
	       (unsigned long long)c->crc_errors, (unsigned long long)c->garbage_bytes,
	       (unsigned long long)c->lost_samples);
	uint8_t ids[SWL_MAX_NODES];
	int n = live_nodes(l, ids);
	for (int i = 0; i < n; i++) {
		const protocol_node *nd = live_node(l, ids[i]);
		if (nd)
			printf(" node%u=%s:%ld:lost%ld", ids[i], swl_placement_name(nd->info.placement),
			       nd->samples, nd->lost);
	}
	printf("%s\n", live_state(l) == LIVE_GONE ? " (port gone)" : "");
	fflush(stdout);
}

int demo_headless(int argc, char **argv)
{
	return cmdtable_run(&cmd_demo_headless_table, argc, argv);
}

static int headless_exec(const cmdtable_args *a)
{
	const char *file = a->argc ? a->argv[0] : NULL, *out = cmdtable_string(a, "--output");
	double speed = cmdtable_double(a, "--speed");
	double seconds = cmdtable_given(a, "--seconds") ? cmdtable_double(a, "--seconds") : 0;
	char found[PATH_MAX], session[PATH_MAX], err[512];
	if (!file) {
		if (demo_find_recording(found, sizeof found) != 0) {
			fprintf(stderr, "swinglab demo: no demo.swrec found (set SWINGLAB_RECORDINGS or give a RECORDING)\n");
			return 1;
		}
		file = found;
	}
	if (!out) {
		session_path(session, sizeof session);
		out = session;
	}
	recording *rec = NULL;
	if (recording_load(file, &rec, err, sizeof err) < 0) {
		fprintf(stderr, "swinglab demo: %s\n", err);
		return 1;
	}
	nodesim_opts o;
	nodesim_opts_default(&o);
	o.speed = speed;
	demo_thread t = {.status = 0};
	atomic_init(&t.stop, 0);
	atomic_init(&t.done, 0);
	if (nodesim_new(rec, &o, &t.ns, err, sizeof err) < 0) {
		fprintf(stderr, "swinglab demo: %s\n", err);
		recording_free(rec);
		return 1;
	}
	char port[256];
	snprintf(port, sizeof port, "tty:%s", nodesim_path(t.ns));
	liverec *lr = NULL;
	pthread_t th;
	if (liverec_open(port, 0, out, &lr, err, sizeof err) < 0) {
		fprintf(stderr, "swinglab demo: %s\n", err);
		nodesim_free(t.ns);
		recording_free(rec);
		return 1;
	}
	if (pthread_create(&th, NULL, demo_serve, &t) != 0) {
		fprintf(stderr, "swinglab demo: cannot start the node simulator thread\n");
		liverec_free(lr);
		nodesim_free(t.ns);
		recording_free(rec);
		return 1;
	}
	stopsig_catch(on_signal);

	printf("session %s (from %s, node on %s, speed %g)\n", out, file, port, speed);
	fflush(stdout);
	int status = 0;
	double start = live_now(), next_print = start + 0.25;
	while (!demo_stop && !atomic_load(&t.done)) {
		double now = live_now();
		if (seconds > 0 && now - start >= seconds)
			break;
		int timeout = liverec_timeout_ms(lr, now);
		struct pollfd p = {.fd = liverec_fd(lr), .events = POLLIN};
		poll(&p, p.fd >= 0 ? 1 : 0, timeout);
		unsigned ev;
		now = live_now();
		if (liverec_service(lr, now, &ev, err, sizeof err) < 0) {
			fprintf(stderr, "swinglab demo: %s\n", err);
			status = 1;
			break;
		}
		if (ev & (LIVE_EV_GONE | LIVE_EV_BACK))
			fprintf(stderr, "swinglab demo: %s\n", live_message(liverec_live(lr)));
		if (now >= next_print) {
			print_counters(lr, now - start, "live");
			next_print += 0.25;
			if (next_print < now)
				next_print = now + 0.25;
		}
	}
	/* The simulator has sent its last bytes (or is told to stop): take
	 * what is still on the terminal, then close both ends. */
	atomic_store(&t.stop, 1);
	pthread_join(th, NULL);
	unsigned ev;
	liverec_service(lr, live_now(), &ev, err, sizeof err);
	if (liverec_finish(lr, err, sizeof err) < 0) {
		fprintf(stderr, "swinglab demo: %s\n", err);
		status = 1;
	}
	print_counters(lr, live_now() - start, "end");
	if (t.status < 0) {
		fprintf(stderr, "swinglab demo: %s: %s\n", port, swl_strerror(t.status));
		status = 1;
	}
	liverec_free(lr);
	nodesim_free(t.ns);
	recording_free(rec);
	return status;
}
