/* SPDX-License-Identifier: MIT */
#include <config.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/base/error.h"
#include "core/base/rng.h"
#include "core/kalman/smooth.h"
#include "core/kalman/smooth_study.h"

void swl_study_default_sigma(int order, double *sigma_rot, double *sigma_trans)
{
	/* Tuned once on the gait21 study (1 mm noise, 100 Hz) and used for
	 * every condition: the std of the (K+1)-th derivative noise. */
	static const double rot[5] = {0, 8.0, 150.0, 1500.0, 30000.0};
	static const double trans[5] = {0, 1.0, 20.0, 200.0, 4000.0};
	int k = order < 1 ? 1 : order > 4 ? 4 : order;
	*sigma_rot = rot[k];
	*sigma_trans = trans[k];
}

/* The defaults as data: the struct's other fields (no condition mask, no
 * per-order sigma overrides) are zero. */
static const swl_study_params study_default = {
	.frames = 220, .rate = 100, .seed = 1,               /* two strides at 100 Hz */
	.noise = 0.001, .sta_min = 0.005, .sta_max = 0.025,  /* the conditions' errors, m */
	.sigma_meas = 0.001, .kf_order = 3, .iterations = 2, .lowpass_hz = 6, /* the methods */
};

void swl_study_defaults(swl_study_params *p)
{
	*p = study_default;
}

const char *swl_study_method_name(int m)
{
	static const char *const n[] = {"GOM", "GOM+LP", "KF", "KS K=2", "KS K=3", "KS K=4"};
	return m >= 0 && m < SWL_STUDY_NMETH ? n[m] : "?";
}

const char *swl_study_condition_name(int c)
{
	static const char *const n[] = {"without errors", "instrumental errors", "soft tissue artefacts",
					 "increased segment length", "joint centre dislocation"};
	return c >= 0 && c < SWL_STUDY_NCOND ? n[c] : "?";
}

struct study {
	int n, J, M, nj;
	double dt;
	double *q, *qd, *qdd, *tau;   /* truth, n x J */
	double *z0;                   /* ideal markers n x 3M */
	double *z;                    /* condition's markers */
	unsigned char *valid;
	double *est, *estd, *estdd, *etau; /* n x J */
	double *xs;                   /* n x J x 5 */
	double *work, *pos;
};

/* scores of one estimate (est, estd, estdd) computed with model m */
static void score(struct study *s, swl_chain *m, int cond, int meth, swl_study_result *r)
{
	int n = s->n, J = s->J, M = s->M;
	double ep = 0, ea = 0, et = 0;
	int njt = 0;
	for (int j = 0; j < J; j++) {
		ep += swl_smooth_eps(s->est + j, (size_t)J, s->q + j, (size_t)J, n);
		ea += swl_smooth_eps(s->estdd + j, (size_t)J, s->qdd + j, (size_t)J, n);
	}
	for (int i = 0; i < n; i++)
		swl_chain_inverse_dynamics(m, s->est + (size_t)i * J, s->estd + (size_t)i * J,
					   s->estdd + (size_t)i * J, s->etau + (size_t)i * J);
	for (int j = 0; j < J; j++)
		if (swl_chain_dof_is_joint(m, j)) {
			et += swl_smooth_eps(s->etau + j, (size_t)J, s->tau + j, (size_t)J, n);
			njt++;
		}
	/* d_RMS: RMS distance of each marker, averaged over markers */
	double *acc = s->work; /* M sums */
	memset(acc, 0, sizeof(double) * (size_t)M);
	for (int i = 0; i < n; i++) {
		swl_chain_markers(m, s->est + (size_t)i * J, s->pos, NULL);
		const double *zi = s->z + (size_t)i * 3 * M;
		for (int k = 0; k < M; k++) {
			double dx = zi[3 * k] - s->pos[3 * k], dy = zi[3 * k + 1] - s->pos[3 * k + 1],
			       dz = zi[3 * k + 2] - s->pos[3 * k + 2];
			acc[k] += dx * dx + dy * dy + dz * dz;
		}
	}
	double d = 0;
	for (int k = 0; k < M; k++)
		d += sqrt(acc[k] / n);
	r->d_rms[cond][meth] = d / M;
	r->eps_pos[cond][meth] = ep / J;
	r->eps_acc[cond][meth] = ea / J;
	r->eps_t[cond][meth] = njt ? et / njt : NAN;
}

