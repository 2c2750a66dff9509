/* SPDX-License-Identifier: MIT */
/* swinglab smooth: the Kalman smoother of chapter 4 from the command line.
 *
 *   smooth --model MODEL MARKERS   marker file (C3D/TRC) + chain model:
 *                                  q, q', q'' of every DOF, CSV
 *   smooth --angles CSV            columns of a CSV (e.g. fuse output),
 *                                  per node when there is a node column
 *   smooth --compare               the simulation study, Tables 4.1-4.4
 */
#include <config.h>

#include <ctype.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/kalman/chain.h"
#include "core/base/error.h"
#include "core/base/numparse.h"
#include "core/kalman/smooth.h"
#include "core/kalman/smooth_study.h"
#include "io/c3d.h"
#include "io/datadir.h"
#include "tui/commands/commands.h"
#include "tui/commands/json.h"
#include "tui/cmdtable.h"

#define CMD "smooth"

static const cmdtable_opt smooth_opts[] = {
	{CT_STRING("--model", "MODEL", NULL,
		   "kinematic chain: a .chain file, or a bundled model name (golf2: hub-arm-club double "
		   "pendulum; gait21: 21-DOF lower body, 30 markers). Markers match chain markers by label; the "
		   "rest of the file is ignored. MARKERS: a C3D or TRC file; output CSV frame,t_s, then per DOF "
		   "NAME,NAME_vel,NAME_acc (rad, rad/s, rad/s^2; m for translations)")},
	{CT_FILE("--angles", "CSV",
		 "smooth columns of a CSV with a t_s column (fuse output); rows are grouped by a 'node' column "
		 "if there is one; empty or nan cells are gaps. Output t_s[,node], then per column "
		 "NAME,NAME_vel,NAME_acc")},
	{CT_STRING("--column", "NAME", NULL, "a column to smooth (repeatable; default: all numeric)"), .repeat = 1},
	{CT_FILE("--output", "FILE", "write the CSV to FILE instead of stdout"), .short_name = 'o'},
	{CT_INT("--order", "K", 1, 4, "3", "", "process model order (--compare runs K=2,3,4)")},
	{CT_FLAG("--filter", "forward filter only (no backward pass)")},
	{CT_OPEN("--sigma-meas", "S", 0, 1e9, NULL, "",
		 "measurement noise std: metres for markers and --compare (default 0.001), column units for "
		 "--angles (0.5)")},
	{CT_OPEN("--sigma-rot", "S", 0, 1e12, NULL, "",
		 "process noise: std of the (K+1)-th derivative of rotational DOFs (default for K: 8, 150, 1500, "
		 "30000)")},
	{CT_OPEN("--sigma-trans", "S", 0, 1e12, NULL, "",
		 "the same for translational DOFs (1, 20, 200, 4000); --compare always uses these defaults per K")},
	{CT_OPEN("--sigma-proc", "S", 0, 1e12, NULL, "",
		 "process noise for --angles columns (default: sigma-rot of K scaled by 57.3, i.e. for angles in "
		 "degrees)")},
	{CT_INT("--iterations", "N", 0, 20, "2", "", "re-linearised smoother passes for markers and --compare")},
	{CT_FLAG("--compare", "run the simulation study on synthetic markers from the model's known motion "
			      "(default model gait21): no errors, 1 mm noise, soft-tissue artefacts 5-25 mm, a segment "
			      "10 % too long, a joint centre dislocated by 16.8 mm; GOM (per-frame IK + differences), "
			      "GOM with a 6 Hz zero-lag Butterworth, KF (K=3), KS K=2,3,4; Tables 4.1-4.4")},
	{CT_INT("--frames", "N", 20, 100000, NULL, "", "frames of the study (default 220 = two strides at 100 Hz)")},
	{CT_INT("--seed", "N", 0, 2147483647L, "1", "", "noise and artefact seed")},
	{CT_FLAG("--json", "the study's tables as one JSON object")},
};

