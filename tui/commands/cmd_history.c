/* SPDX-License-Identifier: MIT */
/* swinglab history SUB: the swing history from the command line
 * (shared/spec/cli.md, `history`). Each subcommand is a table of
 * tui/cmdtable.h (listed in tables.def), so its parser, --help, the man
 * page check and `swinglab --options` read the same rows; this file is
 * those tables and the glue to the store (io/history.h); the JSON and CSV
 * shapes are history_out.c. */
#include <config.h>

#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/base/numparse.h"
#include "core/swing/analysis.h"
#include "io/history.h"
#include "io/recording_analysis.h"
#include "tui/cmdtable.h"
#include "tui/commands/commands.h"
#include "tui/commands/history_out.h"

/* Every subcommand takes --db; it is the first row of each table. */
#define DB_ROW {CT_FILE("--db", "FILE", "the history database (default: $SWINGLAB_HISTORY, else " \
			"$XDG_DATA_HOME/swinglab/history.db)")}
#define CLUB_FILTER_ROW {CT_STRING("--club", "NAME", NULL, "only this club's swings ('unknown': those whose club is unknown)")}
#define SINCE_ROW {CT_STRING("--since", "DATE", NULL, "only swings recorded at or after an ISO 8601 date or date-time")}
#define JSON_ROW(what) {CT_FLAG("--json", what)}

static const char *const by_choices[] = {"club", "session", "week", NULL};

static const cmdtable_opt add_opts[] = {
	DB_ROW,
	{CT_STRING("--club", "NAME[:LENGTH_M]", NULL,
		   "the club of every swing, with its length in metres (0.3 to 2.0) for the speed estimate "
		   "(default: the recording's club and club_at lines)")},
	{CT_STRING("--golfer", "NAME", NULL, "who swings (the history groups by it)")},
};
static const cmdtable_opt list_opts[] = {
	DB_ROW, CLUB_FILTER_ROW, SINCE_ROW, JSON_ROW("{\"swings\": [...]} on stdout (shared/spec/cli.md)"),
};
static const cmdtable_opt stats_opts[] = {
	DB_ROW, CLUB_FILTER_ROW, SINCE_ROW,
	{CT_CHOICE("--by", "GROUP", by_choices, "club", "one group per club, recording session or ISO week")},
	JSON_ROW("{\"groups\": [...]} on stdout (shared/spec/cli.md)"),
};
static const cmdtable_opt exclude_opts[] = {
	DB_ROW,
	{CT_STRING("--reason", "TEXT", NULL, "why the swing is left out (a mishit, a practice swing)")},
};
static const cmdtable_opt id_only_opts[] = {DB_ROW};
static const cmdtable_opt compare_opts[] = {
	DB_ROW,
	{CT_INT("--to", "ID", 1, 2147483647, NULL, "", "the swing to compare with (default: the benchmark of its club)")},
	JSON_ROW("the metrics and their differences as one JSON object"),
};
static const cmdtable_opt export_opts[] = {
	DB_ROW,
	{CT_FLAG("--csv", "one row per swing, every metric a column (the default)")},
	JSON_ROW("{\"swings\": [...]} with every long-form metric"),
};

static int add_exec(const cmdtable_args *a);
static int read_exec(const cmdtable_args *a);
static int mark_exec(const cmdtable_args *a);
static int compare_exec(const cmdtable_args *a);

#define SUB_TABLE(var, sub, syn, text, rows, lo, hi, fn)                                   \
	const cmdtable_command var = {.name = "history " sub, .synopsis = syn, .about = text, \
				      .opts = rows, .n_opts = CT_COUNT(rows), .min_args = lo,  \
				      .max_args = hi, .exec = fn}

SUB_TABLE(cmd_history_add_table, "add", "FILE... [--club NAME[:LENGTH_M]] [--golfer NAME] [--db FILE]",
	  "Analyse each recording as `analyze` does and store its swings, one transaction per\n"
	  "recording. A recording is known by its session header, else by its content: adding\n"
	  "it again stores only the swings not stored yet.\n",
	  add_opts, 1, -1, add_exec);
SUB_TABLE(cmd_history_list_table, "list", "[--club NAME] [--since DATE] [--json] [--db FILE]",
	  "One row per swing: id, time, club, events, metrics, excluded, benchmark.\n",
	  list_opts, 0, 0, read_exec);