/* soft-tissue artefacts: for each marker a displacement in its segment's
 * axes, linear in the (mean-removed) angles of the adjacent joints (those
 * of its own segment and of the segments hanging from it), eq 4.19, scaled
 * to a peak magnitude drawn uniformly in [lo, hi]. */
static int add_sta(struct study *s, swl_chain *c, double lo, double hi, swl_rng *rng)
{
	int n = s->n, J = s->J, M = s->M, S = swl_chain_nsegments(c);
	double *mean = calloc((size_t)J, sizeof *mean);
	double *coef = calloc((size_t)J * 3, sizeof *coef);
	double *disp = malloc(sizeof(double) * (size_t)n * 3);
	double *rot = malloc(sizeof(double) * 9 * (size_t)S), *org = malloc(sizeof(double) * 3 * (size_t)S);
	if (!mean || !coef || !disp || !rot || !org) {
		free(mean); free(coef); free(disp); free(rot); free(org);
		return SWL_ERR_MEM;
	}
	for (int i = 0; i < n; i++)
		for (int j = 0; j < J; j++)
			mean[j] += s->q[(size_t)i * J + j] / n;
	for (int m = 0; m < M; m++) {
		double loc[3];
		int seg = swl_chain_marker_local(c, m, loc);
		memset(coef, 0, sizeof(double) * (size_t)J * 3);
		int any = 0;
		for (int j = 0; j < J; j++) {
			if (!swl_chain_dof_is_joint(c, j) || swl_chain_dof_type(c, j) > SWL_DOF_RZ)
				continue;
			/* adjacent: the DOF moves this segment relative to its parent,
			 * or a child relative to this segment */
			int ds = swl_chain_dof_segment(c, j);
			if (ds != seg && swl_chain_segment_parent(c, ds) != seg)
				continue;
			for (int k = 0; k < 3; k++)
				coef[j * 3 + k] = swl_rng_normal(rng);
			any = 1;
		}
		if (!any)
			continue;
		double peak = 0;
		for (int i = 0; i < n; i++) {
			double d[3] = {0, 0, 0};
			for (int j = 0; j < J; j++)
				for (int k = 0; k < 3; k++)
					d[k] += coef[j * 3 + k] * (s->q[(size_t)i * J + j] - mean[j]);
			memcpy(disp + 3 * i, d, sizeof d);
			peak = fmax(peak, sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
		}
		double amp = lo + (hi - lo) * swl_rng_uniform(rng);
		double f = peak > 0 ? amp / peak : 0;
		for (int i = 0; i < n; i++) {
			swl_chain_poses(c, s->q + (size_t)i * J, rot, org);
			const double *R = rot + 9 * seg;
			double *zi = s->z + ((size_t)i * M + m) * 3;
			for (int k = 0; k < 3; k++)
				zi[k] += f * (R[k * 3] * disp[3 * i] + R[k * 3 + 1] * disp[3 * i + 1] + R[k * 3 + 2] * disp[3 * i + 2]);
		}
	}
	free(mean); free(coef); free(disp); free(rot); free(org);
	return 0;
}

static void study_free(struct study *s)
{
	free(s->q); free(s->qd); free(s->qdd); free(s->tau); free(s->z0); free(s->z);
	free(s->valid); free(s->est); free(s->estd); free(s->estdd); free(s->etau);
	free(s->xs); free(s->work); free(s->pos);
}

/* copy the derivatives 0..2 of a smoother output (order K) into est* */
static void take_state(struct study *s, int ns)
{
	for (int i = 0; i < s->n; i++)
		for (int j = 0; j < s->J; j++) {
			const double *x = s->xs + ((size_t)i * s->J + j) * ns;
			s->est[(size_t)i * s->J + j] = x[0];
			s->estd[(size_t)i * s->J + j] = x[1];
			s->estdd[(size_t)i * s->J + j] = ns > 2 ? x[2] : 0.0;
		}
}

static void gom_derivatives(struct study *s)
{
	for (int j = 0; j < s->J; j++)
		swl_smooth_diff(s->est + j, (size_t)s->J, s->n, s->dt, s->estd + j, s->estdd + j, (size_t)s->J);
}

static int params_ok(const swl_study_params *p)
{
	return p->frames >= 10 && p->rate > 0 && p->sigma_meas > 0 && p->noise >= 0 && p->sta_min >= 0 &&
	       p->sta_max >= p->sta_min && p->kf_order >= 1 && p->kf_order <= 4 && p->iterations >= 0 &&
	       p->lowpass_hz > 0 && p->lowpass_hz / 0.802 < p->rate / 2;
}

/* The arrays of a study of p->frames frames of chain c. */
static int study_alloc(struct study *s, const swl_chain *c, const swl_study_params *p)
{
	memset(s, 0, sizeof *s);
	s->n = p->frames;
	s->J = swl_chain_ndof(c);
	s->M = swl_chain_nmarkers(c);
	s->dt = 1.0 / p->rate;
	size_t nJ = (size_t)s->n * s->J, n3M = (size_t)s->n * 3 * s->M;
	s->q = malloc(sizeof(double) * nJ);
	s->qd = malloc(sizeof(double) * nJ);
	s->qdd = malloc(sizeof(double) * nJ);
	s->tau = malloc(sizeof(double) * nJ);
	s->est = malloc(sizeof(double) * nJ);
	s->estd = malloc(sizeof(double) * nJ);
	s->estdd = malloc(sizeof(double) * nJ);
	s->etau = malloc(sizeof(double) * nJ);
	s->xs = malloc(sizeof(double) * nJ * 5);
	s->z0 = malloc(sizeof(double) * n3M);
	s->z = malloc(sizeof(double) * n3M);
	s->valid = malloc((size_t)s->n * s->M);
	s->work = malloc(sizeof(double) * ((size_t)s->n + 2 * SWL_BUTTER_PAD + (size_t)s->M));
	s->pos = malloc(sizeof(double) * 3 * (size_t)s->M);
	if (!s->q || !s->qd || !s->qdd || !s->tau || !s->est || !s->estd || !s->estdd || !s->etau ||
	    !s->xs || !s->z0 || !s->z || !s->valid || !s->work || !s->pos)
		return SWL_ERR_MEM;
	memset(s->valid, 1, (size_t)s->n * s->M);
	return 0;
}

/* The truth: the chain's known motion, its joint moments and its ideal
 * markers at every frame. */
static int study_truth(struct study *s, swl_chain *truth)
{
	for (int i = 0; i < s->n; i++) {
		double *q = s->q + (size_t)i * s->J;
		if (swl_chain_motion(truth, i * s->dt, q, s->qd + (size_t)i * s->J, s->qdd + (size_t)i * s->J) != 0)
			return SWL_ERR_ARG;
		swl_chain_inverse_dynamics(truth, q, s->qd + (size_t)i * s->J, s->qdd + (size_t)i * s->J,
					   s->tau + (size_t)i * s->J);
		swl_chain_markers(truth, q, s->z0 + (size_t)i * 3 * s->M, NULL);
	}
	return 0;
}

/* The GOM estimate of condition cond's markers, plain and low-passed. */
static int run_gom(struct study *s, swl_eks *e, swl_chain *m, int cond, const swl_study_params *p,
		   swl_study_result *r)
{
	int rc = swl_eks_gom(e, s->z, s->valid, s->n, NULL, s->est);
	if (rc == 0) {
		gom_derivatives(s);
		score(s, m, cond, SWL_STUDY_GOM, r);
		for (int j = 0; j < s->J && rc == 0; j++)
			rc = swl_smooth_butter(s->est + j, (size_t)s->J, s->n, p->lowpass_hz, p->rate, s->work);
		gom_derivatives(s);
		score(s, m, cond, SWL_STUDY_GOM_LP, r);
	}
	return rc;
}

/* The Kalman filter (K = p->kf_order) and the smoothers K = 2, 3, 4. */
static int run_kalman(struct study *s, swl_eks *e, swl_chain *m, int cond, const swl_study_params *p,
		      swl_study_result *r)
{
	int rc = 0;
	for (int meth = SWL_STUDY_KF; meth < SWL_STUDY_NMETH && rc == 0; meth++) {
		swl_eks_params ep;
		memset(&ep, 0, sizeof ep);
		ep.order = meth == SWL_STUDY_KF ? p->kf_order : 2 + (meth - SWL_STUDY_KS2);
		ep.dt = s->dt;
		ep.sigma_meas = p->sigma_meas;
		swl_study_default_sigma(ep.order, &ep.sigma_rot, &ep.sigma_trans);
		if (p->sigma_rot[ep.order] > 0)
			ep.sigma_rot = p->sigma_rot[ep.order];
		if (p->sigma_trans[ep.order] > 0)
			ep.sigma_trans = p->sigma_trans[ep.order];
		ep.mode = meth == SWL_STUDY_KF ? SWL_SMOOTH_FILTER : SWL_SMOOTH_RTS;
		ep.iterations = meth == SWL_STUDY_KF ? 0 : p->iterations;
		rc = swl_eks_run(e, &ep, s->z, s->valid, s->n, s->xs);
		if (rc == 0) {
			take_state(s, ep.order + 1);
			score(s, m, cond, meth, r);
		}
	}
	return rc;
}

/* How the study's model is wrong: the segment lengthened by factor and
 * the joint centre dislocated by disl (swl_chain_study). */
struct study_faults {
	int long_seg, disl_seg;
	double factor, disl[3];
};

/* One condition: its markers (ideal, noisy, with artefacts) and model
 * (true, a segment too long, a joint centre dislocated), then every
 * method on them. */
static int run_condition(struct study *s, swl_chain *truth, int cond, const struct study_faults *f,
			 const swl_study_params *p, swl_study_result *r)
{
	swl_rng rng;
	size_t n3M = (size_t)s->n * 3 * s->M;
	swl_rng_seed(&rng, p->seed * 1000003u + (uint64_t)cond);
	memcpy(s->z, s->z0, sizeof(double) * n3M);
	swl_chain *m = swl_chain_copy(truth);
	if (!m)
		return SWL_ERR_MEM;
	int rc = 0;
	if (cond == SWL_STUDY_NOISE)
		for (size_t k = 0; k < n3M; k++)
			s->z[k] += p->noise * swl_rng_normal(&rng);
	else if (cond == SWL_STUDY_STA)
		rc = add_sta(s, truth, p->sta_min, p->sta_max, &rng);
	else if (cond == SWL_STUDY_LONG)
		rc = swl_chain_lengthen(m, f->long_seg, f->factor);
	else if (cond == SWL_STUDY_DISLOCATE)
		rc = swl_chain_dislocate(m, f->disl_seg, f->disl);
	swl_eks *e = rc == 0 ? swl_eks_new(m, 4, s->n) : NULL;
	if (rc == 0 && !e)
		rc = SWL_ERR_MEM;
	if (rc == 0)
		rc = run_gom(s, e, m, cond, p, r);
	if (rc == 0)
		rc = run_kalman(s, e, m, cond, p, r);
	swl_eks_free(e);
	swl_chain_free(m);
	return rc;
}

int swl_study_run(const swl_chain *c0, const swl_study_params *p, swl_study_result *r)
{
	if (!c0 || !p || !r || !params_ok(p))
		return SWL_ERR_ARG;
	for (int a = 0; a < SWL_STUDY_NCOND; a++)
		for (int b = 0; b < SWL_STUDY_NMETH; b++)
			r->d_rms[a][b] = r->eps_pos[a][b] = r->eps_acc[a][b] = r->eps_t[a][b] = NAN;
	struct study_faults f;
	swl_chain_study(c0, &f.long_seg, &f.factor, &f.disl_seg, f.disl);
	unsigned mask = p->cond_mask ? p->cond_mask : (1u << SWL_STUDY_NCOND) - 1;
	if (((mask >> SWL_STUDY_LONG) & 1) && f.long_seg < 0)
		return SWL_ERR_ARG;
	if (((mask >> SWL_STUDY_DISLOCATE) & 1) && f.disl_seg < 0)
		return SWL_ERR_ARG;

	swl_chain *truth = swl_chain_copy(c0);
	if (!truth)
		return SWL_ERR_MEM;
	struct study s;
	int rc = study_alloc(&s, truth, p);
	if (rc == 0)
		rc = study_truth(&s, truth);
	if (rc == 0) {
		r->n_joint_dofs = 0;
		for (int j = 0; j < s.J; j++)
			r->n_joint_dofs += swl_chain_dof_is_joint(truth, j);
	}
	for (int cond = 0; cond < SWL_STUDY_NCOND && rc == 0; cond++)
		if ((mask >> cond) & 1)
			rc = run_condition(&s, truth, cond, &f, p, r);
	study_free(&s);
	swl_chain_free(truth);
	return rc;
}
