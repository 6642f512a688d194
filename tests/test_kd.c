/* The kinematics-driven solver: convergence and residuals, KKT of every
 * level's load sharing, the forward check (rotations free under the
 * computed forces give back the prescribed posture), wrap forces, moment
 * arms, infeasibility reporting, and backend agreement. */
#include <CUnit/Basic.h>

#include "cunit_main.h"
#include "fixture.h"
#include <math.h>
#include <string.h>

#include "kd.h"
#include "kd_release.h"
#include "muscle.h"
#include "solver.h"
#include "wrap.h"
#include "spinemech.h"

#define DEG (3.14159265358979323846 / 180.0)

/* A light bend: 20 deg, no weight in the hands, 30 % of the upper-body
 * gravity (small loads keep the KKT and forward checks well conditioned). */
static void setup(fixture *f)
{
    fixture_open(f);
    CU_ASSERT_EQUAL_FATAL(sm_loadcase_set_trunk_flexion(f->lc, 20 * DEG),
                          SM_OK);
    CU_ASSERT_EQUAL_FATAL(sm_loadcase_set_hand_load(f->lc, 0.0), SM_OK);
    CU_ASSERT_EQUAL_FATAL(sm_loadcase_scale_gravity(f->lc, 0.3), SM_OK);
    CU_ASSERT_EQUAL_FATAL(sm_solver_set_tolerance(f->solver, 1e-7, 1e-7, 500),
                          SM_OK);
}

static void teardown(fixture *f) { fixture_close(f); }

static void test_converges_with_small_residuals(void)
{
    fixture f;
    setup(&f);
    sm_result *r = NULL;
    sm_status st = sm_solve(f.solver, f.lc, &r);
    CU_ASSERT_EQUAL_FATAL(st, SM_OK);
    CU_ASSERT_TRUE(sm_result_converged(r));
    double rm, rf;
    CU_ASSERT_EQUAL(sm_result_residual(r, &rm, &rf), SM_OK);
    CU_ASSERT_TRUE(rm <= 0.01);
    CU_ASSERT_TRUE(rf <= 0.1);
    for (int l = 0; l < SM_LEVEL_COUNT; l++) {
        sm_disc_load d;
        CU_ASSERT_EQUAL(sm_result_disc(r, (sm_level)l, &d), SM_OK);
        CU_ASSERT_TRUE(d.compression_n > 0.0); /* muscles and gravity press */
        CU_ASSERT_TRUE(d.moment_nm > 0.0);     /* every level is flexed */
    }
    sm_result_free(r);
    teardown(&f);
}

/* Stationarity and complementarity of min sum w (F/A)^3 s.t. sum a F = b
 * at each level, from the data of the last load sharing. */
static void test_load_sharing_kkt(void)
{
    fixture f;
    setup(&f);
    kd_solution sol;
    CU_ASSERT_EQUAL_FATAL(solver_solve_kd(f.solver, f.lc, &sol), SM_OK);
    const sm_muscles *mus = f.muscles;
    for (int b = 1; b < FRAME_NBODY; b++) {
        double lambda = NAN, scale = 0.0;
        int nfree = 0;
        for (int i = 0; i < mus->n; i++) {
            const muscle_def *m = &mus->m[i];
            const muscle_state *x = &f.solver->ms[i];
            if (m->insertion_body != b)
                continue;
            double grad = m->sides * 3.0 * x->force * x->force
                          / (m->pcsa * m->pcsa * m->pcsa);
            scale = fmax(scale, fabs(grad));
            /* at a bound within the relaxed update's last step, as the
             * result's at_lower_bound counts it */
            double tol = 1e-6 * (1.0 + x->lower);
            int free_var = x->force > x->lower + tol
                           && x->force < x->upper - tol;
            /* IP-L1 ... IP-L3 pass through their vertebra's centre: no
             * lever, no part in the level's stationarity */
            if (free_var && fabs(x->coeff) > 1e-6) {
                double li = grad / x->coeff;
                if (nfree == 0)
                    lambda = li;
                CU_ASSERT_TRUE(fabs(li - lambda) <= 1e-6 * fabs(lambda));
                nfree++;
            }
        }
        if (nfree == 0)
            continue;
        for (int i = 0; i < mus->n; i++) {
            const muscle_def *m = &mus->m[i];
            const muscle_state *x = &f.solver->ms[i];
            if (m->insertion_body != b)
                continue;
            double grad = m->sides * 3.0 * x->force * x->force
                          / (m->pcsa * m->pcsa * m->pcsa);
            double reduced = grad - lambda * x->coeff;
            double tol = 1e-6 * (1.0 + x->lower);
            if (x->force <= x->lower + tol)
                CU_ASSERT_TRUE(reduced >= -1e-6 * scale);
            if (x->force >= x->upper - tol)
                CU_ASSERT_TRUE(reduced <= 1e-6 * scale);
        }
    }
    teardown(&f);
}

