/* swinglab core: CVODE front (see ode.h). The only file including SUNDIALS. */
#include <config.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "core/error.h"
#include "core/ode.h"

struct swl_ode {
	SUNContext ctx;
	void *cv;
	N_Vector y;
	SUNMatrix A;
	SUNLinearSolver LS;
	SUNNonlinearSolver NLS;
	int n, n_roots;
	swl_ode_rhs_fn rhs;
	swl_ode_root_fn root;
	void *user;
	int *rootsfound;
	char err[256];
};

void swl_ode_opts_default(swl_ode_opts *o)
{
	memset(o, 0, sizeof *o);
	o->rtol = 1e-9;
	o->atol = 1e-11;
}

static int rhs_thunk(realtype t, N_Vector y, N_Vector ydot, void *data)
{
	swl_ode *ode = data;
	return ode->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), ode->user);
}

static int root_thunk(realtype t, N_Vector y, realtype *g, void *data)
{
	swl_ode *ode = data;
	return ode->root(t, N_VGetArrayPointer(y), g, ode->user);
}

/* CVODE's messages go into the solver's error buffer, never to stderr. */
static void err_handler(int code, const char *module, const char *function, char *msg, void *data)
{
	swl_ode *ode = data;
	(void)module;
	if (code >= 0)
		return; /* warnings */
	char *flag = CVodeGetReturnFlagName(code); /* malloc'd by SUNDIALS */
	snprintf(ode->err, sizeof ode->err, "%s in %s: %s", flag ? flag : "CV_?", function, msg);
	free(flag);
}

static int fail(swl_ode *ode, int flag, const char *what)
{
	if (!ode->err[0]) {
		char *name = CVodeGetReturnFlagName(flag); /* malloc'd by SUNDIALS */
		snprintf(ode->err, sizeof ode->err, "%s: %s", what, name ? name : "CV_?");
		free(name);
	}
	return SWL_ERR_SOLVER;
}

swl_ode *swl_ode_new(int n, int n_roots, swl_ode_rhs_fn rhs, swl_ode_root_fn root,
		     void *user, const swl_ode_opts *opts, double t0, const double *y0)
{
	swl_ode_opts def;
	if (n <= 0 || !rhs || !y0 || n_roots < 0 || (n_roots > 0 && !root))
		return NULL;
	if (!opts) {
		swl_ode_opts_default(&def);
		opts = &def;
	}
	swl_ode *ode = calloc(1, sizeof *ode);
	if (!ode)
		return NULL;
	ode->n = n;
	ode->n_roots = n_roots;
	ode->rhs = rhs;
	ode->root = root;
	ode->user = user;
	if (SUNContext_Create(NULL, &ode->ctx) != 0)
		goto fail;
	ode->y = N_VNew_Serial(n, ode->ctx);
	if (!ode->y)
		goto fail;
	memcpy(N_VGetArrayPointer(ode->y), y0, sizeof(double) * (size_t)n);
	ode->cv = CVodeCreate(opts->adams ? CV_ADAMS : CV_BDF, ode->ctx);
	if (!ode->cv)
		goto fail;
	CVodeSetErrHandlerFn(ode->cv, err_handler, ode);
	if (CVodeInit(ode->cv, rhs_thunk, t0, ode->y) != CV_SUCCESS)
		goto fail;
	CVodeSetUserData(ode->cv, ode);
	if (CVodeSStolerances(ode->cv, opts->rtol > 0 ? opts->rtol : 1e-9,
			      opts->atol > 0 ? opts->atol : 1e-11) != CV_SUCCESS)
		goto fail;
	if (opts->fixed_point) {
		ode->NLS = SUNNonlinSol_FixedPoint(ode->y, 0, ode->ctx);
		if (!ode->NLS || CVodeSetNonlinearSolver(ode->cv, ode->NLS) != CV_SUCCESS)
			goto fail;
	} else {
		ode->A = SUNDenseMatrix(n, n, ode->ctx);
		ode->LS = ode->A ? SUNLinSol_Dense(ode->y, ode->A, ode->ctx) : NULL;
		if (!ode->LS || CVodeSetLinearSolver(ode->cv, ode->LS, ode->A) != CV_SUCCESS)
			goto fail;
	}
	CVodeSetMaxNumSteps(ode->cv, opts->max_steps > 0 ? opts->max_steps : 100000);
	if (opts->max_step > 0)
		CVodeSetMaxStep(ode->cv, opts->max_step);
	if (n_roots > 0) {
		ode->rootsfound = calloc((size_t)n_roots, sizeof(int));
		if (!ode->rootsfound || CVodeRootInit(ode->cv, n_roots, root_thunk) != CV_SUCCESS)
			goto fail;
	}
	return ode;
fail:
	swl_ode_free(ode);
	return NULL;
}

