/* SPDX-License-Identifier: MIT */
/*
 * swinglab tui: the simulate screen. A form of parameters with their
 * defaults and units for the release-point model (core/physics/pendulum.h) or the
 * swing robot (core/physics/robot.h), a run key, the results as numbers and plots,
 * a shoulder-torque sweep of the release model that runs one downswing per
 * frame (progress bar, cancellable, the interface never waits), and
 * export of the last time history to CSV in the user's folder.
 */
#include <config.h>

#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <stdatomic.h>
#include <unistd.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include <curses.h>

#include "core/base/error.h"
#include "core/base/numparse.h"
#include "core/physics/pendulum.h"
#include "core/physics/robot.h"
#include "core/physics/model_params.h"
#include "tui/app.h"
#include "tui/keys.h"

#define SIM_MAX_PTS 4096
#define SIM_SWEEP_N 29      /* shoulder torque 20..300 N m */
#define SIM_SWEEP_Q0 20.0
#define SIM_SWEEP_DQ 10.0
#define DEG (M_PI / 180.0)
#define MPH_PER_MPS 2.2369362920544

enum field_kind { F_NUM, F_CHOICE, F_TOGGLE };

struct field {
	const char *label;
	const char *unit;
	int kind;
	size_t off;          /* offset of the double (F_NUM) or int in the state */
	double lo, hi, step;
	const char *const *choices;
	int n_choices;
	/* A model parameter: its option in core/physics/model_params.h, whose
	 * row gives the unit and the range (the command line's); the form
	 * has only its short label and its step of its own. NULL: none. */
	const char *param;
	int open;            /* the bounds themselves are refused (from the row) */
};

/* A robot tuning (seconds of work) in a worker thread. The thread owns
 * the job until it is done; then whoever comes second (the screen reading
 * the pipe, or the thread finding the job abandoned) frees it. */
struct tune_job {
	swl_robot_params base;
	double speed;
	swl_robot_tune_opts o;
	swl_robot_tune_result res;
	int rc;
	int pipe_r, pipe_w;
	pthread_mutex_t mu;
	int done, abandoned;
	atomic_int evals;      /* simulations so far (the progress bar) */
	atomic_int cancel;     /* set by the screen: stop the search */
};

/* swl_robot_tune's progress callback, in the worker thread. */
static int tune_progress(int evals, int max_evals, void *user)
{
	(void)max_evals;
	struct tune_job *j = user;
	atomic_store(&j->evals, evals);
	return atomic_load(&j->cancel);
}

static void tune_job_free(struct tune_job *j)
{
	close(j->pipe_r);
	close(j->pipe_w);
	pthread_mutex_destroy(&j->mu);
	free(j);
}

static void *tune_thread(void *arg)
{
	struct tune_job *j = arg;
	int rc = swl_robot_tune(&j->base, j->speed, &j->o, &j->res);
	pthread_mutex_lock(&j->mu);
	j->rc = rc;
	j->done = 1;
	int abandoned = j->abandoned;
	pthread_mutex_unlock(&j->mu);
	if (abandoned) {
		tune_job_free(j);
		return NULL;
	}
	if (write(j->pipe_w, "t", 1) < 0) {
		/* The screen polls the flag as well: nothing more to do. */
	}
	return NULL;
}

/* Columns of a time history: t plus up to 8 channels. */
enum { P_T = 0, P_NCOL = 9 };

struct sim_state {
	int model;                 /* APP_SIM_RELEASE or APP_SIM_ROBOT */
	int inited;                /* values set (kept between visits) */
	int sel;
	/* text entry for a number field */
	int editing;
	char edit[32];
	/* release */
	swl_pend_config pc;
	swl_pend *pd;
	swl_pend_result pres;
	/* robot */
	swl_robot_params rp;
	double robot_speed;        /* m/s */
	double energy_cmd;         /* E* from a tuning for robot_speed, 0: from the speed */
	swl_robot_result rres;
	/* last run */
	int have;                  /* a result is shown */
	int failed;
	char error[400];
	double *col[P_NCOL];       /* time history, n points */
	int n;
	/* sweep */
	int sweeping, sweep_i, have_sweep;
	struct tune_job *tune;     /* a tuning in progress, NULL none */
	double tune_start;
	double sweep_q[SIM_SWEEP_N], sweep_v[SIM_SWEEP_N];
	char right[64];
};

static const char *const wrist_choices[] = {"natural", "delayed", "active", "delayed-active"};
static const char *const criterion_choices[] = {"club vertical", "max head speed"};

#define OFF(m) offsetof(struct sim_state, m)

/* The rows naming a parameter are completed from its table row by
 * resolve_fields (unit, range, and the offset within pc or rp). */