/* Forward analysis: every rotation free under the converged forces (as
 * loads of fixed direction) must give back the solved rotations: the
 * prescribed ones, plus its reported deviation for a released vertebra
 * (the light case releases L1 by about 0.02 deg, IP-L1 having no lever). */
static void forward_check(int paper_case)
{
    fixture f;
    setup(&f);
    if (paper_case) { /* back to the paper's 46 deg lift with 180 N */
        sm_loadcase_free(f.lc);
        CU_ASSERT_EQUAL_FATAL(sm_loadcase_create(&f.lc), SM_OK);
    }
    kd_solution sol;
    resolved_task t;
    CU_ASSERT_EQUAL_FATAL(solver_task(f.solver, f.lc, &t), SM_OK);
    CU_ASSERT_EQUAL_FATAL(kd_solve(&f.solver->kd, &t, &sol), SM_OK);
    int nl = kd_build_loads(&f.solver->kd, &t, &sol.state, 1);
    frame_state st = sol.state;
    double theta[FRAME_NBODY];
    loadcase_body_rotations(f.lc, theta);
    for (int b = 1; b < FRAME_NBODY; b++)
        st.q[b][2] += 0.01; /* start away from the answer */
    frame_options fo;
    frame_options_default(&fo);
    frame_report rep;
    char msg[256];
    sm_status status = frame_solve(&f.solver->model, f.solver->loads, nl,
                                   FRAME_ROTATIONS_FREE, &fo, &st,
                                   &f.solver->fw, &rep, msg, sizeof msg);
    CU_ASSERT_EQUAL_FATAL(status, SM_OK);
    for (int b = 1; b < FRAME_NBODY; b++) {
        double solved = theta[b];
        if (sol.released & (1u << b))
            solved += sol.deviation[b];
        CU_ASSERT_DOUBLE_EQUAL(sol.state.q[b][2], solved, 1e-9);
        CU_ASSERT_DOUBLE_EQUAL(st.q[b][2], solved, 1e-6);
    }
    teardown(&f);
}

static void test_forward_analysis_reproduces_posture(void) { forward_check(0); }

static void test_forward_analysis_paper_case(void) { forward_check(1); }

/* A frictionless wrapped path carries one tension: its point forces sum to
 * zero and each end pulls with exactly that tension. */
static void test_wrap_equal_force_both_sides(void)
{
    fixture f;
    setup(&f);
    kd_solution sol;
    CU_ASSERT_EQUAL_FATAL(solver_solve_kd(f.solver, f.lc, &sol), SM_OK);
    int checked = 0;
    for (int i = 0; i < f.muscles->n; i++) {
        const muscle_path *p = &f.solver->ms[i].path;
        if (!f.muscles->m[i].wraps)
            continue;
        double u[MUSCLE_MAX_PATH][2], sx = 0, sz = 0;
        muscle_unit_loads(p, u);
        for (int j = 0; j < p->npts; j++) {
            sx += u[j][0];
            sz += u[j][1];
        }
        CU_ASSERT_DOUBLE_EQUAL(sx, 0.0, 1e-12);
        CU_ASSERT_DOUBLE_EQUAL(sz, 0.0, 1e-12);
        CU_ASSERT_DOUBLE_EQUAL(hypot(u[0][0], u[0][1]), 1.0, 1e-12);
        CU_ASSERT_DOUBLE_EQUAL(hypot(u[p->npts - 1][0], u[p->npts - 1][1]), 1.0,
                               1e-12);
        /* at each contact the force bisects the two segments */
        for (int j = 1; j < p->npts - 1; j++) {
            double a[2] = {p->p[j - 1][0] - p->p[j][0],
                           p->p[j - 1][1] - p->p[j][1]};
            double c[2] = {p->p[j + 1][0] - p->p[j][0],
                           p->p[j + 1][1] - p->p[j][1]};
            double na = hypot(a[0], a[1]), nc = hypot(c[0], c[1]);
            double fa = (u[j][0] * a[0] + u[j][1] * a[1]) / na;
            double fc = (u[j][0] * c[0] + u[j][1] * c[1]) / nc;
            CU_ASSERT_DOUBLE_EQUAL(fa, fc, 1e-12);
            checked++;
        }
    }
    CU_ASSERT_TRUE(checked > 0); /* this bend does wrap */
    teardown(&f);
}