static int smooth_exec(const cmdtable_args *a);

const cmdtable_command cmd_smooth_table = {
	.name = "smooth",
	.synopsis = "--model MODEL MARKERS [OPTIONS]  |  --angles CSV [--column NAME]... [OPTIONS]  |  "
		    "--compare [--model MODEL] [--frames N] [--seed N] [--json]",
	.about = "Kalman smoothing (chapter 4): a forward Kalman filter and the Rauch-Tung-\n"
		 "Striebel backward pass, process model 'K-th derivative constant'.\n",
	.opts = smooth_opts,
	.n_opts = CT_COUNT(smooth_opts),
	.max_args = 1,
	.exec = smooth_exec,
};

/* ---- model files ---- */
static char *read_text(const char *path, size_t *len)
{
	unsigned char *b = NULL;
	if (c3d_slurp(path, &b, len) != 0)
		return NULL;
	char *t = realloc(b, *len + 1);
	if (!t) {
		free(b);
		return NULL;
	}
	t[*len] = '\0';
	return t;
}

static swl_chain *load_model(const char *name)
{
	char path[PATH_MAX + 64];
	size_t len = 0;
	char *text = NULL;
	const char *used = name;
	if (access(name, R_OK) == 0) {
		text = read_text(name, &len);
	} else if (!strchr(name, '/')) {
		char dir[PATH_MAX];
		if (datadir_find(DATADIR_MODELS, dir, sizeof dir) == 0 &&
		    snprintf(path, sizeof path, "%s/%s.chain", dir, name) < (int)sizeof path &&
		    access(path, R_OK) == 0) {
			text = read_text(path, &len);
			used = path;
		}
	}
	if (!text) {
		fprintf(stderr, "swinglab " CMD ": %s: cannot read the model (a .chain file or a bundled name: golf2, gait21)\n", name);
		return NULL;
	}
	swl_chain *c = NULL;
	char err[256];
	int rc = swl_chain_parse(text, len, &c, err, sizeof err);
	free(text);
	if (rc != 0) {
		fprintf(stderr, "swinglab " CMD ": %s:%s\n", used, strncmp(err, "line ", 5) == 0 ? err + 5 : err);
		return NULL;
	}
	return c;
}

struct opts {
	const char *model, *angles, *out, *input;
	const char *columns[64];
	int ncolumns;
	long order, iterations, frames, seed;
	int filter, compare, json;
	double sigma_meas, sigma_rot, sigma_trans, sigma_proc;
};

/* ---- markers + chain ---- */
static double unit_scale(const char *u)
{
	if (strcmp(u, "mm") == 0)
		return 0.001;
	if (strcmp(u, "cm") == 0)
		return 0.01;
	if (strcmp(u, "m") == 0)
		return 1.0;
	return NAN;
}

