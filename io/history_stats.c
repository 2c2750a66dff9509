/* SPDX-License-Identifier: MIT */
/* swinglab io: the history's statistics per club, session or week (see
 * history.h). The rows come from the swing_summary table in one scan;
 * grouping, medians and bests are computed here. */
#include <config.h>

#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "io/history_db.h"

/* The k-th smallest of v[0..n-1] (0-based), reordering v so that v[k]
 * is it, smaller ones before, larger after (Hoare's selection: linear on
 * average, where sorting 100 000 values per metric was most of `stats`). */
static double select_kth(double *v, int n, int k)
{
	int lo = 0, hi = n - 1;
	while (lo < hi) {
		double pivot = v[lo + (hi - lo) / 2];
		int i = lo, j = hi;
		while (i <= j) {
			while (v[i] < pivot)
				i++;
			while (v[j] > pivot)
				j--;
			if (i <= j) {
				double t = v[i];
				v[i++] = v[j];
				v[j--] = t;
			}
		}
		if (k <= j)
			hi = j;
		else if (k >= i)
			lo = i;
		else
			break;
	}
	return v[k];
}

void history_stat_compute(double *values, int n, double target, history_metric_stat *out)
{
	int k = 0;
	for (int i = 0; i < n; i++)
		if (isfinite(values[i]))
			values[k++] = values[i];
	memset(out, 0, sizeof *out);
	out->n = k;
	out->mean = out->sd = out->median = out->min = out->max = out->best = NAN;
	if (k == 0)
		return;
	double sum = 0.0, lo = values[0], hi = values[0], best = values[0];
	for (int i = 0; i < k; i++) {
		double x = values[i];
		sum += x;
		lo = x < lo ? x : lo;
		hi = x > hi ? x : hi;
		/* Closest to the target; of two as close, the smaller. */
		if (isfinite(target) && (fabs(x - target) < fabs(best - target) ||
					 (fabs(x - target) == fabs(best - target) && x < best)))
			best = x;
	}
	out->mean = sum / k;
	if (k > 1) {
		double ss = 0.0;
		for (int i = 0; i < k; i++)
			ss += (values[i] - out->mean) * (values[i] - out->mean);
		out->sd = sqrt(ss / (k - 1));
	}
	out->min = lo;
	out->max = hi;
	out->best = isfinite(target) ? best : hi;
	double upper = select_kth(values, k, k / 2);
	if (k % 2) {
		out->median = upper;
	} else {
		/* The lower middle: the largest of the part before k / 2. */
		double lower = values[0];
		for (int i = 1; i < k / 2; i++)
			lower = values[i] > lower ? values[i] : lower;
		out->median = 0.5 * (lower + upper);
	}
}

/* The clubs by name: each club row's rank, equal names one rank, so that
 * a club at two lengths is one group and groups come out by name. */
typedef struct club_ranks {
	long max_id;
	int *rank_of;           /* by club id; -1: no such club */
	int n;
	char (*name)[32];       /* by rank */
} club_ranks;

static int load_clubs(history *h, club_ranks *c, char *err, size_t errlen)
{
	memset(c, 0, sizeof *c);
	sqlite3_stmt *st;
	if (history_db_prepare(h, "SELECT max(id), count(*) FROM club", &st, err, errlen) < 0)
		return -1;
	int n = 0;
	if (sqlite3_step(st) == SQLITE_ROW) {
		c->max_id = (long)sqlite3_column_int64(st, 0);
		n = sqlite3_column_int(st, 1);
	}
	sqlite3_finalize(st);
	c->rank_of = malloc(((size_t)c->max_id + 1) * sizeof *c->rank_of);
	c->name = calloc((size_t)n + 1, sizeof *c->name);
	if (!c->rank_of || !c->name) {
		snprintf(err, errlen, "%s: out of memory", h->path);
		return -1;
	}
	for (long i = 0; i <= c->max_id; i++)
		c->rank_of[i] = -1;
	if (history_db_prepare(h, "SELECT id, name FROM club ORDER BY name, id", &st, err, errlen) < 0)
		return -1;
	while (sqlite3_step(st) == SQLITE_ROW) {
		long id = (long)sqlite3_column_int64(st, 0);
		const char *name = (const char *)sqlite3_column_text(st, 1);
		/* Defensive: history_stats reads in one snapshot, so no club
		 * appears between the count and this list. */
		if (id > c->max_id)
			continue;
		if ((c->n == 0 || strcmp(c->name[c->n - 1], name) != 0) && c->n < n)
			snprintf(c->name[c->n++], sizeof c->name[0], "%s", name);
		if (id >= 0 && c->n > 0)
			c->rank_of[id] = c->n - 1;
	}
	sqlite3_finalize(st);
	return 0;
}