/* setup(), then the KD answer of its light bend as the pose the wrap
 * tests place their paths in. */
static void setup_solved_pose(fixture *f, frame_pose *pose)
{
    setup(f);
    kd_solution sol;
    CU_ASSERT_EQUAL_FATAL(solver_solve_kd(f->solver, f->lc, &sol), SM_OK);
    frame_pose_of(&sol.state, pose);
}

/* wrap_violation, which bounds a held contact set (kd_update_geometry):
 * 0 for the set wrap_path finds; for a path held straight where it wraps,
 * the depth by which it passes inside the deepest wrap point, the same as
 * the distance of that point from the chord; for a path held on a point
 * it would lift off from, how far the chord passes outside it. */
static void test_wrap_violation_of_held_sets(void)
{
    fixture f;
    frame_pose pose;
    setup_solved_pose(&f, &pose);
    int wrapped = 0;
    for (int i = 0; i < f.muscles->n; i++) {
        const muscle_def *m = &f.muscles->m[i];
        if (!m->wraps)
            continue;
        muscle_path found, held;
        int n = wrap_path(m, &pose, SM_WRAP_WRAP, 0.0, NULL, &found);
        CU_ASSERT_EQUAL(wrap_violation(m, &pose, SM_WRAP_WRAP, 0.0, &found),
                        0.0);
        unsigned set = wrap_contact_set(&found);
        if (n == 0)
            continue;
        wrapped++;
        /* held straight: passes inside every point it wrapped */
        const unsigned none = 0u;
        wrap_path(m, &pose, SM_WRAP_WRAP, 0.0, &none, &held);
        CU_ASSERT_EQUAL(wrap_contact_set(&held), 0u);
        double deepest = 0.0;
        for (int b = 1; b < FRAME_NBODY; b++) {
            if (!(set >> b & 1u))
                continue;
            double off[2], w[2];
            wrap_point_offset(m, b, 0.0, off);
            frame_pose_point(&pose, b, off, w);
            const double *a = held.p[0], *c = held.p[held.npts - 1];
            double ux = c[0] - a[0], uz = c[1] - a[1];
            double d = (ux * (w[1] - a[1]) - uz * (w[0] - a[0]))
                       / hypot(ux, uz);
            deepest = fmax(deepest, d);
        }
        CU_ASSERT_TRUE(deepest > 1e-4);
        CU_ASSERT_DOUBLE_EQUAL(
            wrap_violation(m, &pose, SM_WRAP_WRAP, 0.0, &held), deepest, 1e-12);
        /* held on every point: lifts off somewhere the search did not
         * touch, unless the search touched them all */
        unsigned all = 0u;
        for (int b = 1; b < FRAME_NBODY; b++)
            if (m->crit_lever[b] > 0.0)
                all |= 1u << b;
        wrap_path(m, &pose, SM_WRAP_WRAP, 0.0, &all, &held);
        double v = wrap_violation(m, &pose, SM_WRAP_WRAP, 0.0, &held);
        CU_ASSERT_TRUE(set == all ? v == 0.0 : v > 0.0);
    }
    CU_ASSERT_TRUE(wrapped > 0); /* the paper's lift wraps */
    teardown(&f);
}

/* The path wrap_path builds places each point from the body and offset
 * it stores (the FE loads act there), bit for bit as muscle_path_update
 * would, for the set it finds and for every set it may be held to; and
 * the set it finds is the only one that breaks no contact rule. */
static void test_wrap_path_points_from_offsets(void)
{
    fixture f;
    frame_pose pose;
    setup_solved_pose(&f, &pose);
    int wrapped = 0;
    for (int i = 0; i < f.muscles->n; i++) {
        const muscle_def *m = &f.muscles->m[i];
        if (!m->wraps)
            continue;
        muscle_path found;
        wrap_path(m, &pose, SM_WRAP_WRAP, 0.0, NULL, &found);
        unsigned set = wrap_contact_set(&found);
        wrapped += set != 0u;
        unsigned candidates = 0u;
        for (int b = 1; b < FRAME_NBODY; b++)
            if (m->crit_lever[b] > 0.0)
                candidates |= 1u << b;
        int consistent = 0;
        for (unsigned held = 0u; held <= candidates; held++) {
            if (held & ~candidates)
                continue;
            muscle_path p, placed;
            wrap_path(m, &pose, SM_WRAP_WRAP, 0.0, &held, &p);
            CU_ASSERT_EQUAL(wrap_contact_set(&p), held);
            placed = p;
            muscle_path_update(&placed, &pose);
            CU_ASSERT_EQUAL(memcmp(placed.p, p.p, sizeof p.p[0] * p.npts), 0);
            CU_ASSERT_EQUAL(placed.length, p.length);
            if (wrap_violation(m, &pose, SM_WRAP_WRAP, 0.0, &p) == 0.0) {
                consistent++;
                CU_ASSERT_EQUAL(held, set);
            }
        }
        CU_ASSERT_EQUAL(consistent, 1);
    }
    CU_ASSERT_TRUE(wrapped > 0); /* this bend wraps */
    teardown(&f);
}