static int run_markers(const struct opts *o, FILE *out)
{
	swl_chain *c = load_model(o->model);
	if (!c)
		return 1;
	swl_markers m;
	char err[300];
	if (c3d_read_any(o->input, &m, NULL, NULL, err, sizeof err) != 0) {
		fprintf(stderr, "swinglab " CMD ": %s\n", err);
		swl_chain_free(c);
		return 1;
	}
	int rcx = 1;
	double us = unit_scale(m.units);
	int M = swl_chain_nmarkers(c), J = swl_chain_ndof(c), n = m.n_frames, matched = 0;
	int *map = malloc(sizeof(int) * (size_t)M);
	double *z = malloc(sizeof(double) * 3 * (size_t)M * (size_t)(n ? n : 1));
	unsigned char *valid = calloc((size_t)M * (size_t)(n ? n : 1), 1);
	double *xs = malloc(sizeof(double) * (size_t)J * 5 * (size_t)(n ? n : 1));
	swl_eks *e = NULL;
	if (!map || !z || !valid || !xs) {
		fprintf(stderr, "swinglab " CMD ": out of memory\n");
		goto done;
	}
	if (!isfinite(us)) {
		fprintf(stderr, "swinglab " CMD ": %s: unknown length unit '%s' (mm, cm or m)\n", o->input, m.units);
		goto done;
	}
	for (int k = 0; k < M; k++) {
		map[k] = -1;
		for (int i = 0; i < m.n_points; i++)
			if (m.labels[i] && strcmp(m.labels[i], swl_chain_marker_name(c, k)) == 0)
				map[k] = i;
		matched += map[k] >= 0;
	}
	if (matched * 3 < J) {
		fprintf(stderr, "swinglab " CMD ": %s: only %d of the model's %d markers are in the file (need %d coordinates for %d DOFs)\n",
			o->input, matched, M, J, J);
		goto done;
	}
	if (n < 2) {
		fprintf(stderr, "swinglab " CMD ": %s: fewer than 2 frames\n", o->input);
		goto done;
	}
	for (int f = 0; f < n; f++)
		for (int k = 0; k < M; k++) {
			if (map[k] < 0)
				continue;
			size_t src = (size_t)f * (size_t)m.n_points + (size_t)map[k], dst = (size_t)f * (size_t)M + (size_t)k;
			valid[dst] = m.valid[src];
			for (int a = 0; a < 3; a++)
				z[3 * dst + (size_t)a] = m.xyz[3 * src + (size_t)a] * us;
		}
	e = swl_eks_new(c, (int)o->order, n);
	if (!e) {
		fprintf(stderr, "swinglab " CMD ": out of memory for %d frames of %d DOFs\n", n, J);
		goto done;
	}
	swl_eks_params p;
	memset(&p, 0, sizeof p);
	p.order = (int)o->order;
	p.dt = 1.0 / m.rate;
	p.sigma_meas = o->sigma_meas > 0 ? o->sigma_meas : 0.001;
	swl_study_default_sigma(p.order, &p.sigma_rot, &p.sigma_trans);
	if (o->sigma_rot > 0)
		p.sigma_rot = o->sigma_rot;
	if (o->sigma_trans > 0)
		p.sigma_trans = o->sigma_trans;
	p.iterations = (int)o->iterations;
	p.mode = o->filter ? SWL_SMOOTH_FILTER : SWL_SMOOTH_RTS;
	int rc = swl_eks_run(e, &p, z, valid, n, xs);
	if (rc != 0) {
		fprintf(stderr, "swinglab " CMD ": %s: smoother failed: %s\n", o->input, swl_strerror(rc));
		goto done;
	}
	int ns = p.order + 1;
	fprintf(out, "frame,t_s");
	for (int j = 0; j < J; j++) {
		const char *dn = swl_chain_dof_name(c, j);
		fprintf(out, ",%s,%s_vel,%s_acc", dn, dn, dn);
	}
	fprintf(out, "\n");
	for (int f = 0; f < n; f++) {
		fprintf(out, "%d,%.6f", m.first_frame + f, f * p.dt);
		for (int j = 0; j < J; j++) {
			const double *x = xs + ((size_t)f * (size_t)J + (size_t)j) * (size_t)ns;
			fprintf(out, ",%.9g,%.9g,%.9g", x[0], x[1], ns > 2 ? x[2] : 0.0);
		}
		fprintf(out, "\n");
	}
	rcx = 0;
done:
	swl_eks_free(e);
	free(map); free(z); free(valid); free(xs);
	swl_markers_free(&m);
	swl_chain_free(c);
	return rcx;
}

/* ---- CSV columns (fuse output) ---- */
struct table {
	int ncol, nrow;
	char **names;
	char **cells; /* nrow * ncol, owned strings */
};

