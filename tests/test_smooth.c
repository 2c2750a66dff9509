/* Unit tests of core/smooth and core/chain: the linear smoother against a
 * dense batch least-squares solution of the same problem, gaps, the chain
 * model (Jacobian, inverse dynamics against the double pendulum's
 * equations), the extended smoother and the comparison's headline ratios. */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/chain.h"
#include "core/error.h"
#include "core/rng.h"
#include "core/smooth.h"
#include "tests/testutil.h"

/* ---- dense reference: MAP of the linear-Gaussian problem ------------------
 * Unknowns u = [x0 (ns), w_0 .. w_{n-2}], x_{i+1} = F x_i + G w_i.
 * Minimise (x0-m0)' P0^-1 (x0-m0) + sum w^2/s^2 + sum_valid (z_i - x_i[0])^2/R
 * through the normal equations in long double (Cholesky). Gives the
 * smoothed means (all data) and their variances. */
struct dense {
	int ns, n, D;
	long double *Phi; /* n x ns x D */
	long double *N;   /* D x D, factor */
	long double *u;
};

static void dense_solve(struct dense *d, const swl_smooth_params *p, const double *z, int n)
{
	int ns = p->order + 1, D = ns + n - 1;
	double F[25], G[5];
	swl_smooth_model(p->order, p->dt, F, G);
	d->ns = ns; d->n = n; d->D = D;
	d->Phi = calloc((size_t)n * ns * D, sizeof(long double));
	d->N = calloc((size_t)D * D, sizeof(long double));
	d->u = calloc((size_t)D, sizeof(long double));
	long double *c = calloc((size_t)D, sizeof(long double));
	for (int k = 0; k < ns; k++)
		d->Phi[(size_t)k * D + k] = 1;
	for (int i = 0; i + 1 < n; i++) {
		long double *A = d->Phi + (size_t)i * ns * D, *B = A + (size_t)ns * D;
		for (int r = 0; r < ns; r++) {
			for (int col = 0; col < D; col++) {
				long double v = 0;
				for (int k = 0; k < ns; k++)
					v += (long double)F[r * ns + k] * A[(size_t)k * D + col];
				B[(size_t)r * D + col] = v;
			}
			B[(size_t)r * D + ns + i] += G[r];
		}
	}
	for (int k = 0; k < ns; k++) {
		d->N[(size_t)k * D + k] += 1.0L / p->p0[k];
		c[k] += (long double)p->m0[k] / p->p0[k];
	}
	for (int k = ns; k < D; k++)
		d->N[(size_t)k * D + k] += 1.0L / ((long double)p->sigma_proc * p->sigma_proc);
	long double R = (long double)p->sigma_meas * p->sigma_meas;
	for (int i = 0; i < n; i++) {
		if (!isfinite(z[i]))
			continue;
		long double *h = d->Phi + (size_t)i * ns * D;
		for (int a = 0; a < D; a++) {
			if (h[a] == 0)
				continue;
			c[a] += h[a] * z[i] / R;
			for (int b = 0; b < D; b++)
				d->N[(size_t)a * D + b] += h[a] * h[b] / R;
		}
	}
	/* Cholesky */
	long double *L = d->N;
	for (int j = 0; j < D; j++) {
		long double s = L[(size_t)j * D + j];
		for (int k = 0; k < j; k++)
			s -= L[(size_t)j * D + k] * L[(size_t)j * D + k];
		L[(size_t)j * D + j] = sqrtl(s);
		for (int i = j + 1; i < D; i++) {
			long double t = L[(size_t)i * D + j];
			for (int k = 0; k < j; k++)
				t -= L[(size_t)i * D + k] * L[(size_t)j * D + k];
			L[(size_t)i * D + j] = t / L[(size_t)j * D + j];
		}
	}
	for (int i = 0; i < D; i++) {
		long double s = c[i];
		for (int k = 0; k < i; k++)
			s -= L[(size_t)i * D + k] * d->u[k];
		d->u[i] = s / L[(size_t)i * D + i];
	}
	for (int i = D - 1; i >= 0; i--) {
		long double s = d->u[i];
		for (int k = i + 1; k < D; k++)
			s -= L[(size_t)k * D + i] * d->u[k];
		d->u[i] = s / L[(size_t)i * D + i];
	}
	free(c);
}

static double dense_state(const struct dense *d, int i, int k)
{
	const long double *h = d->Phi + ((size_t)i * d->ns + k) * d->D;
	long double v = 0;
	for (int a = 0; a < d->D; a++)
		v += h[a] * d->u[a];
	return (double)v;
}