static void test_moment_arm_hand_computed(void)
{
    /* A vertical straight fascicle 50 mm posterior of the point: one newton
     * at the insertion gives -0.05 N m (extension) about it, the origin's
     * pull +0.05, the whole path 0. */
    muscle_path p;
    memset(&p, 0, sizeof p);
    p.npts = 2;
    p.body[0] = 0;
    p.body[1] = 3;
    p.p[0][0] = -0.05;
    p.p[0][1] = 0.0;
    p.p[1][0] = -0.05;
    p.p[1][1] = 0.30;
    double point[2] = {0.0, 0.15};
    CU_ASSERT_DOUBLE_EQUAL(muscle_moment_about(&p, 3, point), -0.05, 1e-15);
    CU_ASSERT_DOUBLE_EQUAL(muscle_moment_about(&p, 0, point), 0.05, 1e-15);
    CU_ASSERT_DOUBLE_EQUAL(muscle_moment_about(&p, -1, point), 0.0, 1e-15);
    /* tilted 30 deg: the lever arm is the perpendicular distance */
    double c = cos(30 * DEG), s = sin(30 * DEG);
    p.p[1][0] = -0.05 + 0.3 * s;
    p.p[1][1] = 0.3 * c;
    double origin[2] = {0.0, 0.0};
    CU_ASSERT_DOUBLE_EQUAL(muscle_moment_about(&p, 3, origin), -0.05 * c,
                           1e-15);
}

static void test_infeasible_names_level_and_solver_reusable(void)
{
    fixture f;
    setup(&f);
    sm_loadcase *heavy = NULL;
    CU_ASSERT_EQUAL_FATAL(sm_loadcase_clone(f.lc, &heavy), SM_OK);
    CU_ASSERT_EQUAL(sm_loadcase_set_hand_load(heavy, 3000.0), SM_OK);
    sm_result *r = (sm_result *)1;
    CU_ASSERT_EQUAL(sm_solve(f.solver, heavy, &r), SM_E_INFEASIBLE);
    CU_ASSERT_PTR_NULL(r);
    const char *msg = sm_solver_errmsg(f.solver);
    CU_ASSERT_PTR_NOT_NULL(strstr(msg, "exceeds the capacity"));
    CU_ASSERT_PTR_NOT_NULL(strstr(msg, "N m"));
    int names_level = strstr(msg, "T12") || strstr(msg, "L1")
                      || strstr(msg, "L2") || strstr(msg, "L3")
                      || strstr(msg, "L4") || strstr(msg, "L5");
    CU_ASSERT_TRUE(names_level);
    CU_ASSERT_EQUAL(sm_solve(f.solver, f.lc, &r), SM_OK);
    sm_result_free(r);
    sm_loadcase_free(heavy);
    teardown(&f);
}

/* Upright with 180 N in the hands: the muscles of some vertebrae cannot
 * supply their moment alone, so the KD iteration releases those rotations
 * (muscles at capacity, the passive spine carrying the rest) and reports
 * the deviation; with no tolerance the same case is infeasible, and with a
 * tolerance below the deviation the message says by how much it missed. */