int swl_ode_reinit(swl_ode *ode, double t0, const double *y0)
{
	memcpy(N_VGetArrayPointer(ode->y), y0, sizeof(double) * (size_t)ode->n);
	ode->err[0] = '\0';
	int flag = CVodeReInit(ode->cv, t0, ode->y);
	return flag == CV_SUCCESS ? 0 : fail(ode, flag, "CVodeReInit");
}

int swl_ode_set_root_direction(swl_ode *ode, const int *dir)
{
	if (ode->n_roots == 0)
		return 0;
	int flag = CVodeSetRootDirection(ode->cv, (int *)dir);
	return flag == CV_SUCCESS ? 0 : fail(ode, flag, "CVodeSetRootDirection");
}

int swl_ode_set_stop_time(swl_ode *ode, double tstop)
{
	int flag = CVodeSetStopTime(ode->cv, tstop);
	return flag == CV_SUCCESS ? 0 : fail(ode, flag, "CVodeSetStopTime");
}

int swl_ode_advance(swl_ode *ode, double tout, int one_step, double *t, double *y, int *roots)
{
	realtype tret = 0;
	int flag = CVode(ode->cv, tout, ode->y, &tret, one_step ? CV_ONE_STEP : CV_NORMAL);
	*t = tret;
	memcpy(y, N_VGetArrayPointer(ode->y), sizeof(double) * (size_t)ode->n);
	if (flag == CV_ROOT_RETURN) {
		if (roots) {
			CVodeGetRootInfo(ode->cv, ode->rootsfound);
			memcpy(roots, ode->rootsfound, sizeof(int) * (size_t)ode->n_roots);
		}
		return 1;
	}
	if (flag == CV_TSTOP_RETURN)
		return 2;
	if (flag < 0)
		return fail(ode, flag, "CVode");
	return 0;
}

int swl_ode_dense(swl_ode *ode, double t, double *y)
{
	N_Vector v = N_VNew_Serial(ode->n, ode->ctx);
	if (!v)
		return SWL_ERR_MEM;
	int flag = CVodeGetDky(ode->cv, t, 0, v);
	if (flag == CV_SUCCESS)
		memcpy(y, N_VGetArrayPointer(v), sizeof(double) * (size_t)ode->n);
	N_VDestroy(v);
	return flag == CV_SUCCESS ? 0 : fail(ode, flag, "CVodeGetDky");
}

const char *swl_ode_error(const swl_ode *ode)
{
	return ode->err;
}

long swl_ode_num_steps(const swl_ode *ode)
{
	long n = 0;
	CVodeGetNumSteps(ode->cv, &n);
	return n;
}

long swl_ode_num_rhs(const swl_ode *ode)
{
	long n = 0;
	CVodeGetNumRhsEvals(ode->cv, &n);
	return n;
}

void swl_ode_free(swl_ode *ode)
{
	if (!ode)
		return;
	if (ode->cv)
		CVodeFree(&ode->cv);
	if (ode->LS)
		SUNLinSolFree(ode->LS);
	if (ode->A)
		SUNMatDestroy(ode->A);
	if (ode->NLS)
		SUNNonlinSolFree(ode->NLS);
	if (ode->y)
		N_VDestroy(ode->y);
	if (ode->ctx)
		SUNContext_Free(&ode->ctx);
	free(ode->rootsfound);
	free(ode);
}
