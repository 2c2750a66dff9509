/* SPDX-License-Identifier: MIT */
/* swinglab core: the worker pool (see workpool.h). */
#include <config.h>

#include <pthread.h>
#include <unistd.h>

#include "core/base/workpool.h"

typedef struct workpool {
	void (*job)(void *ctx, int i);
	void *ctx;
	int n, next;            /* next job to hand out, under lock */
	pthread_mutex_t lock;
} workpool;

static void *workpool_worker(void *arg)
{
	workpool *w = arg;
	for (;;) {
		pthread_mutex_lock(&w->lock);
		int i = w->next < w->n ? w->next++ : -1;
		pthread_mutex_unlock(&w->lock);
		if (i < 0)
			return NULL;
		w->job(w->ctx, i);
	}
}

void swl_workpool_run(int threads, int n, void (*job)(void *ctx, int i), void *ctx)
{
	if (threads <= 0) {
		long cores = sysconf(_SC_NPROCESSORS_ONLN);
		threads = cores > 0 ? (int)cores : 1;
	}
	workpool w = {.job = job, .ctx = ctx, .n = n, .next = 0};
	pthread_mutex_init(&w.lock, NULL);
	if (threads > n)
		threads = n;
	if (threads > SWL_WORKPOOL_MAX_THREADS)
		threads = SWL_WORKPOOL_MAX_THREADS;
	pthread_t th[SWL_WORKPOOL_MAX_THREADS];
	int started = 0;
	for (int k = 1; k < threads; k++)
		if (pthread_create(&th[started], NULL, workpool_worker, &w) == 0)
			started++;
	workpool_worker(&w);
	for (int k = 0; k < started; k++)
		pthread_join(th[k], NULL);
	pthread_mutex_destroy(&w.lock);
}