static struct field release_fields[] = {
	{"Shoulder torque", NULL, F_NUM, OFF(pc), 0, 0, 10, NULL, 0, "--shoulder-torque", 0},
	{"Cock angle (alpha)", NULL, F_NUM, OFF(pc), 0, 0, 5, NULL, 0, "--cock-angle", 0},
	{"Top angle (theta10)", NULL, F_NUM, OFF(pc), 0, 0, 5, NULL, 0, "--top-angle", 0},
	{"Swing plane", NULL, F_NUM, OFF(pc), 0, 0, 5, NULL, 0, "--plane", 0},
	{"Gravity", "", F_TOGGLE, OFF(pc.p.gravity), 0, 1, 1, NULL, 0, NULL, 0},
	{"Wrist action", "", F_CHOICE, OFF(pc.wrist), 0, 3, 1, wrist_choices, 4, NULL, 0},
	{"Hold limit (delayed)", NULL, F_NUM, OFF(pc), 0, 0, 5, NULL, 0, "--hold-limit", 0},
	{"Wrist torque (active)", NULL, F_NUM, OFF(pc), 0, 0, 5, NULL, 0, "--wrist-torque", 0},
	{"Impact criterion", "", F_CHOICE, OFF(pc.criterion), 0, 1, 1, criterion_choices, 2, NULL, 0},
	{"Arm mass m1", NULL, F_NUM, OFF(pc), 0, 0, 0.5, NULL, 0, "--m1", 0},
	{"Club mass m2", NULL, F_NUM, OFF(pc), 0, 0, 0.01, NULL, 0, "--m2", 0},
	{"Arm length l1", NULL, F_NUM, OFF(pc), 0, 0, 0.01, NULL, 0, "--l1", 0},
	{"Club length l2", NULL, F_NUM, OFF(pc), 0, 0, 0.01, NULL, 0, "--l2", 0},
};

static struct field robot_fields[] = {
	{"Target head speed", "m/s", F_NUM, OFF(robot_speed), 1, 80, 1, NULL, 0, NULL, 0},
	{"omega", NULL, F_NUM, OFF(rp), 0, 0, 0.1, NULL, 0, "--omega", 0},
	{"Ke", NULL, F_NUM, OFF(rp), 0, 0, 0.005, NULL, 0, "--ke", 0},
	{"Kh", NULL, F_NUM, OFF(rp), 0, 0, 0.05, NULL, 0, "--kh", 0},
	{"Initial wrist speed", NULL, F_NUM, OFF(rp), 0, 0, 0.01, NULL, 0, "--wrist-speed0", 0},
	{"Start arm angle", NULL, F_NUM, OFF(rp), 0, 0, 5, NULL, 0, "--theta1-0", 0},
	{"Start wrist angle", NULL, F_NUM, OFF(rp), 0, 0, 5, NULL, 0, "--theta2-0", 0},
	{"Finish arm angle", NULL, F_NUM, OFF(rp), 0, 0, 5, NULL, 0, "--finish1", 0},
	{"Finish wrist angle", NULL, F_NUM, OFF(rp), 0, 0, 5, NULL, 0, "--finish2", 0},
	{"Duration", NULL, F_NUM, OFF(rp), 0, 0, 0.5, NULL, 0, "--duration", 0},
	{"Link 1 length", NULL, F_NUM, OFF(rp), 0, 0, 0.05, NULL, 0, "--l1", 0},
	{"Link 2 length", NULL, F_NUM, OFF(rp), 0, 0, 0.05, NULL, 0, "--l2", 0},
};

#define N_REL (int)(sizeof release_fields / sizeof release_fields[0])
#define N_ROB (int)(sizeof robot_fields / sizeof robot_fields[0])

static void resolve_model_fields(struct field *f, int n, const swl_model_param *table, size_t nt)
{
	for (int i = 0; i < n; i++) {
		if (!f[i].param || f[i].unit)
			continue; /* not a parameter, or done before */
		const swl_model_param *p = swl_model_param_find(table, nt, f[i].param);
		if (!p) /* a form row naming no parameter: a bug caught by any test that opens the form */
			abort();
		f[i].unit = p->unit;
		f[i].lo = p->lo;
		f[i].hi = p->hi;
		f[i].open = p->open;
		f[i].off += p->off;
	}
}

static void resolve_fields(void)
{
	resolve_model_fields(release_fields, N_REL, swl_pend_param_table, swl_pend_param_count);
	resolve_model_fields(robot_fields, N_ROB, swl_robot_param_table, swl_robot_param_count);
}

/* Whether v is in the field's range (bounds excluded when open). */
static int in_range(const struct field *f, double v)
{
	return f->open ? v > f->lo && v < f->hi : v >= f->lo && v <= f->hi;
}

static const struct field *fields(const struct sim_state *s, int *n)
{
	*n = s->model == APP_SIM_ROBOT ? N_ROB : N_REL;
	return s->model == APP_SIM_ROBOT ? robot_fields : release_fields;
}

static double *num_at(struct sim_state *s, const struct field *f)
{
	return (double *)(void *)((char *)s + f->off); /* offsetof of a double */
}

