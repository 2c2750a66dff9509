/* SPDX-License-Identifier: MIT */
/*
 * swinglab core: the one worker pool of the program (the analysis'
 * per-node fusion, fuse's joints and row formatting). swl_workpool_run()
 * calls job(ctx, i) for every i in [0, n) on up to `threads` threads
 * (threads <= 0: one per online core; the caller's thread works too) and
 * returns when all are done. Jobs are
 * taken in order from a shared counter, so a slow job never holds a
 * thread idle behind it; results go wherever job puts them (per-index
 * slots of the caller's, no locking needed).
 *
 * A thread that cannot be started leaves its share to the others (at
 * worst the caller runs every job). Blocks for the time of the jobs.
 * Ownership: nothing allocated; ctx stays the caller's.
 */
#ifndef SWL_WORKPOOL_H
#define SWL_WORKPOOL_H

#define SWL_WORKPOOL_MAX_THREADS 16

void swl_workpool_run(int threads, int n, void (*job)(void *ctx, int i), void *ctx);

#endif