static void table_free(struct table *t)
{
	for (int i = 0; i < t->ncol; i++)
		free(t->names[i]);
	for (long i = 0; i < (long)t->nrow * t->ncol; i++)
		free(t->cells[i]);
	free(t->names);
	free(t->cells);
}

static int split(char *line, char **f, int max)
{
	int n = 0;
	char *s = line;
	for (;;) {
		char *c = strchr(s, ',');
		if (c)
			*c = '\0';
		if (n < max)
			f[n] = s;
		n++;
		if (!c)
			break;
		s = c + 1;
	}
	return n;
}

static int read_table(const char *path, struct table *t)
{
	size_t len;
	char *text = read_text(path, &len);
	memset(t, 0, sizeof *t);
	if (!text) {
		fprintf(stderr, "swinglab " CMD ": %s: cannot read\n", path);
		return -1;
	}
	char *save = NULL, *line = strtok_r(text, "\n", &save);
	char *f[256];
	int lineno = 1;
	if (!line) {
		fprintf(stderr, "swinglab " CMD ": %s: empty file\n", path);
		free(text);
		return -1;
	}
	line[strcspn(line, "\r")] = '\0';
	t->ncol = split(line, f, 256);
	if (t->ncol > 256) {
		fprintf(stderr, "swinglab " CMD ": %s:1: more than 256 columns\n", path);
		free(text);
		return -1;
	}
	t->names = calloc((size_t)t->ncol, sizeof *t->names);
	for (int i = 0; i < t->ncol; i++)
		t->names[i] = strdup(f[i]);
	int cap = 0;
	while ((line = strtok_r(NULL, "\n", &save)) != NULL) {
		lineno++;
		line[strcspn(line, "\r")] = '\0';
		if (!line[0])
			continue;
		int n = split(line, f, 256);
		if (n != t->ncol) {
			fprintf(stderr, "swinglab " CMD ": %s:%d: expected %d fields, found %d\n", path, lineno, t->ncol, n);
			free(text);
			return -1;
		}
		if (t->nrow == cap) {
			cap = cap ? cap * 2 : 1024;
			char **nc = realloc(t->cells, sizeof(char *) * (size_t)cap * (size_t)t->ncol);
			if (!nc) {
				free(text);
				return -1;
			}
			t->cells = nc;
		}
		for (int i = 0; i < t->ncol; i++)
			t->cells[(size_t)t->nrow * (size_t)t->ncol + (size_t)i] = strdup(f[i]);
		t->nrow++;
	}
	free(text);
	return 0;
}

static int col_index(const struct table *t, const char *name)
{
	for (int i = 0; i < t->ncol; i++)
		if (strcmp(t->names[i], name) == 0)
			return i;
	return -1;
}

static double cell_num(const struct table *t, int r, int c)
{
	const char *s = t->cells[(size_t)r * (size_t)t->ncol + (size_t)c];
	double v;
	if (!s[0] || swl_parse_double_str(s, &v) != 0)
		return NAN;
	return v;
}

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return x < y ? -1 : x > y;
}

/* The columns to smooth into cols[] (at most 64): the --column names, or
 * every numeric column but time, node and frame. Returns their count, or
 * -1 when a named column is missing (printed). */
static int pick_columns(const struct opts *o, const struct table *t, int tcol, int ncol, int *cols)
{
	int nc = 0;
	if (o->ncolumns > 0) {
		for (int k = 0; k < o->ncolumns; k++) {
			int c = col_index(t, o->columns[k]);
			if (c < 0) {
				fprintf(stderr, "swinglab " CMD ": %s:1: no column '%s'\n", o->angles, o->columns[k]);
				return -1;
			}
			cols[nc++] = c;
		}
		return nc;
	}
	for (int c = 0; c < t->ncol && nc < 64; c++) {
		if (c == tcol || c == ncol || strcmp(t->names[c], "frame") == 0)
			continue;
		int numeric = t->nrow > 0;
		for (int r = 0; r < t->nrow && numeric; r++) {
			const char *sv = t->cells[(size_t)r * (size_t)t->ncol + (size_t)c];
			double v;
			numeric = !sv[0] || swl_parse_double_str(sv, &v) == 0;
		}
		if (numeric)
			cols[nc++] = c;
	}
	return nc;
}

