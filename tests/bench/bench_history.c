/* SPDX-License-Identifier: MIT */
/* swinglab bench: the swing history's speed targets (issue 19).
 *
 * 1. `swinglab history stats` and `history list --club` on a database of
 *    100 000 swings (filled once through history_add, 1000 sessions of
 *    100 swings over five clubs): wall time of the real command, median
 *    of --runs, target < 100 ms.
 * 2. `history add` of a one-hour session against `analyze --json` of the
 *    same file, runs interleaved (each add into a fresh database):
 *    target add <= analyze + 10 %.
 *
 * Prints one markdown table (tests/bench/run collects it).
 * Usage: bench_history --swinglab PATH --dir DIR [--runs N] [--swings N]
 *        [--hour FILE.swrec]   (without --hour, part 2 is skipped)
 */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/resource.h>
#include <unistd.h>

#include "io/history.h"

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

/* The median, by the history's own statistics (io/history_stats.c). */
static double median(double *v, int n)
{
	history_metric_stat st;
	history_stat_compute(v, n, NAN, &st);
	return st.median;
}

/* CPU time (user + system) of the finished children so far, s. */
static double children_cpu_s(void)
{
	struct rusage ru;
	getrusage(RUSAGE_CHILDREN, &ru);
	return (double)(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
	       (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) * 1e-6;
}

/* Wall time of a shell command (output discarded), its CPU time (the
 * shell's included) into *cpu; NAN if it failed. On a shared machine the
 * CPU time is the steadier figure: wall includes waiting for a core. */
static double timed_cpu(const char *cmd, double *cpu)
{
	double c0 = children_cpu_s(), t0 = now_s();
	int rc = system(cmd);
	double t = now_s() - t0;
	*cpu = children_cpu_s() - c0;
	if (rc != 0) {
		fprintf(stderr, "bench_history: failed (%d): %s\n", rc, cmd);
		return NAN;
	}
	return t;
}

static double timed(const char *cmd)
{
	double cpu;
	return timed_cpu(cmd, &cpu);
}

/* A plausible swing: tempo near 3, turns near the bands. */
static void fake_swing(swl_swing_metrics *m, double impact, unsigned *seed)
{
	double r = (double)rand_r(seed) / RAND_MAX - 0.5;
	memset(m, 0, sizeof *m);
	m->ev.address = impact - 2.0;
	m->ev.takeaway = impact - 1.2;
	m->ev.top = impact - 0.3;
	m->ev.impact = impact;
	m->ev.finish = impact + 0.6;
	m->backswing_s = 0.9 + 0.1 * r;
	m->downswing_s = 0.3 - 0.02 * r;
	m->tempo_ratio = m->backswing_s / m->downswing_s;
	m->shoulder_turn_deg = 88 + 10 * r;
	m->hip_turn_deg = 44 + 6 * r;
	m->thigh_turn_deg = 36 + 5 * r;
	m->turn_ratio = m->thigh_turn_deg / m->shoulder_turn_deg;
	m->x_factor_deg = m->shoulder_turn_deg - m->hip_turn_deg;
	m->x_factor_stretch_deg = m->x_factor_deg + 3;
	m->hinge_address_deg = 0;
	m->hinge_top_deg = 90 + 5 * r;
	m->hinge_impact_deg = 2 * r;
	m->release_t = impact - 0.1;
	m->club_speed_mps = 42 + 6 * r;
}

static int fill(const char *db, int swings)
{
	static const char *const clubs[] = {"driver", "iron7", "iron5", "wedge", "wood3"};
	char err[HISTORY_MSG_LEN];
	history *h;
	if (history_open(db, &h, err, sizeof err) < 0) {
		fprintf(stderr, "bench_history: %s\n", err);
		return -1;
	}
	swl_swing_metrics sw[100];
	unsigned seed = 1;
	for (int s = 0; s * 100 < swings; s++) {
		history_source src;
		memset(&src, 0, sizeof src);
		snprintf(src.file, sizeof src.file, "range-%04d.swrec", s);
		snprintf(src.session, sizeof src.session, "bench-session-%04d", s);
		snprintf(src.hash, sizeof src.hash, "%016x", s + 1);
		snprintf(src.club, sizeof src.club, "%s", clubs[s % 5]);
		snprintf(src.handedness, sizeof src.handedness, "right");
		/* A session every two days from 2024 on. */
		time_t t = 1704103200 + (time_t)s * 2 * 86400;
		strftime(src.created, sizeof src.created, "%Y-%m-%dT%H:%M:%SZ", gmtime(&t));
		int n = swings - s * 100 < 100 ? swings - s * 100 : 100;
		for (int i = 0; i < n; i++)
			fake_swing(&sw[i], 10.0 + 30.0 * i, &seed);
		if (history_add(h, &src, sw, n, NULL, NULL, err, sizeof err) < 0) {
			fprintf(stderr, "bench_history: %s\n", err);
			history_close(h);
			return -1;
		}
	}
	history_close(h);
	return 0;
}

static void row_cmd(const char *swl, const char *db, const char *what, const char *args, int runs)
{
	char cmd[16384];
	snprintf(cmd, sizeof cmd, "'%s' history %s --db '%s' > /dev/null", swl, args, db);
	double t[64], c[64];
	int n = 0;
	for (int i = 0; i < runs && i < 64; i++)
		if (isfinite(t[n] = timed_cpu(cmd, &c[n])))
			n++;
	if (n == 0) {
		printf("| %s | failed | | < 100 ms |\n", what);
		return;
	}
	double load[3] = {0};
	getloadavg(load, 3);
	printf("| %s | %.1f ms (median of %d; load %.1f) | %.1f ms | < 100 ms |\n", what, 1e3 * median(t, n), n,
	       load[0], 1e3 * median(c, n));
}

static void add_vs_analyze(const char *swl, const char *dir, const char *hour, int runs)
{
	char an[8192], add[16384], db[2048];
	snprintf(db, sizeof db, "%s/bench-history-add.db", dir);
	snprintf(an, sizeof an, "'%s' analyze '%s' --json > /dev/null", swl, hour);
	snprintf(add, sizeof add, "rm -f '%s' '%s-wal' '%s-shm'; '%s' history add '%s' --db '%s' > /dev/null",
		 db, db, db, swl, hour, db);
	double ta[16], tb[16];
	int n = 0;
	for (int i = 0; i < runs && i < 16; i++) {
		/* Interleaved, so that a slower minute of the machine hits both. */
		ta[n] = timed(an);
		tb[n] = timed(add);
		if (isfinite(ta[n]) && isfinite(tb[n]))
			n++;
	}
	unlink(db);
	if (n == 0) {
		printf("| history add of one hour | failed | | <= analyze + 10 %% |\n");
		return;
	}
	double a = median(ta, n), b = median(tb, n);
	printf("| analyze --json of one hour (the reference) | %.2f s (median of %d) | | |\n", a, n);
	printf("| history add of the same hour | %.2f s (median of %d): %+.1f %% against analyze | |"
	       " <= analyze + 10 %% |\n", b, n, 100.0 * (b / a - 1.0));
}

int main(int argc, char **argv)
{
	const char *swl = "./swinglab", *dir = ".", *hour = NULL;
	int runs = 5, swings = 100000;
	for (int i = 1; i + 1 < argc; i += 2) {
		if (strcmp(argv[i], "--swinglab") == 0)
			swl = argv[i + 1];
		else if (strcmp(argv[i], "--dir") == 0)
			dir = argv[i + 1];
		else if (strcmp(argv[i], "--runs") == 0)
			runs = atoi(argv[i + 1]);
		else if (strcmp(argv[i], "--swings") == 0)
			swings = atoi(argv[i + 1]);
		else if (strcmp(argv[i], "--hour") == 0)
			hour = argv[i + 1];
		else {
			fprintf(stderr, "bench_history: unknown option %s\n", argv[i]);
			return 2;
		}
	}
	if (runs < 1 || swings < 1) {
		fprintf(stderr, "bench_history: --runs and --swings must be positive\n");
		return 2;
	}
	char db[2048];
	/* p16: filled with 16 KiB pages (io/history.c); an older cached file,
	 * with 4 KiB pages, is not reused. */
	snprintf(db, sizeof db, "%s/bench-history-p16-%d.db", dir, swings);
	if (access(db, R_OK) != 0) {
		double t0 = now_s();
		fprintf(stderr, "bench_history: filling %s with %d swings (once) ...\n", db, swings);
		if (fill(db, swings) < 0)
			return 1;
		fprintf(stderr, "bench_history: filled in %.1f s\n", now_s() - t0);
	}
	printf("| history | median wall | median CPU | target |\n|---|---|---|---|\n");
	char what[256];
	snprintf(what, sizeof what, "history stats, %d swings", swings);
	row_cmd(swl, db, what, "stats", runs);
	snprintf(what, sizeof what, "history stats --json, %d swings", swings);
	row_cmd(swl, db, what, "stats --json", runs);
	snprintf(what, sizeof what, "history list --club iron7, %d swings (20 000 listed)", swings);
	row_cmd(swl, db, what, "list --club iron7", runs);
	snprintf(what, sizeof what, "history list --club iron7 --json, %d swings", swings);
	row_cmd(swl, db, what, "list --club iron7 --json", runs);
	if (hour)
		add_vs_analyze(swl, dir, hour, runs < 3 ? runs : 3);
	else
		printf("| history add of one hour | not run: no --hour FILE | | <= analyze + 10 %% |\n");
	return 0;
}