static void test_released_vertebrae_upright_lift(void)
{
    fixture f;
    fixture_open(&f);
    sm_muscles *mus = f.muscles;
    sm_loadcase *lc = f.lc;
    sm_solver *s = f.solver;
    CU_ASSERT_EQUAL_FATAL(sm_loadcase_set_posture(lc, 0.0, 0.0), SM_OK);

    sm_result *r = NULL;
    CU_ASSERT_EQUAL_FATAL(sm_solve(s, lc, &r), SM_OK);
    CU_ASSERT_TRUE(sm_result_converged(r));
    int released = 0;
    double worst_dev = 0.0;
    for (int b = SM_BODY_L5; b <= SM_BODY_T12; b++) {
        double dev = 1.0, m = 1.0, fz = 1.0;
        sm_pose p;
        CU_ASSERT_EQUAL(sm_result_rotation_deviation(r, (sm_body)b, &dev),
                        SM_OK);
        CU_ASSERT_EQUAL(sm_result_level_residual(r, (sm_body)b, &m, &fz),
                        SM_OK);
        CU_ASSERT_EQUAL(sm_result_pose(r, (sm_body)b, &p), SM_OK);
        CU_ASSERT_TRUE(fabs(m) <= 0.01); /* equilibrium at every level */
        CU_ASSERT_TRUE(fz <= 0.1);
        CU_ASSERT_TRUE(fabs(dev) <= 2.0 * DEG + 1e-12); /* the default */
        /* the pose is the prescription (0) plus the reported deviation */
        CU_ASSERT_DOUBLE_EQUAL(p.theta_rad, dev, 1e-12);
        released += dev != 0.0;
        worst_dev = fmax(worst_dev, fabs(dev));
    }
    CU_ASSERT_TRUE(released > 0);
    /* a released vertebra's fascicles sit at a bound: passive, or passive
     * plus 0.6 MPa PCSA */
    for (int i = 0; i < sm_result_muscle_count(r); i++) {
        sm_muscle_force mf;
        CU_ASSERT_EQUAL_FATAL(sm_result_muscle(r, i, &mf), SM_OK);
        for (int b = SM_BODY_L5; b <= SM_BODY_L1; b++) {
            double dev = 0.0;
            sm_result_rotation_deviation(r, (sm_body)b, &dev);
            if (dev == 0.0 || strcmp(mf.insertion, sm_body_name((sm_body)b)))
                continue;
            double pcsa = 0.0;
            int index = -1;
            CU_ASSERT_EQUAL(sm_muscles_find(mus, mf.name, &index), SM_OK);
            CU_ASSERT_EQUAL(sm_muscles_get(mus, index, &pcsa, NULL), SM_OK);
            int at_bound = fabs(mf.active_n) <= 1e-6 * (1.0 + mf.force_n)
                           || fabs(mf.active_n - 0.6e6 * pcsa)
                                  <= 1e-6 * mf.force_n;
            CU_ASSERT_TRUE(at_bound);
        }
    }
    sm_result_free(r);

    /* no tolerance: strict KD, the shortfall is an error */
    CU_ASSERT_EQUAL(sm_solver_set_rotation_tolerance(s, 0.0), SM_OK);
    r = (sm_result *)1;
    CU_ASSERT_EQUAL(sm_solve(s, lc, &r), SM_E_INFEASIBLE);
    CU_ASSERT_PTR_NULL(r);
    CU_ASSERT_PTR_NOT_NULL(strstr(sm_solver_errmsg(s), "exceeds the capacity"));

    /* a tolerance below the needed deviation: the message gives both */
    CU_ASSERT_EQUAL(sm_solver_set_rotation_tolerance(s, 0.5 * worst_dev),
                    SM_OK);
    CU_ASSERT_EQUAL(sm_solve(s, lc, &r), SM_E_INFEASIBLE);
    CU_ASSERT_TRUE(strstr(sm_solver_errmsg(s), "deg from the prescribed "
                                               "rotation")
                   || strstr(sm_solver_errmsg(s), "deg from its prescribed "
                                                  "angle"));
    CU_ASSERT_PTR_NOT_NULL(strstr(sm_solver_errmsg(s), "tolerance"));

    fixture_close(&f);
}

/* Table 5: the 65 deg lift with wrapping, with and without translational
 * DOF.  Rigid translation raises the compression at every level and the
 * L5-S1 shear by a larger fraction than the L5-S1 compression; the
 * reference compressions are within 15 % of the paper's. */