static int *int_at(struct sim_state *s, const struct field *f)
{
	return (int *)(void *)((char *)s + f->off); /* offsetof of an int */
}

static void defaults(struct sim_state *s)
{
	swl_pend_config_default(&s->pc);
	swl_robot_params_default(&s->rp);
	s->robot_speed = swl_robot_speed_for_energy(&s->rp, s->rp.energy_target);
	s->energy_cmd = 0;
}

static int sim_enter(app *a, void *state, const void *arg)
{
	resolve_fields();
	struct sim_state *s = state;
	int model = arg ? *(const int *)arg : APP_SIM_RELEASE;
	if (!s->inited) {
		defaults(s);
		s->inited = 1;
	}
	for (int c = 0; c < P_NCOL; c++) {
		if (!s->col[c])
			s->col[c] = calloc(SIM_MAX_PTS, sizeof(double));
		if (!s->col[c]) {
			app_message(a, "out of memory");
			return -1;
		}
	}
	if (!s->pd) {
		s->pd = swl_pend_new(1, NULL);
		if (!s->pd) {
			app_message(a, "cannot create the pendulum solver");
			return -1;
		}
	}
	if (model != s->model) {
		s->have = s->have_sweep = 0;
		s->sel = 0;
	}
	s->model = model;
	s->editing = 0;
	s->sweeping = 0;
	return 0;
}

static void tune_abandon(app *a, struct sim_state *s)
{
	struct tune_job *j = s->tune;
	if (!j)
		return;
	s->tune = NULL;
	app_fd_remove(a, j->pipe_r);
	atomic_store(&j->cancel, 1); /* nobody waits for it: stop soon */
	pthread_mutex_lock(&j->mu);
	int done = j->done;
	j->abandoned = 1;
	pthread_mutex_unlock(&j->mu);
	if (done)
		tune_job_free(j); /* finished meanwhile: the thread left it to us */
}

static void sim_leave(app *a, void *state)
{
	struct sim_state *s = state;
	tune_abandon(a, s);
	swl_pend_free(s->pd);
	s->pd = NULL;
	for (int c = 0; c < P_NCOL; c++) {
		free(s->col[c]);
		s->col[c] = NULL;
	}
	s->have = s->have_sweep = s->sweeping = 0;
}

/* ---- running ------------------------------------------------------------ */

static int collect_release(const swl_pend_sample *p, void *user)
{
	struct sim_state *s = user;
	if (s->n >= SIM_MAX_PTS)
		return 0;
	int i = s->n++;
	s->col[0][i] = p->t;
	s->col[1][i] = p->th1 / DEG;
	s->col[2][i] = p->th2 / DEG;
	s->col[3][i] = p->head_speed;
	s->col[4][i] = p->q1;
	s->col[5][i] = p->q2;
	s->col[6][i] = p->ke_arm;
	s->col[7][i] = p->ke_club;
	s->col[8][i] = p->phase;
	return 0;
}

static void collect_robot(const swl_robot_sample *p, void *user)
{
	struct sim_state *s = user;
	if (s->n >= SIM_MAX_PTS)
		return;
	int i = s->n++;
	s->col[0][i] = p->t;
	s->col[1][i] = p->th1 / DEG;
	s->col[2][i] = p->th2 / DEG;
	s->col[3][i] = hypot(p->vx, p->vy);
	s->col[4][i] = p->tau1;
	s->col[5][i] = p->tau2;
	s->col[6][i] = p->energy;
	s->col[7][i] = p->dtheta;
	s->col[8][i] = p->phase;
}

static void run(app *a, struct sim_state *s)
{
	s->n = 0;
	s->have = 1;
	s->failed = 0;
	s->error[0] = '\0';
	if (s->model == APP_SIM_RELEASE) {
		char msg[200];
		if (swl_pend_config_check(&s->pc, msg, sizeof msg) != 0) {
			s->failed = 1;
			snprintf(s->error, sizeof s->error, "%s", msg);
			return;
		}
		int rc = swl_pend_run(s->pd, &s->pc, &s->pres, collect_release, 0.002, s);
		if (rc != 0) {
			s->failed = 1;
			snprintf(s->error, sizeof s->error, "%s", *swl_pend_error(s->pd) ?
				 swl_pend_error(s->pd) : swl_strerror(rc));
		}
	} else {
		/* A tuning may command another E* than eq 5.11 gives. */
		s->rp.energy_target = s->energy_cmd > 0 ? s->energy_cmd :
			swl_robot_energy_for_speed(&s->rp, s->robot_speed);
		s->rp.sample_dt = 0.005;
		int rc = swl_robot_run(&s->rp, collect_robot, s, &s->rres);
		if (rc != 0) {
			s->failed = 1;
			snprintf(s->error, sizeof s->error, "%s", s->rres.error[0] ? s->rres.error :
				 swl_strerror(rc));
		}
	}
	app_dirty(a);
}