/* One node's rows: the table's rows, the chosen columns and where they
 * land on the node's uniform time grid. */
struct node_rows {
	const struct table *t;
	int tcol;
	const int *cols;
	int nc;
	const char *node;       /* its name, NULL: no node column, all rows */
	int *rows, n;           /* the rows of the node, in file order */
	double t0, dt;          /* the grid: first time, median step */
	long G;                 /* grid points */
	long *gi;               /* grid index of each row */
};

/* The rows of the node of row r0 (all rows without a node column) into
 * nr->rows, marking them in done. */
static void node_collect(struct node_rows *nr, int ncol, int r0, char *done)
{
	const struct table *t = nr->t;
	nr->n = 0;
	nr->node = ncol >= 0 ? t->cells[(size_t)r0 * (size_t)t->ncol + (size_t)ncol] : NULL;
	for (int r = r0; r < t->nrow; r++)
		if (!nr->node || strcmp(t->cells[(size_t)r * (size_t)t->ncol + (size_t)ncol], nr->node) == 0) {
			nr->rows[nr->n++] = r;
			done[r] = 1;
		}
}

/* A uniform grid at the median step of the node's times (z: scratch of
 * n doubles); missing rows become gaps. Returns 0, or -1 when the times
 * do not increase or would need a grid far longer than the rows. */
static int node_grid(struct node_rows *nr, double *z)
{
	const struct table *t = nr->t;
	int n = nr->n;
	nr->t0 = cell_num(t, nr->rows[0], nr->tcol);
	for (int i = 0; i + 1 < n; i++)
		z[i] = cell_num(t, nr->rows[i + 1], nr->tcol) - cell_num(t, nr->rows[i], nr->tcol);
	nr->dt = NAN;
	int bad_t = n < 2 || !isfinite(nr->t0);
	for (int i = 0; i + 1 < n && !bad_t; i++)
		bad_t = !(z[i] > 0);
	if (!bad_t) {
		qsort(z, (size_t)(n - 1), sizeof(double), cmp_double);
		nr->dt = z[(n - 1) / 2];
	}
	nr->G = bad_t ? 0 : lround((cell_num(t, nr->rows[n - 1], nr->tcol) - nr->t0) / nr->dt) + 1;
	return bad_t || nr->G > 20L * n + 1000 ? -1 : 0;
}

/* Smooth every column of the node on its grid into rg (per column G x 5
 * states) and write the node's rows to out. Returns 0 or -1 (printed). */