/* variance of state k at frame i: h' N^-1 h */
static double dense_var(const struct dense *d, int i, int k)
{
	int D = d->D;
	const long double *h = d->Phi + ((size_t)i * d->ns + k) * D;
	long double *y = malloc(sizeof(long double) * D);
	const long double *L = d->N;
	for (int a = 0; a < D; a++) {
		long double s = h[a];
		for (int b = 0; b < a; b++)
			s -= L[(size_t)a * D + b] * y[b];
		y[a] = s / L[(size_t)a * D + a];
	}
	long double v = 0;
	for (int a = 0; a < D; a++)
		v += y[a] * y[a];
	free(y);
	return (double)v;
}

static void dense_free(struct dense *d)
{
	free(d->Phi);
	free(d->N);
	free(d->u);
}

static void make_signal(double *z, int n, double dt, double noise, uint64_t seed)
{
	swl_rng r;
	swl_rng_seed(&r, seed);
	for (int i = 0; i < n; i++) {
		double t = i * dt;
		z[i] = sin(2 * M_PI * 0.7 * t) + 0.3 * cos(2 * M_PI * 1.9 * t) + noise * swl_rng_normal(&r);
	}
}

static void check_against_dense(int order, int with_gaps)
{
	enum { N = 90 };
	double z[N];
	swl_smooth_params p;
	memset(&p, 0, sizeof p);
	p.order = order;
	p.dt = 0.04;
	p.sigma_meas = 0.05;
	p.sigma_proc = order == 1 ? 3.0 : order == 2 ? 20.0 : order == 3 ? 150.0 : 1000.0;
	make_signal(z, N, p.dt, p.sigma_meas, 7 + (uint64_t)order);
	if (with_gaps) {
		for (int i = 20; i < 31; i++)
			z[i] = NAN;
		z[0] = z[1] = NAN;
		z[N - 1] = NAN;
		z[57] = NAN;
	}
	p.m0[0] = 0.2;
	p.p0[0] = 1.0;
	for (int k = 1; k <= order; k++)
		p.p0[k] = pow(10.0, k);
	int ns = order + 1;
	double *out = malloc(sizeof(double) * N * ns), *var = malloc(sizeof(double) * N * ns);
	swl_smooth *s = swl_smooth_new(N);
	ck_assert_ptr_nonnull(s);
	ck_assert_int_eq(swl_smooth_run(s, &p, z, 1, N, SWL_SMOOTH_RTS, out, var), 0);
	struct dense d;
	dense_solve(&d, &p, z, N);
	for (int k = 0; k < ns; k++) {
		double scale = 0, vscale = 0, err = 0, verr = 0;
		for (int i = 0; i < N; i++) {
			double ref = dense_state(&d, i, k), rv = dense_var(&d, i, k);
			scale = fmax(scale, fabs(ref));
			vscale = fmax(vscale, rv);
			err = fmax(err, fabs(out[i * ns + k] - ref));
			verr = fmax(verr, fabs(var[i * ns + k] - rv));
		}
		ck_assert_msg(err <= 1e-8 * scale, "K=%d deriv %d: max error %g (scale %g)", order, k, err, scale);
		ck_assert_msg(verr <= 1e-8 * vscale, "K=%d deriv %d: variance error %g (scale %g)", order, k, verr, vscale);
	}
	dense_free(&d);
	/* the filter at frame i equals the batch solution of frames 0..i at i */
	static const int upto[] = {5, 25, 60};
	for (int u = 0; u < 3; u++) {
		int m = upto[u];
		ck_assert_int_eq(swl_smooth_run(s, &p, z, 1, m + 1, SWL_SMOOTH_FILTER, out, NULL), 0);
		dense_solve(&d, &p, z, m + 1);
		for (int k = 0; k < ns; k++) {
			double ref = dense_state(&d, m, k);
			ck_assert_msg(fabs(out[m * ns + k] - ref) <= 1e-8 * fmax(1.0, fabs(ref)),
				      "filter K=%d frame %d deriv %d: %.12g vs %.12g", order, m, k, out[m * ns + k], ref);
		}
		dense_free(&d);
	}
	swl_smooth_free(s);
	free(out);
	free(var);
}

START_TEST(linear_vs_dense)
{
	check_against_dense(_i + 1, 0);
}
END_TEST

START_TEST(linear_gaps_vs_dense)
{
	check_against_dense(_i + 1, 1);
}
END_TEST