/* One downswing of the sweep per frame: the loop keeps drawing and
 * reading keys (and ports) between them. */
static void sim_tick(app *a, void *state, double now)
{
	(void)now;
	struct sim_state *s = state;
	if (s->tune) {
		app_dirty(a);
		return;
	}
	if (!s->sweeping)
		return;
	swl_pend_config c = s->pc;
	c.q1 = SIM_SWEEP_Q0 + s->sweep_i * SIM_SWEEP_DQ;
	swl_pend_result r;
	s->sweep_q[s->sweep_i] = c.q1;
	s->sweep_v[s->sweep_i] = swl_pend_run(s->pd, &c, &r, NULL, 0, NULL) == 0 ? r.impact.head_speed : NAN;
	s->sweep_i++;
	if (s->sweep_i >= SIM_SWEEP_N) {
		s->sweeping = 0;
		s->have_sweep = 1;
		app_want_ticks(a, 0);
		app_message(a, "sweep done: %d downswings", SIM_SWEEP_N);
	}
	app_dirty(a);
}

static void tune_done(app *a, void *user, short revents)
{
	(void)revents;
	struct sim_state *s = user;
	struct tune_job *j = s->tune;
	if (!j)
		return;
	char c;
	if (read(j->pipe_r, &c, 1) != 1)
		return;
	s->tune = NULL;
	app_fd_remove(a, j->pipe_r);
	app_want_ticks(a, 0);
	if (j->rc != 0) {
		app_message(a, "tuning failed: %s", swl_strerror(j->rc));
	} else if (j->res.stopped) {
		app_message(a, "tuning cancelled after %d of %d simulations (%.1f s); the form keeps its values",
			    j->res.evals, j->o.max_evals, app_now() - s->tune_start);
	} else {
		s->rp.omega = j->res.omega;
		s->rp.ke = j->res.ke;
		s->rp.kh = j->res.kh;
		s->rp.wrist_speed0 = j->res.wrist_speed0;
		s->rp.theta1_0_deg = j->res.theta1_0_deg;
		s->rp.theta2_0_deg = j->res.theta2_0_deg;
		s->energy_cmd = j->res.energy_cmd;
		run(a, s);
		app_message(a, "tuned in %d simulations (%.1f s): %s; impact at theta1 %.2f, theta2 %.2f deg",
			    j->res.evals, app_now() - s->tune_start, j->res.ok ? "tolerances met" : "tolerances NOT met",
			    j->res.th1_impact_deg, j->res.th2_impact_deg);
	}
	tune_job_free(j);
	app_dirty(a);
}

static void tune_start(app *a, struct sim_state *s)
{
	struct tune_job *j = calloc(1, sizeof *j);
	int fds[2];
	if (!j || pipe(fds) != 0) {
		free(j);
		app_message(a, "cannot start the tuning: %s", strerror(errno));
		return;
	}
	j->pipe_r = fds[0];
	j->pipe_w = fds[1];
	fcntl(j->pipe_r, F_SETFL, fcntl(j->pipe_r, F_GETFL) | O_NONBLOCK);
	pthread_mutex_init(&j->mu, NULL);
	j->base = s->rp;
	j->speed = s->robot_speed;
	swl_robot_tune_opts_default(&j->o);
	atomic_init(&j->evals, 0);
	atomic_init(&j->cancel, 0);
	j->o.progress = tune_progress;
	j->o.progress_user = j;
	pthread_t th;
	pthread_attr_t at;
	pthread_attr_init(&at);
	pthread_attr_setdetachstate(&at, PTHREAD_CREATE_DETACHED);
	if (app_fd_add(a, j->pipe_r, POLLIN, tune_done, s) != 0 || pthread_create(&th, &at, tune_thread, j) != 0) {
		app_fd_remove(a, j->pipe_r);
		tune_job_free(j);
		pthread_attr_destroy(&at);
		app_message(a, "cannot start the tuning");
		return;
	}
	pthread_attr_destroy(&at);
	s->tune = j;
	s->tune_start = app_now();
	app_want_ticks(a, 1); /* the elapsed time moves on screen */
}

static int out_dir(const app *a, char *buf, size_t len)
{
	const char *d = a->opt.out_dir;
	if (!d || !*d)
		return -1;
	snprintf(buf, len, "%s", d);
	/* mkdir -p */
	for (char *p = buf + 1; *p; p++) {
		if (*p != '/')
			continue;
		*p = '\0';
		mkdir(buf, 0755);
		*p = '/';
	}
	if (mkdir(buf, 0755) != 0 && errno != EEXIST)
		return -1;
	return 0;
}