static int node_smooth(const struct opts *o, struct node_rows *nr, double *zg, double *rg, swl_smooth *sg,
		       FILE *out)
{
	const struct table *t = nr->t;
	int ns = (int)o->order + 1;
	long G = nr->G;
	double srot, strans;
	swl_study_default_sigma((int)o->order, &srot, &strans);
	for (int i = 0; i < nr->n; i++)
		nr->gi[i] = lround((cell_num(t, nr->rows[i], nr->tcol) - nr->t0) / nr->dt);
	for (int k = 0; k < nr->nc; k++) {
		for (long g = 0; g < G; g++)
			zg[g] = NAN;
		for (int i = 0; i < nr->n; i++)
			if (nr->gi[i] >= 0 && nr->gi[i] < G)
				zg[nr->gi[i]] = cell_num(t, nr->rows[i], nr->cols[k]);
		swl_smooth_params p;
		memset(&p, 0, sizeof p);
		p.order = (int)o->order;
		p.dt = nr->dt;
		p.sigma_meas = o->sigma_meas > 0 ? o->sigma_meas : 0.5;
		p.sigma_proc = o->sigma_proc > 0 ? o->sigma_proc : srot * 180.0 / M_PI;
		double *dst = rg + (size_t)k * (size_t)G * 5;
		int rc = swl_smooth_run(sg, &p, zg, 1, (int)G, o->filter ? SWL_SMOOTH_FILTER : SWL_SMOOTH_RTS, dst, NULL);
		if (rc == SWL_ERR_DATA) {
			for (long i = 0; i < G * ns; i++)
				dst[i] = NAN; /* a column with too little data: gaps, not a failure */
		} else if (rc != 0) {
			fprintf(stderr, "swinglab " CMD ": %s: column %s: %s\n", o->angles, t->names[nr->cols[k]], swl_strerror(rc));
			return -1;
		}
	}
	for (int i = 0; i < nr->n; i++) {
		fprintf(out, "%s", t->cells[(size_t)nr->rows[i] * (size_t)t->ncol + (size_t)nr->tcol]);
		if (nr->node)
			fprintf(out, ",%s", nr->node);
		for (int k = 0; k < nr->nc; k++) {
			const double *x = rg + (size_t)k * (size_t)G * 5 + (size_t)nr->gi[i] * (size_t)ns;
			fprintf(out, ",%.9g,%.9g,%.9g", x[0], x[1], ns > 2 ? x[2] : 0.0);
		}
		fprintf(out, "\n");
	}
	return 0;
}

/* One node: its rows, its grid, the smoothing and its output, with the
 * grid's arrays. Returns 0 or -1 (printed). */
static int angles_node(const struct opts *o, struct node_rows *nr, double *z, FILE *out)
{
	if (node_grid(nr, z) != 0) {
		fprintf(stderr, "swinglab " CMD ": %s: t_s does not increase steadily%s%s\n", o->angles,
			nr->node ? " for node " : "", nr->node ? nr->node : "");
		return -1;
	}
	long G = nr->G;
	nr->gi = malloc(sizeof(long) * (size_t)nr->n);
	double *zg = malloc(sizeof(double) * (size_t)G);
	double *rg = malloc(sizeof(double) * (size_t)G * 5 * (size_t)nr->nc);
	swl_smooth *sg = swl_smooth_new((int)G);
	int rc = -1;
	if (!nr->gi || !zg || !rg || !sg)
		fprintf(stderr, "swinglab " CMD ": out of memory\n");
	else
		rc = node_smooth(o, nr, zg, rg, sg, out);
	free(nr->gi); free(zg); free(rg); swl_smooth_free(sg);
	nr->gi = NULL;
	return rc;
}

static int run_angles(const struct opts *o, FILE *out)
{
	struct table t;
	if (read_table(o->angles, &t) != 0) {
		table_free(&t);
		return 1;
	}
	int rcx = 1;
	int tcol = col_index(&t, "t_s"), ncol = col_index(&t, "node");
	int cols[64], nc = 0;
	double *z = NULL;
	char *done_node = NULL;
	struct node_rows nr = {.t = &t, .tcol = tcol, .cols = cols};
	if (tcol < 0) {
		fprintf(stderr, "swinglab " CMD ": %s:1: no t_s column\n", o->angles);
		goto done;
	}
	if ((nc = pick_columns(o, &t, tcol, ncol, cols)) < 0)
		goto done;
	if (nc == 0 || t.nrow < 2) {
		fprintf(stderr, "swinglab " CMD ": %s: nothing to smooth (no numeric column or fewer than 2 rows)\n", o->angles);
		goto done;
	}
	nr.nc = nc;
	nr.rows = malloc(sizeof(int) * (size_t)t.nrow);
	z = malloc(sizeof(double) * (size_t)t.nrow);
	done_node = calloc((size_t)t.nrow, 1);
	if (!nr.rows || !z || !done_node) {
		fprintf(stderr, "swinglab " CMD ": out of memory\n");
		goto done;
	}
	fprintf(out, "t_s%s", ncol >= 0 ? ",node" : "");
	for (int k = 0; k < nc; k++)
		fprintf(out, ",%s,%s_vel,%s_acc", t.names[cols[k]], t.names[cols[k]], t.names[cols[k]]);
	fprintf(out, "\n");
	for (int r0 = 0; r0 < t.nrow; r0++) {
		if (done_node[r0])
			continue;
		node_collect(&nr, ncol, r0, done_node);
		if (angles_node(o, &nr, z, out) != 0)
			goto done;
	}
	rcx = 0;
done:
	free(nr.rows); free(z); free(done_node);
	table_free(&t);
	return rcx;
}

