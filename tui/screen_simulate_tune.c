/* SPDX-License-Identifier: MIT */
/*
 * swinglab tui: the robot's tuning on the simulate screen
 * (screen_simulate.h). swl_robot_tune runs for seconds, so it runs in a
 * detached worker thread; the thread reports its end by a byte on a pipe
 * that the app loop polls, the progress bar reads an atomic counter, and
 * a cancel flag stops the search. The interface never waits for it.
 */
#include <config.h>

#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/base/error.h"
#include "tui/screen_simulate.h"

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

void screen_simulate_tune_abandon(app *a, struct sim_state *s)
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
		screen_simulate_run(a, s);
		app_message(a, "tuned in %d simulations (%.1f s): %s; impact at theta1 %.2f, theta2 %.2f deg",
			    j->res.evals, app_now() - s->tune_start, j->res.ok ? "tolerances met" : "tolerances NOT met",
			    j->res.th1_impact_deg, j->res.th2_impact_deg);
	}
	tune_job_free(j);
	app_dirty(a);
}

void screen_simulate_tune_start(app *a, struct sim_state *s)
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