static void export_csv(app *a, struct sim_state *s)
{
	if (!s->have || s->failed || s->n == 0) {
		app_message(a, "nothing to export: run a simulation first (r)");
		return;
	}
	char dir[3000], path[3200], stamp[32];
	if (out_dir(a, dir, sizeof dir) != 0) {
		app_message(a, "no folder to export to");
		return;
	}
	time_t now = time(NULL);
	struct tm tm;
	localtime_r(&now, &tm);
	strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tm);
	snprintf(path, sizeof path, "%s/%s-%s.csv", dir, s->model == APP_SIM_ROBOT ? "robot" : "release", stamp);
	FILE *fp = fopen(path, "w");
	if (!fp) {
		app_message(a, "%s: %s", path, strerror(errno));
		return;
	}
	if (s->model == APP_SIM_ROBOT)
		fprintf(fp, "t_s,th1_deg,th2_deg,head_speed_mps,tau1_nm,tau2_nm,energy,dtheta_rad_s,phase\n");
	else
		fprintf(fp, "t_s,th1_deg,th2_deg,head_speed_mps,q1_nm,q2_nm,ke_arm_j,ke_club_j,phase\n");
	/* LC_NUMERIC stays "C": the decimal point is '.'. */
	for (int i = 0; i < s->n; i++) {
		for (int c = 0; c < P_NCOL; c++)
			fprintf(fp, c == P_NCOL - 1 ? "%.0f\n" : "%.9g,", s->col[c][i]);
	}
	if (fclose(fp) != 0) {
		app_message(a, "%s: %s", path, strerror(errno));
		return;
	}
	app_message(a, "wrote %d rows to %s", s->n, path);
}

/* ---- drawing ------------------------------------------------------------ */

static double speed_val(const app *a, double mps)
{
	return a->set.speed_unit == APP_MPH ? mps * MPH_PER_MPS : mps;
}

static const char *speed_unit(const app *a)
{
	return a->set.speed_unit == APP_MPH ? "mph" : "m/s";
}

static double ang(const app *a, double deg)
{
	return a->set.angle_unit == APP_DEG ? deg : deg * DEG;
}

static const char *ang_unit(const app *a)
{
	return a->set.angle_unit == APP_DEG ? "deg" : "rad";
}

static void draw_form(struct sim_state *s, plot_grid *g, int x, int y, int w)
{
	int n;
	const struct field *f = fields(s, &n);
	plot_text(g, x, y, w, s->model == APP_SIM_ROBOT ? "Swing robot (chapter 5)" :
		  "Release point: double pendulum (chapter 3)", THEME_HEADING);
	for (int i = 0; i < n; i++) {
		int yy = y + 1 + i;
		int role = i == s->sel ? THEME_SELECT : THEME_NORMAL;
		if (i == s->sel)
			for (int k = 0; k < w; k++)
				plot_text(g, x + k, yy, 1, " ", role);
		plot_text(g, x + 1, yy, 22, f[i].label, role);
		char v[64];
		if (i == s->sel && s->editing)
			snprintf(v, sizeof v, "%s_", s->edit);
		else if (f[i].kind == F_NUM)
			snprintf(v, sizeof v, "%.6g %s", *num_at(s, &f[i]), f[i].unit);
		else if (f[i].kind == F_TOGGLE)
			snprintf(v, sizeof v, "%s", *int_at(s, &f[i]) ? "on" : "off");
		else
			snprintf(v, sizeof v, "%s", f[i].choices[*int_at(s, &f[i])]);
		plot_text(g, x + 24, yy, w - 25, v, i == s->sel && s->editing ? THEME_WARN : role);
	}
}

static int line(plot_grid *g, int x, int y, int w, int role, const char *label, int decimals, double v,
		const char *unit)
{
	char buf[64];
	if (isfinite(v))
		snprintf(buf, sizeof buf, "%.*f", decimals, v);
	else
		snprintf(buf, sizeof buf, "--");
	app_printf(g, x, y, w, role, "%-22s %10s %s", label, buf, unit);
	return y + 1;
}