/* ---- the study ---- */
static const char *const table_title[4] = {
	"Table 4.1: marker error d_RMS (mm)",
	"Table 4.2: percentage error of the generalized coordinates, eps_pos (%)",
	"Table 4.3: percentage error of the generalized accelerations, eps_acc (%)",
	"Table 4.4: percentage error of the joint moments, eps_T (%)"};
static const char *const table_key[4] = {"d_rms_mm", "eps_pos", "eps_acc", "eps_t"};

static double table_value(const swl_study_result *r, int t, int c, int m)
{
	switch (t) {
	case 0: return r->d_rms[c][m] * 1000.0;
	case 1: return r->eps_pos[c][m];
	case 2: return r->eps_acc[c][m];
	default: return r->eps_t[c][m];
	}
}

static int run_compare(const struct opts *o, FILE *out)
{
	swl_chain *c = load_model(o->model ? o->model : "gait21");
	if (!c)
		return 1;
	swl_study_params p;
	swl_study_defaults(&p);
	if (o->frames > 0)
		p.frames = (int)o->frames;
	p.seed = (uint64_t)o->seed;
	p.iterations = (int)o->iterations;
	if (o->sigma_meas > 0)
		p.sigma_meas = o->sigma_meas;
	swl_study_result r;
	int rc = swl_study_run(c, &p, &r);
	if (rc != 0) {
		fprintf(stderr, "swinglab " CMD ": %s: the study failed: %s%s\n", swl_chain_name(c), swl_strerror(rc),
			rc == SWL_ERR_ARG ? " (does the model have motion and study lines?)" : "");
		swl_chain_free(c);
		return 1;
	}
	if (o->json) {
		json_out w;
		json_init(&w, out, 0);
		json_obj_begin(&w, NULL);
		json_str(&w, "model", swl_chain_name(c));
		json_int(&w, "dofs", swl_chain_ndof(c));
		json_int(&w, "markers", swl_chain_nmarkers(c));
		json_int(&w, "joint_dofs", r.n_joint_dofs);
		json_int(&w, "frames", p.frames);
		json_num(&w, "rate_hz", p.rate);
		json_arr_begin(&w, "methods");
		for (int m = 0; m < SWL_STUDY_NMETH; m++)
			json_str(&w, NULL, swl_study_method_name(m));
		json_arr_end(&w);
		json_arr_begin(&w, "conditions");
		for (int cd = 0; cd < SWL_STUDY_NCOND; cd++)
			json_str(&w, NULL, swl_study_condition_name(cd));
		json_arr_end(&w);
		for (int t = 0; t < 4; t++) {
			json_arr_begin(&w, table_key[t]);
			for (int cd = 0; cd < SWL_STUDY_NCOND; cd++) {
				json_arr_begin(&w, NULL);
				for (int m = 0; m < SWL_STUDY_NMETH; m++)
					json_num(&w, NULL, table_value(&r, t, cd, m));
				json_arr_end(&w);
			}
			json_arr_end(&w);
		}
		json_obj_end(&w);
		json_finish(&w);
	} else {
		fprintf(out, "Simulation study of chapter 4: model %s (%d DOFs, %d markers, %d with joint moments),\n"
			     "%d frames at %g Hz, seed %lu. GOM = per-frame IK (Levenberg-Marquardt from the previous\n"
			     "frame) + central differences; GOM+LP = the same after a %g Hz zero-lag Butterworth;\n"
			     "KF = extended Kalman filter K=%d; KS = iterated extended Kalman smoother (%d re-linearised passes).\n",
			swl_chain_name(c), swl_chain_ndof(c), swl_chain_nmarkers(c), r.n_joint_dofs, p.frames, p.rate,
			(unsigned long)p.seed, p.lowpass_hz, p.kf_order, p.iterations);
		for (int t = 0; t < 4; t++) {
			fprintf(out, "\n%s\n%-26s", table_title[t], "");
			for (int m = 0; m < SWL_STUDY_NMETH; m++)
				fprintf(out, " %9s", swl_study_method_name(m));
			fprintf(out, "\n");
			for (int cd = 0; cd < SWL_STUDY_NCOND; cd++) {
				fprintf(out, "%-26s", swl_study_condition_name(cd));
				for (int m = 0; m < SWL_STUDY_NMETH; m++)
					fprintf(out, " %9.3f", table_value(&r, t, cd, m));
				fprintf(out, "\n");
			}
		}
	}
	swl_chain_free(c);
	return 0;
}