SUB_TABLE(cmd_history_stats_table, "stats", "[--club NAME] [--since DATE] [--by club|session|week] [--json] [--db FILE]",
	  "Per group: the count, and per metric mean, sd (n - 1), median, min, max and best\n"
	  "(closest to the metric's target, else the largest); excluded swings left out.\n",
	  stats_opts, 0, 0, read_exec);
SUB_TABLE(cmd_history_exclude_table, "exclude", "ID [--reason TEXT] [--db FILE]",
	  "Leave swing ID out of the statistics.\n", exclude_opts, 1, 1, mark_exec);
SUB_TABLE(cmd_history_include_table, "include", "ID [--db FILE]",
	  "Take an excluded swing back into the statistics.\n", id_only_opts, 1, 1, mark_exec);
SUB_TABLE(cmd_history_benchmark_table, "benchmark", "ID [--db FILE]",
	  "Mark swing ID as the personal benchmark of its club (one per club).\n", id_only_opts, 1, 1, mark_exec);
SUB_TABLE(cmd_history_compare_table, "compare", "ID [--to ID] [--json] [--db FILE]",
	  "Swing ID's metrics beside the benchmark's of its club (or swing --to's), with the\n"
	  "differences.\n",
	  compare_opts, 1, 1, compare_exec);
SUB_TABLE(cmd_history_export_table, "export", "[--csv|--json] [--db FILE]",
	  "Every swing with every metric, for a spreadsheet (CSV) or another program (JSON).\n",
	  export_opts, 0, 0, read_exec);

static const cmdtable_command *const subs[] = {
	&cmd_history_add_table, &cmd_history_list_table, &cmd_history_stats_table,
	&cmd_history_exclude_table, &cmd_history_include_table, &cmd_history_benchmark_table,
	&cmd_history_compare_table, &cmd_history_export_table,
};
#define N_SUBS (int)(sizeof subs / sizeof subs[0])
#define SUB_USAGE "usage: swinglab history SUB [OPTIONS] [--db FILE]\n"

static void usage(FILE *fp)
{
	fprintf(fp, SUB_USAGE "\n"
		"Every analysed swing, kept across sessions in one SQLite 3 database:\n"
		"$SWINGLAB_HISTORY if set, else $XDG_DATA_HOME/swinglab/history.db\n"
		"(~/.local/share/swinglab/history.db); --db FILE overrides both.\n\n"
		"subcommands:\n");
	for (int i = 0; i < N_SUBS; i++)
		fprintf(fp, "  swinglab %s %s\n", subs[i]->name, subs[i]->synopsis);
	fprintf(fp, "\n--club unknown (list, stats) selects the swings whose club is unknown.\n"
		"'swinglab history SUB --help' shows a subcommand's options.\n");
}

int cmd_history(int argc, char **argv)
{
	if (argc < 2) {
		fprintf(stderr, "swinglab history: which subcommand? (add, list, stats, exclude, include, "
				"benchmark, compare, export)\n" SUB_USAGE);
		return 2;
	}
	if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
		usage(stdout);
		return 0;
	}
	for (int i = 0; i < N_SUBS; i++)
		if (strcmp(subs[i]->name + strlen("history "), argv[1]) == 0)
			return cmdtable_run(subs[i], argc - 1, argv + 1);
	fprintf(stderr, "swinglab history: unknown subcommand '%s'\n" SUB_USAGE, argv[1]);
	return 2;
}

/* ---- the database ------------------------------------------------------------ */

/* The failure of a job that ran: "swinglab history: MSG" (the prefix the
 * messages of analyze are compared under, tests/history.sh); returns 1. */
static int fail(history *h, const char *err)
{
	fprintf(stderr, "swinglab history: %s\n", err);
	history_close(h);
	return 1;
}

/* Open --db, else the default path, into *h; path (n bytes) keeps the
 * name for messages. Returns 0 or 1 after the message. */
static int open_db(const cmdtable_args *a, history **h, char *path, size_t n)
{
	char err[HISTORY_MSG_LEN];
	const char *db = cmdtable_string(a, "--db");
	if (db)
		snprintf(path, n, "%s", db);
	else if (history_default_path(path, n) < 0) {
		fprintf(stderr, "swinglab history: no database path: set SWINGLAB_HISTORY or HOME, or pass --db FILE\n");
		return 1;
	}
	if (history_open(path, h, err, sizeof err) < 0) {
		fprintf(stderr, "swinglab history: %s\n", err);
		return 1;
	}
	return 0;
}