static void draw_results(app *a, struct sim_state *s, plot_grid *g, int x, int y, int w)
{
	if (s->sweeping) {
		plot_text(g, x, y, w, "Sweeping the shoulder torque...", THEME_HEADING);
		int bw = w - 8, done = s->sweep_i * bw / SIM_SWEEP_N;
		for (int k = 0; k < bw; k++)
			plot_text(g, x + k, y + 1, 1, k < done ? "#" : ".", k < done ? THEME_GOOD : THEME_DIM);
		app_printf(g, x + bw + 1, y + 1, 0, THEME_NORMAL, "%3d%%", s->sweep_i * 100 / SIM_SWEEP_N);
		app_printf(g, x, y + 2, w, THEME_DIM, "%d of %d downswings   x cancels", s->sweep_i, SIM_SWEEP_N);
		return;
	}
	if (s->tune) {
		double el = app_now() - s->tune_start;
		app_printf(g, x, y, w, THEME_HEADING, "Tuning for %.3g m/s...", s->robot_speed);
		/* Simulations run of the budget (the search may end earlier,
		 * when the tolerances are met). */
		int ev = atomic_load(&s->tune->evals), max = s->tune->o.max_evals;
		if (ev > max)
			ev = max;
		int bw = w - 8, done = ev * bw / max;
		for (int k = 0; k < bw; k++)
			plot_text(g, x + k, y + 1, 1, k < done ? "#" : ".", k < done ? THEME_GOOD : THEME_DIM);
		app_printf(g, x + bw + 1, y + 1, 0, THEME_NORMAL, "%3d%%", ev * 100 / max);
		app_printf(g, x, y + 2, w, THEME_DIM, "%d of %d simulations, %.1f s   %s", ev, max, el,
			   atomic_load(&s->tune->cancel) ? "cancelling..." : "x cancels");
		return;
	}
	if (!s->have) {
		plot_text(g, x, y, w, "r runs the model with these values.", THEME_DIM);
		return;
	}
	if (s->failed) {
		plot_text(g, x, y, w, "The run failed:", THEME_BAD);
		plot_text(g, x, y + 1, w, s->error, THEME_BAD);
		return;
	}
	plot_text(g, x, y++, w, "Result", THEME_HEADING);
	if (s->model == APP_SIM_RELEASE) {
		const swl_pend_result *r = &s->pres;
		static const char *const cause[] = {"none", "natural", "hold limit", "release angle", "at the top"};
		app_printf(g, x, y++, w, THEME_NORMAL, "%-22s %10s", "Release",
			   cause[r->release_cause >= 0 && r->release_cause <= 4 ? r->release_cause : 0]);
		y = line(g, x, y, w, THEME_NORMAL, "Release time", 4, r->release_t, "s");
		y = line(g, x, y, w, THEME_NORMAL, "Release arm angle", 2, ang(a, r->release_th1 / DEG), ang_unit(a));
		y = line(g, x, y, w, THEME_NORMAL, "Impact time", 4, r->impact.t, "s");
		y = line(g, x, y, w, THEME_NORMAL, "Impact arm angle", 2, ang(a, r->impact.th1 / DEG), ang_unit(a));
		y = line(g, x, y, w, THEME_GOOD, "Head speed", 2, speed_val(a, r->impact.head_speed), speed_unit(a));
		y = line(g, x, y, w, THEME_NORMAL, "Head speed along x", 2, speed_val(a, r->impact.head_vx), speed_unit(a));
		y = line(g, x, y, w, THEME_NORMAL, "Most negative hold", 1, r->hold_min, "N m");
	} else {
		const swl_robot_result *r = &s->rres;
		y = line(g, x, y, w, THEME_NORMAL, "Energy target E*", 3, r->energy_target, "rad^2/s^2");
		y = line(g, x, y, w, THEME_NORMAL, "Energy at impact", 3, r->energy_at_impact, "rad^2/s^2");
		y = line(g, x, y, w, THEME_NORMAL, "Impact time", 4, r->impact_time, "s");
		y = line(g, x, y, w, THEME_NORMAL, "Top to impact", 4, r->top_to_impact, "s");
		y = line(g, x, y, w, THEME_GOOD, "Head speed", 2, speed_val(a, r->head_speed), speed_unit(a));
		y = line(g, x, y, w, THEME_NORMAL, "theta1 at impact", 2, ang(a, r->th1_impact / DEG), ang_unit(a));
		y = line(g, x, y, w, THEME_NORMAL, "theta2 at impact", 2, ang(a, r->th2_impact / DEG), ang_unit(a));
		y = line(g, x, y, w, r->saturated ? THEME_WARN : THEME_NORMAL, "Peak shoulder torque", 1,
			 r->peak_tau1, r->saturated ? "N m (saturated)" : "N m");
		y = line(g, x, y, w, THEME_NORMAL, "Peak wrist torque", 1, r->peak_tau2, "N m");
	}
	(void)y;
}

/* A panel: label, range, traces of columns c1 (and c2 if >= 0) vs time. */
static void panel(plot_grid *g, plot_rect pr, const char *label, const double *t, const double *y1,
		  const double *y2, int n, double scale)
{
	if (pr.h < 2 || n < 1)
		return;
	double lo = INFINITY, hi = -INFINITY;
	for (int i = 0; i < n; i++) {
		double v[2] = {y1[i] * scale, y2 ? y2[i] * scale : NAN};
		for (int k = 0; k < 2; k++)
			if (isfinite(v[k])) {
				lo = fmin(lo, v[k]);
				hi = fmax(hi, v[k]);
			}
	}
	plot_nice_range(lo, hi, &lo, &hi);
	plot_text(g, pr.x, pr.y, pr.w, label, THEME_HEADING);
	plot_axes ax = {{pr.x + 7, pr.y + 1, pr.w - 7, pr.h - 1}, t[0], t[n - 1] > t[0] ? t[n - 1] : t[0] + 1,
			lo, hi};
	app_printf(g, pr.x, ax.r.y, 6, THEME_DIM, "%6.4g", hi);
	app_printf(g, pr.x, ax.r.y + ax.r.h - 1, 6, THEME_DIM, "%6.4g", lo);
	plot_hline(g, &ax, 0, THEME_DIM);
	/* Scale on the axes: trace in data units with ranges divided back. */
	plot_axes raw = ax;
	raw.ymin = lo / scale;
	raw.ymax = hi / scale;
	plot_trace(g, &raw, t, y1, (size_t)n, THEME_TRACE1);
	if (y2)
		plot_trace(g, &raw, t, y2, (size_t)n, THEME_TRACE2);
}