int cmd_smooth(int argc, char **argv)
{
	return cmdtable_run(&cmd_smooth_table, argc, argv);
}

static int smooth_exec(const cmdtable_args *a)
{
	struct opts o;
	memset(&o, 0, sizeof o);
	o.model = cmdtable_string(a, "--model");
	o.angles = cmdtable_string(a, "--angles");
	o.out = cmdtable_string(a, "--output");
	o.input = a->argc ? a->argv[0] : NULL;
	if (cmdtable_given(a, "--column") > 64)
		return cmdtable_usage_error(a, "at most 64 columns");
	for (int i = 0; i < cmdtable_given(a, "--column"); i++)
		o.columns[o.ncolumns++] = cmdtable_nth(a, "--column", i);
	o.order = cmdtable_long(a, "--order");
	o.iterations = cmdtable_long(a, "--iterations");
	o.frames = cmdtable_long(a, "--frames");
	o.seed = cmdtable_long(a, "--seed");
	o.sigma_meas = cmdtable_given(a, "--sigma-meas") ? cmdtable_double(a, "--sigma-meas") : 0;
	o.sigma_rot = cmdtable_given(a, "--sigma-rot") ? cmdtable_double(a, "--sigma-rot") : 0;
	o.sigma_trans = cmdtable_given(a, "--sigma-trans") ? cmdtable_double(a, "--sigma-trans") : 0;
	o.sigma_proc = cmdtable_given(a, "--sigma-proc") ? cmdtable_double(a, "--sigma-proc") : 0;
	o.filter = cmdtable_given(a, "--filter");
	o.compare = cmdtable_given(a, "--compare");
	o.json = cmdtable_given(a, "--json");
	int modes = o.compare + (o.angles != NULL) + (o.input != NULL);
	if (modes != 1 || (o.input && !o.model) || (o.angles && o.model) || (o.json && !o.compare))
		return cmdtable_usage_error(a, "give exactly one of: --model MODEL MARKERS, --angles CSV, --compare");
	FILE *out = stdout;
	if (o.out && !(out = fopen(o.out, "w"))) {
		fprintf(stderr, "swinglab " CMD ": %s: cannot create\n", o.out);
		return 1;
	}
	int rc = o.compare ? run_compare(&o, out) : o.angles ? run_angles(&o, out) : run_markers(&o, out);
	if ((out != stdout ? fclose(out) : fflush(out)) != 0 && rc == 0) {
		fprintf(stderr, "swinglab " CMD ": %s: write failed\n", o.out ? o.out : "stdout");
		rc = 1;
	}
	return rc;
}