/* Every row the statistics use: its group key and summary values. */
typedef struct stat_rows {
	size_t n, cap;
	long long *key;
	double *v;              /* n_summary per row, in the metric table's order */
	int n_summary;
	int metric_of[SWL_METRIC_COUNT]; /* slot -> swl_metric_id */
} stat_rows;

#define KEY_UNKNOWN LLONG_MAX /* unknown club or week: the last group */
/* NULL as a number SQLite hands over with one sqlite3_column_double call
 * (a type test per value was a tenth of `stats`); no metric comes near. */
#define NULL_REAL "1e308"
#define IS_NULL_REAL(v) ((v) >= 1e307)

/* The row's group key: the club's rank, the session id, or the ISO week
 * (year * 100 + week) of its time in local time. */
static long long row_key(sqlite3_stmt *st, int by, const club_ranks *c)
{
	if (by == HISTORY_BY_CLUB) {
		long id = (long)sqlite3_column_int64(st, 0); /* -1: unknown */
		return id >= 0 && id <= c->max_id && c->rank_of[id] >= 0 ? c->rank_of[id] : KEY_UNKNOWN;
	}
	if (by == HISTORY_BY_SESSION)
		return sqlite3_column_int64(st, 1);
	double epoch = sqlite3_column_double(st, 2);
	if (IS_NULL_REAL(epoch))
		return KEY_UNKNOWN;
	time_t t = (time_t)floor(epoch);
	struct tm tm;
	char buf[16];
	localtime_r(&t, &tm);
	strftime(buf, sizeof buf, "%G%V", &tm);
	return atoll(buf);
}

static int rows_push(stat_rows *r, sqlite3_stmt *st, long long key)
{
	if (r->n == r->cap) {
		size_t cap = r->cap ? r->cap * 2 : 4096;
		long long *k = realloc(r->key, cap * sizeof *k);
		if (k)
			r->key = k;
		double *v = realloc(r->v, cap * (size_t)r->n_summary * sizeof *v);
		if (v)
			r->v = v;
		if (!k || !v)
			return -1;
		r->cap = cap;
	}
	r->key[r->n] = key;
	double *v = &r->v[r->n * (size_t)r->n_summary];
	for (int m = 0; m < r->n_summary; m++) {
		v[m] = sqlite3_column_double(st, 3 + m);
		if (IS_NULL_REAL(v[m]))
			v[m] = NAN;
	}
	r->n++;
	return 0;
}

/* qsort_r's comparison of two row indices by their keys (ctx), then by
 * index (the table's order within a group). */
static int cmp_index(const void *a, const void *b, void *ctx)
{
	const long long *keys = ctx;
	long long x = keys[*(const uint32_t *)a], y = keys[*(const uint32_t *)b];
	if (x != y)
		return (x > y) - (x < y);
	return (*(const uint32_t *)a > *(const uint32_t *)b) - (*(const uint32_t *)a < *(const uint32_t *)b);
}

/* The session header of session id ("" none). */
static void session_uuid(history *h, long id, char *buf, size_t len)
{
	sqlite3_stmt *st;
	char err[64];
	buf[0] = '\0';
	if (history_db_prepare(h, "SELECT uuid FROM session WHERE id = ?1", &st, err, sizeof err) < 0)
		return;
	sqlite3_bind_int64(st, 1, id);
	if (sqlite3_step(st) == SQLITE_ROW && sqlite3_column_text(st, 0))
		snprintf(buf, len, "%s", (const char *)sqlite3_column_text(st, 0));
	sqlite3_finalize(st);
}

static void fill_group(history *h, history_group *g, const stat_rows *r, const uint32_t *idx, size_t n,
		       int by, const club_ranks *c, const char *filter_club, double *scratch)
{
	long long key = r->key[idx[0]];
	memset(g, 0, sizeof *g);
	g->count = (int)n;
	if (by == HISTORY_BY_CLUB && key != KEY_UNKNOWN)
		snprintf(g->club, sizeof g->club, "%s", c->name[key]);
	else if (by != HISTORY_BY_CLUB && filter_club)
		snprintf(g->club, sizeof g->club, "%s", filter_club);
	if (by == HISTORY_BY_SESSION) {
		g->session_id = (long)key;
		session_uuid(h, g->session_id, g->session, sizeof g->session);
	}
	if (by == HISTORY_BY_WEEK && key != KEY_UNKNOWN)
		snprintf(g->week, sizeof g->week, "%04d-W%02d", (int)(key / 100 % 10000), (int)(key % 100));
	for (int k = 0; k < r->n_summary; k++) {
		int m = r->metric_of[k];
		for (size_t i = 0; i < n; i++)
			scratch[i] = r->v[idx[i] * (size_t)r->n_summary + (size_t)k];
		history_stat_compute(scratch, (int)n, swl_metric_target(m), &g->metric[m]);
	}
}