static void test_rigid_translation_table5_trends(void)
{
    static const double paper_reference_c[SM_LEVEL_COUNT] = {
        1398, 1804, 2182, 2592, 3116, 3247}; /* Table 5, T12-L1 ... L5-S1 */
    fixture f;
    fixture_open(&f);
    sm_loadcase *lc = f.lc;
    sm_solver *s = f.solver;
    CU_ASSERT_EQUAL_FATAL(sm_loadcase_set_trunk_flexion(lc, 65 * DEG), SM_OK);
    sm_disc_load ref[SM_LEVEL_COUNT], rigid[SM_LEVEL_COUNT];
    for (int pass = 0; pass < 2; pass++) {
        CU_ASSERT_EQUAL_FATAL(sm_solver_set_rigid_translation(s, pass), SM_OK);
        fixture_paper_hands(s, lc);
        sm_result *r = NULL;
        CU_ASSERT_EQUAL_FATAL(sm_solve(s, lc, &r), SM_OK);
        for (int l = 0; l < SM_LEVEL_COUNT; l++)
            CU_ASSERT_EQUAL(
                sm_result_disc(r, (sm_level)l, pass ? &rigid[l] : &ref[l]),
                SM_OK);
        sm_result_free(r);
    }
    for (int l = 0; l < SM_LEVEL_COUNT; l++) {
        CU_ASSERT_TRUE(fabs(ref[l].compression_n - paper_reference_c[l])
                       <= 0.15 * paper_reference_c[l]);
        CU_ASSERT_TRUE(rigid[l].compression_n > ref[l].compression_n);
    }
    int ls = SM_LEVEL_L5_S1;
    double dc = rigid[ls].compression_n / ref[ls].compression_n - 1.0;
    double ds = rigid[ls].shear_n / ref[ls].shear_n - 1.0;
    CU_ASSERT_TRUE(ref[ls].shear_n > 0.0);
    CU_ASSERT_TRUE(ds > dc);
    fixture_close(&f);
}

static void test_backends_agree(void)
{
    fixture f;
    setup(&f);
    sm_result *fast = NULL, *ipopt = NULL;
    CU_ASSERT_EQUAL_FATAL(sm_solve(f.solver, f.lc, &fast), SM_OK);
    CU_ASSERT_EQUAL(sm_solver_set_backend(f.solver, SM_BACKEND_IPOPT), SM_OK);
    CU_ASSERT_EQUAL_FATAL(sm_solve(f.solver, f.lc, &ipopt), SM_OK);
    double fmax = 0.0;
    for (int i = 0; i < sm_result_muscle_count(fast); i++) {
        sm_muscle_force a, b;
        sm_result_muscle(fast, i, &a);
        sm_result_muscle(ipopt, i, &b);
        fmax = fmax > a.force_n ? fmax : a.force_n;
    }
    for (int i = 0; i < sm_result_muscle_count(fast); i++) {
        sm_muscle_force a, b;
        sm_result_muscle(fast, i, &a);
        sm_result_muscle(ipopt, i, &b);
        CU_ASSERT_TRUE(fabs(a.force_n - b.force_n) <= 1e-4 * fmax);
    }
    sm_result_free(fast);
    sm_result_free(ipopt);
    teardown(&f);
}

/* D4: a vertebra released on a saturation that did not last is given back
 * to its muscles (undone); when it then saturates again it sits on its
 * capacity (shortfalls of tenths of a N m) and is released for good, ending
 * within the tolerance.  Before, these cases ended SM_E_INFEASIBLE with
 * "releasing its rotation does not hold" (found by a 0.1 deg scan at 60,
 * 120, 180, 240 and 300 N, 0-60 deg, on the default model with its 1.0 MPa
 * maximum stress; 8 such cases, 3 kept here); 12.5 deg with 180 N is the
 * defect report's own case on the earlier model. */
static void test_undone_release_saturating_again(void)
{
    fixture f;
    fixture_open(&f);
    const double cases[4][2] = {
        {4.9, 180.0}, {5.5, 180.0}, {6.2, 240.0}, {12.5, 180.0}};
    for (int k = 0; k < 4; k++) {
        CU_ASSERT_EQUAL_FATAL(
            sm_loadcase_set_trunk_flexion(f.lc, cases[k][0] * DEG), SM_OK);
        CU_ASSERT_EQUAL_FATAL(sm_loadcase_set_hand_load(f.lc, cases[k][1]),
                              SM_OK);
        sm_result *r = NULL;
        CU_ASSERT_EQUAL(sm_solve(f.solver, f.lc, &r), SM_OK);
        if (!r)
            continue;
        CU_ASSERT_TRUE(sm_result_converged(r));
        for (int b = SM_BODY_L5; b <= SM_BODY_T12; b++) {
            double dev = 1.0;
            CU_ASSERT_EQUAL(sm_result_rotation_deviation(r, (sm_body)b, &dev),
                            SM_OK);
            CU_ASSERT_TRUE(fabs(dev) <= 2.0 * DEG + 1e-12);
        }
        sm_result_free(r);
    }
    fixture_close(&f);
}