/* A swing id: a positive integer. Returns 0, or 2 after the message. */
static int parse_id(const cmdtable_args *a, const char *s, long *id)
{
	char *end;
	errno = 0;
	long x = strtol(s, &end, 10);
	if (!*s || *end || x < 1 || errno)
		return cmdtable_usage_error(a, "ID: '%s' is not a swing id (a positive integer)", s);
	*id = x;
	return 0;
}

/* --since as seconds since the epoch (NaN: not given). Returns 0 or 2. */
static int parse_since(const cmdtable_args *a, double *since)
{
	const char *s = cmdtable_string(a, "--since");
	*since = NAN;
	if (s && history_parse_time(s, since) < 0)
		return cmdtable_usage_error(a, "--since: '%s' is not an ISO 8601 date or date-time", s);
	return 0;
}

/* ---- add ------------------------------------------------------------------- */

/* The recording's identity, read in a thread of its own while the
 * analysis runs: the second pass over the file then costs (nearly) no
 * wall time beside analyze's. */
typedef struct source_job {
	const char *path;
	history_source src;
	int rc;
	char err[HISTORY_MSG_LEN];
} source_job;

static void *source_thread(void *arg)
{
	source_job *j = arg;
	j->rc = history_source_read(j->path, &j->src, j->err, sizeof j->err);
	return NULL;
}

/* Analyse path as `analyze` does and store its swings. Returns 0 or 1. */
static int add_file(history *h, const history_add_opts *ao, const char *path)
{
	char err[HISTORY_MSG_LEN];
	swl_analysis_opts o;
	swl_analysis_opts_default(&o);
	if (ao->club && ao->club_length_m > 0)
		o.club_length_m = ao->club_length_m;
	source_job job = {.path = path};
	pthread_t th;
	int threaded = pthread_create(&th, NULL, source_thread, &job) == 0;
	recording *rec = NULL;
	swl_analysis *an = NULL;
	int analysed = recording_analysis_run(path, &o, &rec, &an, err, sizeof err);
	if (threaded)
		pthread_join(th, NULL);
	else
		source_thread(&job);
	if (analysed < 0) {
		/* analyze's message, whatever the identity pass found. */
		fprintf(stderr, "swinglab history: %s\n", err);
		recording_free(rec);
		if (job.rc == 0)
			history_source_clear(&job.src);
		return 1;
	}
	if (rec->stats.bad_lines > 0)
		fprintf(stderr, "swinglab history: %ld bad line%s skipped; first: %s\n", rec->stats.bad_lines,
			rec->stats.bad_lines == 1 ? "" : "s", rec->stats.first_bad_msg);
	recording_free(rec);
	int rc = 1;
	if (job.rc == 0) {
		history_add_result res;
		if (history_add(h, &job.src, an->swings, an->n_swings, ao, &res, err, sizeof err) == 0) {
			printf("%s: %d swing%s added, %d already stored\n", path, res.added,
			       res.added == 1 ? "" : "s", res.known);
			rc = 0;
		}
		history_source_clear(&job.src);
	} else {
		snprintf(err, sizeof err, "%s", job.err);
	}
	if (rc)
		fprintf(stderr, "swinglab history: %s\n", err);
	swl_analysis_free(an);
	return rc;
}

/* --club NAME[:LENGTH_M] into name (n bytes) and *length_m (0: none).
 * Returns 0, or 2 after the message. */
static int parse_club(const cmdtable_args *a, char *name, size_t n, double *length_m)
{
	const char *club = cmdtable_string(a, "--club");
	*length_m = 0.0;
	name[0] = '\0';
	if (!club)
		return 0;
	snprintf(name, n, "%s", club);
	char *colon = strrchr(name, ':');
	if (colon) {
		*colon = '\0';
		if (swl_parse_double_str(colon + 1, length_m) != 0 || !(*length_m >= 0.3 && *length_m <= 2.0))
			return cmdtable_usage_error(a, "--club: '%s' is not a club length in metres (0.3 to 2.0)",
						    colon + 1);
	}
	if (!name[0])
		return cmdtable_usage_error(a, "--club: the name is empty");
	return 0;
}