/* Rows -> groups: sort the row indices by key, one group per run. */
static int make_groups(history *h, const stat_rows *r, int by, const club_ranks *c, const char *filter_club,
		       history_group **out)
{
	uint32_t *idx = malloc((r->n + 1) * sizeof *idx);
	double *scratch = malloc((r->n + 1) * sizeof *scratch);
	history_group *g = NULL;
	int n_groups = 0;
	if (!idx || !scratch)
		goto done;
	for (size_t i = 0; i < r->n; i++)
		idx[i] = (uint32_t)i;
	qsort_r(idx, r->n, sizeof *idx, cmp_index, r->key);
	for (size_t i = 0; i < r->n; i++)
		n_groups += i == 0 || r->key[idx[i]] != r->key[idx[i - 1]];
	g = calloc((size_t)n_groups + 1, sizeof *g);
	if (!g)
		goto done;
	int k = 0;
	for (size_t lo = 0; lo < r->n;) {
		size_t hi = lo + 1;
		while (hi < r->n && r->key[idx[hi]] == r->key[idx[lo]])
			hi++;
		fill_group(h, &g[k++], r, idx + lo, hi - lo, by, c, filter_club, scratch);
		lo = hi;
	}
done:
	free(idx);
	free(scratch);
	*out = g;
	return g ? n_groups : -1;
}

/* One scan of swing_summary in the table's order; grouping in memory
 * (clubs by name, sessions by id, weeks in order), so that SQLite neither
 * joins nor sorts 100 000 rows. */
int history_stats(history *h, const history_filter *f, int by, history_group **groups,
		  char *err, size_t errlen)
{
	*groups = NULL;
	club_ranks clubs;
	stat_rows r = {0};
	int n = -1;
	/* One read transaction: the clubs and the swings of one snapshot
	 * (WAL), whatever another writer commits meanwhile. */
	if (history_db_exec(h, "BEGIN", err, errlen) < 0)
		return -1;
	if (load_clubs(h, &clubs, err, errlen) < 0)
		goto done;
	char sql[2048], cols[1024];
	int unknown_club = f->club && (!f->club[0] || strcmp(f->club, "unknown") == 0);
	for (int m = 0; m < SWL_METRIC_COUNT; m++)
		if (swl_metric_get(m)->summary)
			r.metric_of[r.n_summary++] = m;
	history_db_summary_sql(cols, sizeof cols, "coalesce(", ", " NULL_REAL ")");
	snprintf(sql, sizeof sql,
		 "SELECT coalesce(club_id, -1), session_id, coalesce(t_epoch, " NULL_REAL "), %s"
		 " FROM swing_summary WHERE excluded = 0%s%s", cols,
		 unknown_club ? " AND club_id IS NULL"
			      : f->club ? " AND club_id IN (SELECT id FROM club WHERE name = ?1)" : "",
		 isfinite(f->since_epoch) ? " AND t_epoch >= ?2" : "");
	sqlite3_stmt *st;
	if (history_db_prepare(h, sql, &st, err, errlen) < 0)
		goto done;
	if (f->club && !unknown_club)
		sqlite3_bind_text(st, 1, f->club, -1, SQLITE_STATIC);
	if (isfinite(f->since_epoch))
		sqlite3_bind_double(st, 2, f->since_epoch);
	int rc, oom = 0;
	while (!oom && (rc = sqlite3_step(st)) == SQLITE_ROW)
		oom = rows_push(&r, st, row_key(st, by, &clubs)) < 0;
	sqlite3_finalize(st);
	if (!oom && rc != SQLITE_DONE) {
		history_db_fail(h, err, errlen, NULL);
		goto done;
	}
	n = oom ? -1 : make_groups(h, &r, by, &clubs, f->club, groups);
	if (n < 0)
		snprintf(err, errlen, "%s: out of memory", h->path);
done:
	sqlite3_exec(h->db, "COMMIT", NULL, NULL, NULL);
	free(clubs.rank_of);
	free(clubs.name);
	free(r.key);
	free(r.v);
	return n;
}