/* The paper's reference lift (46 deg, 180 N) in the three wrapping modes:
 * convergence and residuals, Table 2 within the acceptance bands, and the
 * model's own numbers as a golden regression (1e-6 relative).  The golden
 * compressions are those of the KD iteration converged to tolerances 1e-9
 * (the plain iteration and the Newton one of lib/kd_newton.c give the same
 * to 1e-6 N; re-taken for the default of 32 fascicles, docs/model.md
 * section 5.2), so the check is the default tolerances' distance from the
 * converged answer, not a particular iteration's path. */
typedef struct paper_case {
    sm_wrap_mode mode;
    double paper_c[SM_LEVEL_COUNT]; /* Table 2, compression, N */
    double paper_m[SM_LEVEL_COUNT]; /* Table 2, moment, N m */
    double paper_shear_l5s1;
    double golden_c[SM_LEVEL_COUNT];
} paper_case;

static const paper_case paper_cases[3] = {
    {SM_WRAP_STRAIGHT,
     {1679, 2186, 2606, 2971, 3250, 3308},
     {22, 28, 29, 25, 24, 27},
     726,
     {1822.956045, 2249.985149, 2510.838190, 2830.131095, 3028.875843,
      2988.115456}},
    {SM_WRAP_WRAP,
     {1287, 1540, 1824, 2202, 2592, 2751},
     {22, 27, 28, 23, 22, 27},
     829,
     {1421.352076, 1626.992553, 1821.447880, 2220.972574, 2659.071036,
      2716.374520}},
    {SM_WRAP_REDUCED,
     {1426, 1741, 2023, 2345, 2724, 2921},
     {22, 27, 28, 24, 23, 26},
     818,
     {1520.395388, 1759.935726, 1956.048177, 2357.686387, 2763.447720,
      2759.143831}},
};

static void test_paper_reference_case(void)
{
    fixture f;
    fixture_open(&f);
    sm_loadcase *lc = f.lc;
    sm_solver *s = f.solver;
    double wrap_c[SM_LEVEL_COUNT] = {0}, reduced_c[SM_LEVEL_COUNT] = {0},
           straight_c[SM_LEVEL_COUNT] = {0};
    for (int k = 0; k < 3; k++) {
        const paper_case *pc = &paper_cases[k];
        CU_ASSERT_EQUAL(sm_solver_set_wrap(s, pc->mode, 0.10), SM_OK);
        fixture_paper_hands(s, lc);
        sm_result *r = NULL;
        CU_ASSERT_EQUAL_FATAL(sm_solve(s, lc, &r), SM_OK);
        double rm, rf;
        sm_result_residual(r, &rm, &rf);
        CU_ASSERT_TRUE(rm <= 0.01);
        CU_ASSERT_TRUE(rf <= 0.1);
        for (int b = SM_BODY_L5; b <= SM_BODY_T12; b++) {
            double bm, bf;
            CU_ASSERT_EQUAL(sm_result_level_residual(r, (sm_body)b, &bm, &bf),
                            SM_OK);
            CU_ASSERT_TRUE(fabs(bm) <= 0.01 && fabs(bm) <= rm);
            CU_ASSERT_TRUE(bf <= 0.1);
        }
        for (int l = 0; l < SM_LEVEL_COUNT; l++) {
            sm_disc_load d;
            sm_result_disc(r, (sm_level)l, &d);
            CU_ASSERT_TRUE(fabs(d.compression_n - pc->paper_c[l])
                           <= 0.15 * pc->paper_c[l]);
            CU_ASSERT_TRUE(fabs(d.moment_nm - pc->paper_m[l]) <= 5.0);
            CU_ASSERT_DOUBLE_EQUAL(d.compression_n, pc->golden_c[l],
                                   1e-6 * pc->golden_c[l]);
            double *keep = pc->mode == SM_WRAP_WRAP      ? wrap_c
                           : pc->mode == SM_WRAP_REDUCED ? reduced_c
                                                         : straight_c;
            keep[l] = d.compression_n;
            if (l == SM_LEVEL_L5_S1)
                CU_ASSERT_TRUE(fabs(d.shear_n - pc->paper_shear_l5s1)
                               <= 0.20 * pc->paper_shear_l5s1);
        }
        sm_result_free(r);
    }
    for (int l = 0; l < SM_LEVEL_COUNT; l++) {
        CU_ASSERT_TRUE(wrap_c[l] < reduced_c[l]);
        CU_ASSERT_TRUE(reduced_c[l] < straight_c[l]);
    }
    fixture_close(&f);
}