static void draw_plots(app *a, struct sim_state *s, plot_grid *g, plot_rect area)
{
	if (s->have_sweep && !s->sweeping && (!s->have || s->failed)) {
		char lab[96];
		snprintf(lab, sizeof lab, "head speed (%s) vs shoulder torque %.0f..%.0f N m", speed_unit(a),
			 s->sweep_q[0], s->sweep_q[SIM_SWEEP_N - 1]);
		panel(g, area, lab, s->sweep_q, s->sweep_v, NULL, SIM_SWEEP_N, speed_val(a, 1.0));
		return;
	}
	if (!s->have || s->failed || s->n < 2)
		return;
	plot_rect pr[5];
	int np = plot_layout_rows(area, s->have_sweep ? 5 : 4, 0, pr);
	char lab[96];
	double as = a->set.angle_unit == APP_DEG ? 1.0 : DEG;
	snprintf(lab, sizeof lab, "angles (%s): arm theta1, club theta2", ang_unit(a));
	if (np > 0)
		panel(g, pr[0], lab, s->col[0], s->col[1], s->col[2], s->n, as);
	snprintf(lab, sizeof lab, "head speed (%s)", speed_unit(a));
	if (np > 1)
		panel(g, pr[1], lab, s->col[0], s->col[3], NULL, s->n, speed_val(a, 1.0));
	if (np > 2)
		panel(g, pr[2], s->model == APP_SIM_ROBOT ? "torques (N m): shoulder tau1, wrist tau2" :
		      "torques (N m): shoulder Q1, wrist Q2", s->col[0], s->col[4], s->col[5], s->n, 1.0);
	if (np > 3)
		panel(g, pr[3], s->model == APP_SIM_ROBOT ? "pseudo-energy E (rad^2/s^2)" :
		      "kinetic energy (J): arm, club", s->col[0], s->col[6],
		      s->model == APP_SIM_ROBOT ? NULL : s->col[7], s->n, 1.0);
	if (np > 4) {
		snprintf(lab, sizeof lab, "sweep: head speed (%s) vs shoulder torque", speed_unit(a));
		panel(g, pr[4], lab, s->sweep_q, s->sweep_v, NULL, SIM_SWEEP_N, speed_val(a, 1.0));
	}
}

static void sim_draw(app *a, void *state, plot_grid *g)
{
	struct sim_state *s = state;
	int W = g->w, H = g->h;
	int fw = 46;
	int n;
	fields(s, &n);
	draw_form(s, g, 1, 2, fw);
	draw_results(a, s, g, 2, 2 + n + 2, fw - 2);
	plot_rect area = {fw + 2, 2, W - fw - 3, H - 4};
	draw_plots(a, s, g, area);
	app_fill_row(g, H - 1, THEME_STATUS);
	static const char *const editing[] = {"Enter", "set", "Esc", "cancel", NULL};
	static const char *const form[] = {"Left/Right", "change", "0-9", "type", "e", "CSV", "d", "defaults",
					   "q", "back", NULL};
	if (s->editing) {
		app_hints(g, 1, H - 1, editing);
		return;
	}
	int x = app_hint(g, 1, H - 1, "r", "run");
	/* The model's own long job: the release sweep or the robot's tuning. */
	if (s->model == APP_SIM_RELEASE)
		x = app_hint(g, x, H - 1, "w", "sweep");
	else
		x = app_hint(g, x, H - 1, "t", "tune");
	app_hints(g, x, H - 1, form);
}

/* ---- keys ------------------------------------------------------------- */

static void change(struct sim_state *s, const struct field *f, int dir)
{
	if (f->off == OFF(robot_speed) || f->off == OFF(rp.l1) || f->off == OFF(rp.l2))
		s->energy_cmd = 0; /* a tuned E* belongs to the old speed */
	if (f->kind == F_NUM) {
		double *v = num_at(s, f);
		double nv = *v + dir * f->step;
		/* Stay on the step grid, so 0.1 + 0.2 shows as 0.3. */
		nv = round(nv / f->step) * f->step;
		if (fabs(nv) < 1e-12)
			nv = 0;
		if (in_range(f, nv))
			*v = nv;
		else if (!f->open)
			*v = nv < f->lo ? f->lo : f->hi;
		/* else: at an open bound the value stays where it was */
	} else if (f->kind == F_TOGGLE) {
		*int_at(s, f) = !*int_at(s, f);
	} else {
		int *v = int_at(s, f);
		*v = (*v + dir + f->n_choices) % f->n_choices;
	}
}