static int add_exec(const cmdtable_args *a)
{
	char club[128], path[4096];
	history_add_opts ao = {.golfer = cmdtable_string(a, "--golfer")};
	if (parse_club(a, club, sizeof club, &ao.club_length_m))
		return 2;
	ao.club = club[0] ? club : NULL;
	history *h;
	if (open_db(a, &h, path, sizeof path))
		return 1;
	int rc = 0;
	for (int i = 0; i < a->argc; i++)
		rc |= add_file(h, &ao, a->argv[i]);
	history_close(h);
	return rc;
}

/* ---- exclude, include, benchmark, compare ------------------------------------ */

/* The subcommand's own word: "exclude" of "history exclude". */
static const char *sub_name(const cmdtable_args *a)
{
	return a->cmd->name + strlen("history ");
}

static int mark_exec(const cmdtable_args *a)
{
	char err[HISTORY_MSG_LEN], path[4096];
	long id;
	if (parse_id(a, a->argv[0], &id))
		return 2;
	history *h;
	if (open_db(a, &h, path, sizeof path))
		return 1;
	int rc;
	/* Only exclude has a --reason row (asking another table aborts). */
	if (strcmp(sub_name(a), "benchmark") == 0)
		rc = history_benchmark(h, id, err, sizeof err);
	else if (strcmp(sub_name(a), "exclude") == 0)
		rc = history_exclude(h, id, 1, cmdtable_string(a, "--reason"), err, sizeof err);
	else
		rc = history_exclude(h, id, 0, NULL, err, sizeof err);
	if (rc < 0)
		return fail(h, err);
	if (rc == 1) {
		snprintf(err, sizeof err, "%.400s: no swing %ld", path, id);
		return fail(h, err);
	}
	history_close(h);
	return 0;
}

static int compare_exec(const cmdtable_args *a)
{
	char err[HISTORY_MSG_LEN], path[4096];
	long id;
	if (parse_id(a, a->argv[0], &id))
		return 2;
	long to = cmdtable_given(a, "--to") ? cmdtable_long(a, "--to") : 0;
	history *h;
	if (open_db(a, &h, path, sizeof path))
		return 1;
	history_swing s, t;
	int rc = history_swing_get(h, id, &s, err, sizeof err);
	if (rc == 0 && to == 0) {
		rc = history_benchmark_of(h, id, &to, err, sizeof err);
		if (rc == 1) {
			snprintf(err, sizeof err, "%.300s: swing %ld: no benchmark for %.32s (mark one: history benchmark ID)"
				 " and no --to", path, id, s.club[0] ? s.club : "its unknown club");
			return fail(h, err);
		}
	}
	if (rc == 0)
		rc = history_swing_get(h, to, &t, err, sizeof err);
	if (rc == 1) {
		snprintf(err, sizeof err, "%.400s: no swing %ld", path, to ? to : id);
		return fail(h, err);
	}
	if (rc < 0)
		return fail(h, err);
	history_out_compare(&s, &t, cmdtable_given(a, "--json"));
	history_close(h);
	return 0;
}

/* ---- list, stats, export ------------------------------------------------------ */

static int read_exec(const cmdtable_args *a)
{
	char err[HISTORY_MSG_LEN], path[4096];
	const char *name = sub_name(a);
	int json = cmdtable_given(a, "--json") > 0;
	history_filter f;
	history_filter_all(&f);
	if (strcmp(name, "export") == 0) {
		if (json && cmdtable_given(a, "--csv"))
			return cmdtable_usage_error(a, "--csv and --json exclude each other");
	} else {
		f.club = cmdtable_string(a, "--club");
		if (parse_since(a, &f.since_epoch))
			return 2;
	}
	history *h;
	if (open_db(a, &h, path, sizeof path))
		return 1;
	int rc;
	if (strcmp(name, "stats") == 0) {
		history_group *g;
		int by = cmdtable_choice(a, "--by");
		int n = history_stats(h, &f, by, &g, err, sizeof err);
		if (n < 0)
			return fail(h, err);
		history_out_stats(g, n, by, json);
		free(g);
		rc = 0;
	} else if (strcmp(name, "list") == 0) {
		rc = history_out_list(h, &f, json, err, sizeof err);
	} else {
		rc = history_out_export(h, json, err, sizeof err);
	}
	if (rc < 0)
		return fail(h, err);
	history_close(h);
	return 0;
}