/* kd_posture_excess (docs/model.md section 8) on departures dev[b] of
 * S1 (0), L5 ... T12: which rule a posture passes, at which body, signed,
 * against which bound.  A segment is named by its upper vertebra and bent
 * by its departure less the one below it; a vertebra relative to the
 * pelvis is held to 11.2 / 7.2 of the tolerance. */
static void test_posture_excess_names_segment_or_vertebra(void)
{
    const double tol = 7.2 * DEG;
    kd_posture_worst w;
    const double none[FRAME_NBODY] = {0.0};
    CU_ASSERT_EQUAL(kd_posture_excess(none, tol, &w), 0.0);
    CU_ASSERT_EQUAL(w.body, -1);
    /* the upright answer of tests/test_answers.c: T12 8.68 deg relative to
     * the pelvis, segments within 3.76 deg (L1-L2) */
    const double upright[FRAME_NBODY] = {0.0,          2.354 * DEG, 0.0,
                                         -0.114 * DEG, 1.972 * DEG, 5.737 * DEG,
                                         8.682 * DEG};
    double e = kd_posture_excess(upright, tol, &w);
    CU_ASSERT_EQUAL(w.body, SM_BODY_T12);
    CU_ASSERT_EQUAL(w.segment, 0);
    CU_ASSERT_DOUBLE_EQUAL(w.departure, 8.682 * DEG, 1e-15);
    CU_ASSERT_DOUBLE_EQUAL(w.bound, 11.2 * DEG, 1e-15);
    CU_ASSERT_DOUBLE_EQUAL(e, 8.682 / 11.2, 1e-12);
    /* L1 alone turned -10.83 deg: the L1-L2 segment bends -10.83 (and
     * T12-L1 +10.83, no more), within 11.2 relative to the pelvis */
    double l1[FRAME_NBODY] = {0.0};
    l1[SM_BODY_L1] = -10.83 * DEG;
    e = kd_posture_excess(l1, tol, &w);
    CU_ASSERT_EQUAL(w.body, SM_BODY_L1);
    CU_ASSERT_EQUAL(w.segment, 1);
    CU_ASSERT_DOUBLE_EQUAL(w.departure, -10.83 * DEG, 1e-15);
    CU_ASSERT_DOUBLE_EQUAL(w.bound, tol, 0.0);
    CU_ASSERT_DOUBLE_EQUAL(e, 10.83 / 7.2, 1e-12);
    /* L5 flexed 3 deg over a held L4: the L5-S1 segment, the lowest, bends
     * +3 and L4-L5 -3; the first of equal ones is named */
    double l5[FRAME_NBODY] = {0.0};
    l5[SM_BODY_L5] = 3.0 * DEG;
    e = kd_posture_excess(l5, tol, &w);
    CU_ASSERT_EQUAL(w.body, SM_BODY_L5);
    CU_ASSERT_EQUAL(w.segment, 1);
    CU_ASSERT_TRUE(w.departure > 0.0);
    CU_ASSERT_DOUBLE_EQUAL(e, 3.0 / 7.2, 1e-12);
}

static const cunit_test tests[] = {
    {"converges with small residuals", test_converges_with_small_residuals},
    {"load sharing KKT at every level", test_load_sharing_kkt},
    {"forward analysis reproduces the posture",
     test_forward_analysis_reproduces_posture},
    {"forward analysis, paper case", test_forward_analysis_paper_case},
    {"wrap: equal force on both sides", test_wrap_equal_force_both_sides},
    {"wrap: violation of a held contact set", test_wrap_violation_of_held_sets},
    {"wrap: path points placed from their offsets; the one consistent set",
     test_wrap_path_points_from_offsets},
    {"moment arm against hand geometry", test_moment_arm_hand_computed},
    {"infeasible load names the level; solver reusable",
     test_infeasible_names_level_and_solver_reusable},
    {"upright lift: released vertebrae, deviation reported",
     test_released_vertebrae_upright_lift},
    {"Table 5: rigid translation raises compression, L5-S1 shear more",
     test_rigid_translation_table5_trends},
    {"paper reference case: Table 2 bands and golden values",
     test_paper_reference_case},
    {"D4: an undone release that saturates again is released for good",
     test_undone_release_saturating_again},
    {"posture bound: the segment or vertebra, signed, and its bound",
     test_posture_excess_names_segment_or_vertebra},
};

/* Registered only in a build with the Ipopt backend. */
static const cunit_test ipopt_tests[] = {
    {"fast and Ipopt backends agree", test_backends_agree},
};

int main(void)
{
    return CUNIT_RUN_WITH_IPOPT("kd", NULL, NULL, tests, ipopt_tests);
}