static int edit_key(app *a, struct sim_state *s, const struct field *f, int ch)
{
	size_t len = strlen(s->edit);
	if (ch == '\n' || ch == '\r' || ch == KEY_ENTER) {
		double v;
		s->editing = 0;
		if (swl_parse_double_str(s->edit, &v) != 0 || !isfinite(v)) {
			app_message(a, "%s: '%s' is not a number", f->label, s->edit);
		} else if (!in_range(f, v)) {
			app_message(a, "%s: %g is outside %g..%g%s %s", f->label, v, f->lo, f->hi,
				    f->open ? " (bounds excluded)" : "", f->unit);
		} else {
			*num_at(s, f) = v;
			if (f->off == OFF(robot_speed) || f->off == OFF(rp.l1) || f->off == OFF(rp.l2))
				s->energy_cmd = 0;
		}
	} else if (ch == 27) {
		s->editing = 0;
	} else if (ch == KEY_BACKSPACE || ch == 127 || ch == 8) {
		if (len > 0)
			s->edit[len - 1] = '\0';
	} else if (((ch >= '0' && ch <= '9') || ch == '.' || ch == '-' || ch == 'e' || ch == '+') &&
		   len + 1 < sizeof s->edit) {
		s->edit[len] = (char)ch;
		s->edit[len + 1] = '\0';
	}
	app_dirty(a);
	return 1;
}

static int sim_key(app *a, void *state, int action, int ch)
{
	struct sim_state *s = state;
	int n;
	const struct field *f = fields(s, &n);
	if (s->editing)
		return edit_key(a, s, &f[s->sel], ch);
	if (s->tune) {
		if (action == KEYS_CANCEL || action == KEYS_QUIT) {
			/* The search stops within a few simulations; tune_done
			 * reports it. */
			atomic_store(&s->tune->cancel, 1);
			app_dirty(a);
		}
		return 1; /* the form waits for the tuning */
	}
	if (s->sweeping) {
		if (action == KEYS_CANCEL || action == KEYS_QUIT) {
			s->sweeping = 0;
			app_want_ticks(a, 0);
			app_message(a, "sweep cancelled after %d of %d downswings", s->sweep_i, SIM_SWEEP_N);
			return 1;
		}
	}
	if (f[s->sel].kind == F_NUM && ((ch >= '0' && ch <= '9') || ch == '-' || ch == '.')) {
		s->editing = 1;
		s->edit[0] = (char)ch;
		s->edit[1] = '\0';
		app_dirty(a);
		return 1;
	}
	switch (action) {
	case KEYS_UP: s->sel = (s->sel + n - 1) % n; break;
	case KEYS_DOWN: s->sel = (s->sel + 1) % n; break;
	case KEYS_FIRST: s->sel = 0; break;
	case KEYS_LAST: s->sel = n - 1; break;
	case KEYS_VALUE_UP: change(s, &f[s->sel], 1); break;
	case KEYS_VALUE_DOWN: change(s, &f[s->sel], -1); break;
	case KEYS_OPEN:
		if (f[s->sel].kind == F_NUM) {
			s->editing = 1;
			snprintf(s->edit, sizeof s->edit, "%.6g", *num_at(s, &f[s->sel]));
		} else {
			change(s, &f[s->sel], 1);
		}
		break;
	case KEYS_RUN:
		if (!s->sweeping)
			run(a, s);
		break;
	case KEYS_SWEEP:
		if (s->model != APP_SIM_RELEASE || s->sweeping)
			return 0;
		s->sweeping = 1;
		s->sweep_i = 0;
		s->have_sweep = 0;
		app_want_ticks(a, 1);
		break;
	case KEYS_TUNE:
		if (s->model != APP_SIM_ROBOT)
			return 0;
		tune_start(a, s);
		break;
	case KEYS_EXPORT: export_csv(a, s); break;
	case KEYS_DEFAULTS:
		defaults(s);
		app_message(a, "defaults restored");
		break;
	default: return 0;
	}
	app_dirty(a);
	return 1;
}

static const char *sim_title_right(app *a, void *state)
{
	(void)a;
	struct sim_state *s = state;
	snprintf(s->right, sizeof s->right, "%s", s->model == APP_SIM_ROBOT ? "robot" : "release");
	return s->right;
}

const app_screen screen_simulate = {
	.title = "Simulate",
	.keys = KEYS_CTX_SIMULATE | KEYS_CTX_LIST,
	.state_size = sizeof(struct sim_state),
	.enter = sim_enter,
	.leave = sim_leave,
	.draw = sim_draw,
	.key = sim_key,
	.tick = sim_tick,
	.title_right = sim_title_right,
};