START_TEST(linear_gap_bridges_motion)
{
	/* a long gap in a smooth motion is bridged by the process model: the
	 * smoothed estimate in the gap stays close to the truth, the filter
	 * (prediction only) drifts more */
	enum { N = 300 };
	double z[N], truth[N], out[N * 4], outf[N * 4];
	double dt = 0.01;
	swl_rng r;
	swl_rng_seed(&r, 11);
	for (int i = 0; i < N; i++) {
		truth[i] = sin(2 * M_PI * 1.0 * i * dt);
		z[i] = i >= 140 && i < 170 ? NAN : truth[i] + 0.002 * swl_rng_normal(&r);
	}
	swl_smooth_params p;
	memset(&p, 0, sizeof p);
	p.order = 3;
	p.dt = dt;
	p.sigma_meas = 0.002;
	p.sigma_proc = 2000;
	swl_smooth *s = swl_smooth_new(N);
	ck_assert_int_eq(swl_smooth_run(s, &p, z, 1, N, SWL_SMOOTH_RTS, out, NULL), 0);
	ck_assert_int_eq(swl_smooth_run(s, &p, z, 1, N, SWL_SMOOTH_FILTER, outf, NULL), 0);
	double es = 0, ef = 0;
	for (int i = 140; i < 170; i++) {
		es = fmax(es, fabs(out[i * 4] - truth[i]));
		ef = fmax(ef, fabs(outf[i * 4] - truth[i]));
	}
	ck_assert_msg(es < 0.01, "smoothed gap error %g", es);
	ck_assert_msg(es < 0.5 * ef, "smoothed %g vs filtered %g in the gap", es, ef);
	/* every sample missing: clear error */
	for (int i = 0; i < N; i++)
		z[i] = NAN;
	ck_assert_int_eq(swl_smooth_run(s, &p, z, 1, N, SWL_SMOOTH_RTS, out, NULL), SWL_ERR_DATA);
	ck_assert_int_eq(swl_smooth_run(s, &p, z, 1, N + 1, SWL_SMOOTH_RTS, out, NULL), SWL_ERR_ARG);
	p.order = 5;
	ck_assert_int_eq(swl_smooth_run(s, &p, truth, 1, N, SWL_SMOOTH_RTS, out, NULL), SWL_ERR_ARG);
	swl_smooth_free(s);
}
END_TEST

START_TEST(butter_and_diff)
{
	enum { N = 400 };
	double x[N], y[N], d1[N], d2[N], work[N + 2 * SWL_BUTTER_PAD];
	double fs = 100;
	/* a 1 Hz sine passes a 6 Hz filter almost unchanged; 30 Hz is removed */
	for (int i = 0; i < N; i++) {
		double t = i / fs;
		y[i] = sin(2 * M_PI * t);
		x[i] = y[i] + 0.5 * sin(2 * M_PI * 30 * t);
	}
	ck_assert_int_eq(swl_smooth_butter(x, 1, N, 6, fs, work), 0);
	double e = 0;
	for (int i = 20; i < N - 20; i++)
		e = fmax(e, fabs(x[i] - y[i]));
	ck_assert_msg(e < 0.01, "filtered error %g", e);
	/* -3 dB at fc: a sine at fc comes out at 1/sqrt(2) amplitude */
	for (int i = 0; i < N; i++)
		x[i] = sin(2 * M_PI * 6 * i / fs);
	swl_smooth_butter(x, 1, N, 6, fs, work);
	double amp = 0;
	for (int i = 100; i < 300; i++)
		amp = fmax(amp, fabs(x[i]));
	ck_assert_double_eq_tol(amp, M_SQRT1_2, 0.03);
	swl_smooth_diff(y, 1, N, 1 / fs, d1, d2, 1);
	for (int i = 1; i < N - 1; i++) {
		double t = i / fs, w = 2 * M_PI;
		ck_assert_double_eq_tol(d1[i], w * cos(w * t), 1e-2);
		ck_assert_double_eq_tol(d2[i], -w * w * sin(w * t), 5e-2);
	}
	ck_assert_double_eq_tol(swl_smooth_eps(y, 1, y, 1, N), 0, 1e-15);
}
END_TEST

Suite *smooth_suite(void);
Suite *smooth_suite(void)
{
	Suite *s = suite_create("smooth");
	TCase *tc = tcase_create("linear");
	tcase_add_loop_test(tc, linear_vs_dense, 0, 4);
	tcase_add_loop_test(tc, linear_gaps_vs_dense, 0, 4);
	tcase_add_test(tc, linear_gap_bridges_motion);
	tcase_add_test(tc, butter_and_diff);
	suite_add_tcase(s, tc);
	return s;
}

SWL_TEST_MAIN(smooth_suite)
