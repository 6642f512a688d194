/* What a result and a refusal tell an ergonomist (spinemech.h, "Answers"):
 * the largest posture departure, the strength demand, the failure codes
 * with their plain reason, level, demand and external moment (issue 21,
 * items 3, 5 and 6). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cunit_main.h"
#include "fixture.h"

#define DEG (3.14159265358979323846 / 180.0)

/* Solves @p f's load case; returns the result or NULL (status in *st). */
static sm_result *solve(fixture *f, sm_status *st)
{
    sm_result *r = NULL;
    *st = sm_solve(f->solver, f->lc, &r);
    return r;
}

/* Upright, the load held far in front: releases L1-L3 today (their
 * fascicles give no flexion), answered with a departure from the posture. */
static void set_reach(fixture *f, double load_n, double distance_m)
{
    CU_ASSERT_EQUAL(sm_loadcase_set_trunk_flexion(f->lc, 0.0), SM_OK);
    CU_ASSERT_EQUAL(sm_loadcase_set_hand_load(f->lc, load_n), SM_OK);
    CU_ASSERT_EQUAL(sm_loadcase_set_hand_distance(f->lc, distance_m), SM_OK);
}

static void test_posture_departure_is_the_largest_deviation(void)
{
    fixture f;
    fixture_open(&f);
    const double distances[] = {0.0, 0.3, 0.45};
    for (int k = 0; k < 3; k++) {
        set_reach(&f, 100.0, distances[k]);
        sm_status st;
        sm_result *r = solve(&f, &st);
        CU_ASSERT_EQUAL_FATAL(st, SM_OK);
        double worst = 0.0;
        int worst_body = SM_BODY_S1;
        for (int b = SM_BODY_L5; b < SM_BODY_COUNT; b++) {
            double dev = 0.0;
            CU_ASSERT_EQUAL(sm_result_rotation_deviation(r, (sm_body)b, &dev),
                            SM_OK);
            if (fabs(dev) > fabs(worst)) {
                worst = dev;
                worst_body = b;
            }
        }
        double rad = NAN;
        sm_body body = SM_BODY_T12;
        CU_ASSERT_EQUAL(sm_result_posture_departure(r, &rad, &body), SM_OK);
        CU_ASSERT_EQUAL(rad, worst);
        CU_ASSERT_EQUAL((int)body, worst_body);
        CU_ASSERT_EQUAL(sm_result_posture_departure(r, NULL, NULL), SM_OK);
        sm_result_free(r);
    }
    CU_ASSERT_EQUAL(sm_result_posture_departure(NULL, NULL, NULL),
                    SM_E_INVALID);
    fixture_close(&f);
}

static void test_no_departure_names_the_sacrum(void)
{
    fixture f;
    fixture_open(&f); /* the paper's 46 deg lift: nothing released */
    sm_status st;
    sm_result *r = solve(&f, &st);
    CU_ASSERT_EQUAL_FATAL(st, SM_OK);
    double rad = 1.0;
    sm_body body = SM_BODY_T12;
    CU_ASSERT_EQUAL(sm_result_posture_departure(r, &rad, &body), SM_OK);
    CU_ASSERT_EQUAL(rad, 0.0);
    CU_ASSERT_EQUAL(body, SM_BODY_S1);
    sm_result_free(r);
    fixture_close(&f);
}

/* The largest demand and its body agree with the per-level getter; every
 * level lies within 0 ... 1. */
static void check_demand_consistent(const sm_result *r)
{
    double largest = -1.0;
    int largest_body = -1;
    for (int b = 0; b < SM_BODY_COUNT; b++) {
        double d = NAN, dev = 0.0;
        CU_ASSERT_EQUAL(sm_result_level_strength_demand(r, (sm_body)b, &d),
                        SM_OK);
        CU_ASSERT_TRUE(d >= 0.0 && d <= 1.0);
        CU_ASSERT_EQUAL(sm_result_rotation_deviation(r, (sm_body)b, &dev),
                        SM_OK);
        if (d > largest) {
            largest = d;
            largest_body = b;
        }
    }
    double fraction = NAN;
    sm_body body = SM_BODY_T12;
    CU_ASSERT_EQUAL(sm_result_strength_demand(r, &fraction, &body), SM_OK);
    CU_ASSERT_EQUAL(fraction, largest);
    CU_ASSERT_EQUAL((int)body, largest_body);
    CU_ASSERT_EQUAL(sm_result_level_strength_demand(r, SM_BODY_S1, &fraction),
                    SM_OK);
    CU_ASSERT_EQUAL(fraction, 0.0);
}

static double largest_demand(fixture *f)
{
    sm_status st;
    sm_result *r = solve(f, &st);
    CU_ASSERT_EQUAL_FATAL(st, SM_OK);
    check_demand_consistent(r);
    double d = NAN;
    CU_ASSERT_EQUAL(sm_result_strength_demand(r, &d, NULL), SM_OK);
    sm_result_free(r);
    return d;
}

/* More load needs more of the same capacity; more capacity (a higher
 * maximum stress) leaves less of it used. */
static void test_strength_demand_follows_load_and_capacity(void)
{
    fixture f;
    fixture_open(&f);
    CU_ASSERT_EQUAL(sm_loadcase_set_hand_load(f.lc, 0.0), SM_OK);
    double unloaded = largest_demand(&f);
    CU_ASSERT_EQUAL(sm_loadcase_set_hand_load(f.lc, 180.0), SM_OK);
    double loaded = largest_demand(&f);
    CU_ASSERT_TRUE(unloaded > 0.0);
    CU_ASSERT_TRUE(loaded > unloaded);
    CU_ASSERT_TRUE(loaded < 1.0);
    CU_ASSERT_EQUAL(sm_solver_set_max_stress(f.solver, 2.0e6), SM_OK);
    double stronger = largest_demand(&f);
    CU_ASSERT_TRUE(stronger < loaded);
    double d = 0.0;
    CU_ASSERT_EQUAL(sm_result_strength_demand(NULL, &d, NULL), SM_E_INVALID);
    CU_ASSERT_EQUAL(sm_result_level_strength_demand(NULL, SM_BODY_L5, &d),
                    SM_E_INVALID);
    fixture_close(&f);
}

/* Of a few tasks held out in front, at least one is answered with a
 * released vertebra (today all: L1-L3, which lack a flexion that none of
 * their fascicles gives). Such a level is not a strength limit: its
 * extensors sit at their lower bound and it reads below 1 (it read 1, 100 %
 * of the back muscles' capacity, for an upright lift of 100 N). */
static void test_released_levels_are_at_capacity(void)
{
    fixture f;
    fixture_open(&f);
    const double loads[] = {100.0, 180.0}, distances[] = {0.45, 0.55};
    int released = 0;
    for (int k = 0; k < 4; k++) {
        set_reach(&f, loads[k / 2], distances[k % 2]);
        sm_status st;
        sm_result *r = solve(&f, &st);
        if (st != SM_OK)
            continue;
        check_demand_consistent(r);
        double rad = 0.0;
        CU_ASSERT_EQUAL(sm_result_posture_departure(r, &rad, NULL), SM_OK);
        released += rad != 0.0;
        double dev = 0.0, d = NAN;
        CU_ASSERT_EQUAL(sm_result_rotation_deviation(r, SM_BODY_L2, &dev),
                        SM_OK);
        CU_ASSERT_EQUAL(sm_result_level_strength_demand(r, SM_BODY_L2, &d),
                        SM_OK);
        if (dev < 0.0) /* L2 released: it lacked flexion */
            CU_ASSERT_TRUE(d < 0.5);
        sm_result_free(r);
    }
    CU_ASSERT_TRUE(released > 0);
    fixture_close(&f);
}

/* A task far beyond any strength: 1000 N held 600 mm in front, upright. */
static sm_status solve_overload(fixture *f)
{
    set_reach(f, 1000.0, 0.6);
    sm_result *r = (sm_result *)1;
    sm_status st = sm_solve(f->solver, f->lc, &r);
    CU_ASSERT_PTR_NULL(r);
    return st;
}

/* What every refusal of strength carries: a level with a demand above
 * 100 % (infinite where its fascicles give none of the way it lacked), the
 * plain reason first in the message, then the detail, and the external
 * moment at L5-S1, at least the hand load's own moment. */
static void check_refusal(const sm_solver *s)
{
    sm_body body = SM_BODY_S1;
    double demand = 0.0, external = 0.0;
    CU_ASSERT_EQUAL(sm_solver_failure_level(s, &body, &demand), SM_OK);
    CU_ASSERT_TRUE(body >= SM_BODY_L5 && body <= SM_BODY_T12);
    CU_ASSERT_TRUE(demand > 1.0);
    const char *verdict = isfinite(demand) ? "beyond this subject's strength"
                                           : "cannot be held in this posture";
    CU_ASSERT_EQUAL(sm_solver_failure_external_moment(s, &external), SM_OK);
    CU_ASSERT_TRUE(external > 1000.0 * 0.6 * 0.99);
    const char *reason = sm_solver_failure_reason(s);
    CU_ASSERT_TRUE(strlen(reason) > 20);
    CU_ASSERT_EQUAL(strncmp(sm_solver_errmsg(s), reason, strlen(reason)), 0);
    CU_ASSERT_PTR_NOT_NULL(strstr(reason, verdict));
    CU_ASSERT_PTR_NOT_NULL(strstr(sm_solver_errmsg(s), "net external moment"));
    CU_ASSERT_PTR_NOT_NULL(strstr(sm_solver_errmsg(s), "; detail: "));
}

static void test_refusal_beyond_strength(void)
{
    fixture f;
    fixture_open(&f);
    /* no posture adaptation allowed: a shortfall is a refusal of strength */
    CU_ASSERT_EQUAL(sm_solver_set_rotation_tolerance(f.solver, 0.0), SM_OK);
    CU_ASSERT_EQUAL(solve_overload(&f), SM_E_INFEASIBLE);
    CU_ASSERT_EQUAL(sm_solver_failure_code(f.solver),
                    SM_FAILURE_BEYOND_STRENGTH);
    check_refusal(f.solver);
    /* the same solver answers the next task, and forgets the failure */
    sm_bounds tolerance;
    CU_ASSERT_EQUAL(sm_param_bounds(SM_PARAM_ROTATION_TOLERANCE, &tolerance),
                    SM_OK);
    CU_ASSERT_EQUAL(sm_solver_set_rotation_tolerance(f.solver, tolerance.def),
                    SM_OK);
    CU_ASSERT_EQUAL(sm_loadcase_set_hand_load(f.lc, 0.0), SM_OK);
    sm_status st;
    sm_result *r = solve(&f, &st);
    CU_ASSERT_EQUAL(st, SM_OK);
    sm_result_free(r);
    CU_ASSERT_EQUAL(sm_solver_failure_code(f.solver), SM_FAILURE_NONE);
    CU_ASSERT_STRING_EQUAL(sm_solver_failure_reason(f.solver), "");
    double x = 0.0;
    CU_ASSERT_EQUAL(sm_solver_failure_level(f.solver, NULL, &x), SM_E_INVALID);
    CU_ASSERT_EQUAL(sm_solver_failure_external_moment(f.solver, &x),
                    SM_E_INVALID);
    fixture_close(&f);
}

static void test_refusal_posture_bound(void)
{
    fixture f;
    fixture_open(&f);
    /* a bound of 0.01 deg: any release the overload needs goes beyond it */
    CU_ASSERT_EQUAL(sm_solver_set_rotation_tolerance(f.solver, 0.01 * DEG),
                    SM_OK);
    CU_ASSERT_EQUAL(solve_overload(&f), SM_E_INFEASIBLE);
    CU_ASSERT_EQUAL(sm_solver_failure_code(f.solver), SM_FAILURE_POSTURE_BOUND);
    check_refusal(f.solver);
    CU_ASSERT_PTR_NOT_NULL(
        strstr(sm_solver_failure_reason(f.solver), "0.0 deg bound"));
    fixture_close(&f);
}

/* The posture bound is on segments and on each vertebra relative to the
 * pelvis (docs/model.md section 8).  Upright with 300 N held 600 mm in
 * front (187 N m at L5-S1, within the reference man's 200 N m) the
 * released thorax ends 8.7 deg flexed relative to the pelvis, beyond 7.2,
 * with no segment more than 3.8 deg from its prescribed angle: answered
 * since the bound was put on segments (refused as T12 8.68 deg before). */
static void test_posture_bound_is_on_segments(void)
{
    fixture f;
    fixture_open(&f);
    sm_solver_def def;
    CU_ASSERT_EQUAL_FATAL(sm_solver_get_def(f.solver, &def), SM_OK);
    set_reach(&f, 300.0, 0.6);
    sm_status st;
    sm_result *r = solve(&f, &st);
    CU_ASSERT_EQUAL_FATAL(st, SM_OK);
    double t12 = 0.0, worst_segment = 0.0, below = 0.0;
    for (int b = SM_BODY_L5; b <= SM_BODY_T12; b++) {
        double dev = 0.0;
        CU_ASSERT_EQUAL(sm_result_rotation_deviation(r, (sm_body)b, &dev),
                        SM_OK);
        worst_segment = fmax(worst_segment, fabs(dev - below));
        below = dev;
        t12 = dev;
    }
    CU_ASSERT_TRUE(fabs(t12) > def.rotation_tolerance_rad);
    CU_ASSERT_TRUE(worst_segment <= def.rotation_tolerance_rad);
    CU_ASSERT_TRUE(posture_within_bound(r, def.rotation_tolerance_rad));
    double departure = 0.0;
    sm_body at = SM_BODY_S1;
    CU_ASSERT_EQUAL(sm_result_posture_departure(r, &departure, &at), SM_OK);
    CU_ASSERT_EQUAL(at, SM_BODY_T12);
    CU_ASSERT_DOUBLE_EQUAL(departure, t12, 0.0);
    sm_result_free(r);
    fixture_close(&f);
}

/* Which vertebrae a run releases depends on its path: a 100 kg, 190 cm
 * man at 15 deg holding 300 N 600 mm in front (230 N m at L5-S1, within
 * his 270 N m) was refused at T12, 100.2 % of the thorax's extensors, by a
 * cold run whose released thorax then turned away, while 295 N is
 * answered with T12 at 76 %.  The load steps of kd_solve answer it. */
static void test_refusal_retried_in_load_steps(void)
{
    fixture f;
    fixture_open(&f);
    CU_ASSERT_EQUAL(sm_loadcase_set_subject(f.lc, 100.0, 1.90, SM_SEX_MALE),
                    SM_OK);
    CU_ASSERT_EQUAL(sm_loadcase_set_trunk_flexion(f.lc, 15.0 * DEG), SM_OK);
    CU_ASSERT_EQUAL(sm_loadcase_set_hand_load(f.lc, 300.0), SM_OK);
    CU_ASSERT_EQUAL(sm_loadcase_set_hand_distance(f.lc, 0.6), SM_OK);
    sm_solver_def def;
    CU_ASSERT_EQUAL_FATAL(sm_solver_get_def(f.solver, &def), SM_OK);
    sm_status st;
    sm_result *r = solve(&f, &st);
    CU_ASSERT_EQUAL_FATAL(st, SM_OK);
    CU_ASSERT_TRUE(sm_result_converged(r));
    CU_ASSERT_TRUE(posture_within_bound(r, def.rotation_tolerance_rad));
    double demand = NAN, t12 = NAN;
    CU_ASSERT_EQUAL(sm_result_strength_demand(r, &demand, NULL), SM_OK);
    CU_ASSERT_TRUE(demand <= 1.0);
    CU_ASSERT_EQUAL(sm_result_level_strength_demand(r, SM_BODY_T12, &t12),
                    SM_OK);
    CU_ASSERT_TRUE(t12 < 0.9); /* the thorax's extensors are not the limit */
    double moment = NAN;
    CU_ASSERT_EQUAL(sm_result_external_moment(r, SM_LEVEL_L5_S1, &moment),
                    SM_OK);
    CU_ASSERT_TRUE(moment < 270.0);
    sm_result_free(r);
    fixture_close(&f);
}

/* Solves @p f's load case at trunk flexion @p trunk_deg with @p load_n in
 * the hands (hanging, or @p distance_m in front); returns the status. */
static sm_status solve_task(fixture *f, double trunk_deg, double load_n,
                            double distance_m, sm_result **r)
{
    CU_ASSERT_EQUAL(sm_loadcase_set_trunk_flexion(f->lc, trunk_deg * DEG),
                    SM_OK);
    CU_ASSERT_EQUAL(sm_loadcase_set_hand_load(f->lc, load_n), SM_OK);
    CU_ASSERT_EQUAL(sm_loadcase_set_hand_distance(f->lc, distance_m), SM_OK);
    *r = NULL;
    return sm_solve(f->solver, f->lc, r);
}

/* The load steps of a refusal leave the warm start alone: the next task
 * starts from the solver's last converged analysis, the one before the
 * refusal (spinemech.h, sm_solver_set_warm_start), as without the refusal
 * in between.  With 5 deg warm starts (Python sweep's default), 30 deg
 * with 100 N hanging, then 15 deg with 600 N at 500 mm (refused after its
 * load steps), then 32 deg with 100 N: the last is the answer it has
 * right after the first, bit for bit (it was started cold, 5 iterations
 * instead of 4 and L5-S1 compression 1.3e-4 N off, when the steps left
 * their own answers as the stored start and then dropped it). */
static void test_refusal_keeps_the_warm_start(void)
{
    fixture f[2];
    sm_result *last[2] = {NULL, NULL};
    for (int k = 0; k < 2; k++) {
        fixture_open(&f[k]);
        CU_ASSERT_EQUAL(sm_solver_set_warm_start(f[k].solver, 5.0 * DEG),
                        SM_OK);
        sm_result *r = NULL;
        CU_ASSERT_EQUAL(solve_task(&f[k], 30.0, 100.0, 0.0, &r), SM_OK);
        sm_result_free(r);
        if (k == 1) {
            CU_ASSERT_EQUAL(solve_task(&f[k], 15.0, 600.0, 0.5, &r),
                            SM_E_INFEASIBLE);
            sm_result_free(r);
        }
        CU_ASSERT_EQUAL_FATAL(solve_task(&f[k], 32.0, 100.0, 0.0, &last[k]),
                              SM_OK);
    }
    CU_ASSERT_EQUAL(sm_result_iterations(last[1]),
                    sm_result_iterations(last[0]));
    int same = 1;
    for (int i = 0; i < sm_muscles_count(f[0].muscles); i++) {
        sm_muscle_force m[2];
        for (int k = 0; k < 2; k++)
            CU_ASSERT_EQUAL(sm_result_muscle(last[k], i, &m[k]), SM_OK);
        same &= m[0].force_n == m[1].force_n;
    }
    CU_ASSERT_TRUE(same);
    sm_disc_load d[2];
    for (int k = 0; k < 2; k++) {
        CU_ASSERT_EQUAL(sm_result_disc(last[k], SM_LEVEL_L5_S1, &d[k]), SM_OK);
        sm_result_free(last[k]);
        fixture_close(&f[k]);
    }
    CU_ASSERT_EQUAL(d[1].compression_n, d[0].compression_n);
}

/* When the load steps fail too, the refusal is the first run's, message and
 * record (docs/model.md 8): 15 deg with 600 N held 500 mm in front is
 * refused at T12, 172 % of the thorax's extensors, the released thorax
 * -27.8 deg from its prescribed rotation relative to the pelvis against
 * 11.2 deg; the runs of the steps end elsewhere (the last of them at L1,
 * 175 %, -21.7 deg), and nothing else asserts which refusal stands. */
static void test_refusal_after_the_steps_is_the_first_runs(void)
{
    fixture f;
    fixture_open(&f);
    sm_result *r = NULL;
    CU_ASSERT_EQUAL(solve_task(&f, 15.0, 600.0, 0.5, &r), SM_E_INFEASIBLE);
    sm_result_free(r);
    CU_ASSERT_EQUAL(sm_solver_failure_code(f.solver), SM_FAILURE_POSTURE_BOUND);
    sm_body body = SM_BODY_S1, turned = SM_BODY_S1;
    double demand = NAN, departure = NAN, bound = NAN;
    CU_ASSERT_EQUAL(sm_solver_failure_level(f.solver, &body, &demand), SM_OK);
    CU_ASSERT_EQUAL(body, SM_BODY_T12);
    CU_ASSERT_DOUBLE_EQUAL(demand, 1.72, 0.005);
    CU_ASSERT_EQUAL(
        sm_solver_failure_posture(f.solver, &departure, &bound, &turned),
        SM_OK);
    CU_ASSERT_EQUAL(turned, SM_BODY_T12);
    CU_ASSERT_DOUBLE_EQUAL(departure / DEG, -27.82, 0.05);
    CU_ASSERT_DOUBLE_EQUAL(bound / DEG, 11.2, 1e-9);
    CU_ASSERT_PTR_NOT_NULL(
        strstr(sm_solver_errmsg(f.solver), "detail: T12: required moment"));
    fixture_close(&f);
}

/* A refusal reports the task's moment in its prescribed posture, not that
 * of the configuration the iteration gave up in: without releases (strict
 * KD, which ends this one saturated at the iteration cap: no_convergence)
 * and after releasing vertebrae that turned the thorax 27.8 deg
 * (posture_bound), the same task reports the same moment. */
static void test_refusal_moment_is_the_tasks(void)
{
    fixture f;
    fixture_open(&f);
    CU_ASSERT_EQUAL(sm_loadcase_set_trunk_flexion(f.lc, 15.0 * DEG), SM_OK);
    CU_ASSERT_EQUAL(sm_loadcase_set_hand_load(f.lc, 600.0), SM_OK);
    CU_ASSERT_EQUAL(sm_loadcase_set_hand_distance(f.lc, 0.5), SM_OK);
    double moment[2] = {NAN, NAN};
    const double tolerance[2] = {0.0, 7.2 * DEG};
    for (int k = 0; k < 2; k++) {
        CU_ASSERT_EQUAL(
            sm_solver_set_rotation_tolerance(f.solver, tolerance[k]), SM_OK);
        sm_status st;
        sm_result *r = solve(&f, &st);
        CU_ASSERT_NOT_EQUAL(st, SM_OK);
        sm_result_free(r);
        CU_ASSERT_EQUAL(sm_solver_failure_external_moment(f.solver, &moment[k]),
                        SM_OK);
    }
    CU_ASSERT_EQUAL(sm_solver_failure_code(f.solver), SM_FAILURE_POSTURE_BOUND);
    /* 600 N at 500 mm is 300 N m; the upper body's flexion moment adds */
    CU_ASSERT_TRUE(moment[0] > 300.0);
    CU_ASSERT_DOUBLE_EQUAL(moment[0], moment[1], 1e-9);
    fixture_close(&f);
}

/* What every refusal on a level carries (issue 21's done-when: its
 * level, the demand in %, the external moment, an error_code), also where
 * the level's fascicles give none of the way it lacked: a finite strength
 * demand (that of the muscles that carry the task, 0 ... 1, or the refused
 * level's required over capacity, > 1), named in the plain reason, and for
 * posture_bound the departure it needed beyond the bound. */
static int check_refusal_fields(const sm_solver *s, double bound_rad,
                                double load_moment)
{
    sm_failure_code code = sm_solver_failure_code(s);
    CU_ASSERT_TRUE(code == SM_FAILURE_BEYOND_STRENGTH
                   || code == SM_FAILURE_POSTURE_BOUND);
    sm_body level = SM_BODY_S1, at = SM_BODY_S1;
    double there = NAN, demand = NAN, external = NAN;
    CU_ASSERT_EQUAL_FATAL(sm_solver_failure_level(s, &level, &there), SM_OK);
    CU_ASSERT_EQUAL_FATAL(sm_solver_failure_strength_demand(s, &demand, &at),
                          SM_OK);
    CU_ASSERT_TRUE(isfinite(demand) && demand > 0.0);
    CU_ASSERT_TRUE(at >= SM_BODY_L5 && at <= SM_BODY_T12);
    if (isfinite(there)) { /* the level's fascicles give that way */
        CU_ASSERT_EQUAL(demand, there);
        CU_ASSERT_EQUAL(at, level);
    } else {
        CU_ASSERT_TRUE(demand <= 1.0 + 1e-9);
    }
    CU_ASSERT_EQUAL(sm_solver_failure_external_moment(s, &external), SM_OK);
    /* the task's moment in its prescribed posture, whatever configuration
     * the refusal reached (15 deg, 600 N at 500 mm: 334.5 N m, where the
     * configuration the iteration gave up in had 285.1 N m); the upper
     * body's share is flexion at these postures */
    CU_ASSERT_TRUE(isfinite(external) && external > load_moment);
    const char *reason = sm_solver_failure_reason(s);
    char percent[16];
    snprintf(percent, sizeof percent, " %.0f %% ", 100.0 * demand);
    CU_ASSERT_PTR_NOT_NULL(strstr(reason, percent));
    CU_ASSERT_EQUAL(strncmp(sm_solver_errmsg(s), reason, strlen(reason)), 0);
    double departure = NAN, bound = NAN;
    sm_body turned = SM_BODY_S1;
    sm_status posture = sm_solver_failure_posture(s, &departure, &bound,
                                                  &turned);
    if (code == SM_FAILURE_POSTURE_BOUND) {
        CU_ASSERT_EQUAL(posture, SM_OK);
        CU_ASSERT_EQUAL(turned, level);
        /* a segment's bound, or a vertebra's relative to the pelvis */
        CU_ASSERT_TRUE(fabs(bound - bound_rad) <= 1e-15
                       || fabs(bound - bound_rad * POSTURE_LORDOSIS_PER_SEGMENT)
                              <= 1e-15);
        CU_ASSERT_TRUE(fabs(departure) > bound);
        if (!isfinite(there)) { /* the posture first, then the muscles */
            CU_ASSERT_TRUE(
                strncmp(reason, "the spine would have to turn ", 29) == 0
                || strncmp(reason, "the spine would have to bend the ", 33)
                       == 0);
            CU_ASSERT_TRUE(departure < 0.0); /* short of flexion: extends */
        }
    } else {
        CU_ASSERT_EQUAL(posture, SM_E_INVALID);
    }
    return !isfinite(there);
}

/* Upright with the load held out, L1-L3 lack a flexion no fascicle
 * inserted there gives: their required moment over capacity is infinite
 * (39 of the 72 refusals of issue 21's reference grid), which every output
 * printed as null.  With a bound of 0.5 deg any such release passes it;
 * issue 21's own example (200 N at 600 mm) at the default bound; the
 * overload of solve_overload. */
static void test_every_refusal_has_a_finite_demand(void)
{
    fixture f;
    fixture_open(&f);
    sm_bounds tolerance;
    CU_ASSERT_EQUAL(sm_param_bounds(SM_PARAM_ROTATION_TOLERANCE, &tolerance),
                    SM_OK);
    static const struct {
        double bound_deg, load, distance;
    } tasks[] = {{0.5, 60.0, 0.40},
                 {0.5, 100.0, 0.45},
                 {1.0, 150.0, 0.30},
                 {-1.0, 200.0, 0.6},
                 {-1.0, 1000.0, 0.6}};
    int refused = 0, without_direction = 0;
    for (size_t k = 0; k < sizeof tasks / sizeof tasks[0]; k++) {
        double bound = tasks[k].bound_deg < 0.0 ? tolerance.def
                                                : tasks[k].bound_deg * DEG;
        CU_ASSERT_EQUAL(sm_solver_set_rotation_tolerance(f.solver, bound),
                        SM_OK);
        set_reach(&f, tasks[k].load, tasks[k].distance);
        sm_status st;
        sm_result *r = solve(&f, &st);
        sm_result_free(r);
        if (st != SM_E_INFEASIBLE)
            continue;
        refused++;
        without_direction += check_refusal_fields(
            f.solver, bound, tasks[k].load * tasks[k].distance);
    }
    CU_ASSERT_TRUE(refused >= 3);
    /* the case this test is for; if a model change gives L1-L3 a flexion
     * source, pick tasks that still refuse on a direction no fascicle gives */
    CU_ASSERT_TRUE(without_direction >= 2);
    fixture_close(&f);
}

/* The corner of issue 21's reference grid where it refuses (trunk 0-45
 * deg, 250-400 N held 500-600 mm in front) and beyond: each refusal names
 * its level, a finite demand, the external moment and its code, whatever
 * the level lacked (check_refusal_fields). */
static void test_refusals_of_the_grid_corner(void)
{
    fixture f;
    fixture_open(&f);
    static const double trunk_deg[] = {0.0, 5.0, 15.0, 30.0, 45.0};
    static const double loads[] = {250.0, 300.0, 400.0, 600.0};
    sm_bounds tolerance;
    CU_ASSERT_EQUAL(sm_param_bounds(SM_PARAM_ROTATION_TOLERANCE, &tolerance),
                    SM_OK);
    int refused = 0;
    for (int t = 0; t < 5; t++)
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 2; j++) {
                double distance = 0.5 + 0.1 * j;
                CU_ASSERT_EQUAL(
                    sm_loadcase_set_trunk_flexion(f.lc, trunk_deg[t] * DEG),
                    SM_OK);
                CU_ASSERT_EQUAL(sm_loadcase_set_hand_load(f.lc, loads[i]),
                                SM_OK);
                CU_ASSERT_EQUAL(sm_loadcase_set_hand_distance(f.lc, distance),
                                SM_OK);
                sm_status st;
                sm_result *r = solve(&f, &st);
                sm_result_free(r);
                CU_ASSERT_TRUE(st == SM_OK || st == SM_E_INFEASIBLE);
                if (st != SM_E_INFEASIBLE)
                    continue;
                refused++;
                check_refusal_fields(f.solver, tolerance.def,
                                     loads[i] * distance);
            }
    printf("\n  grid corner: %d of 40 refused, each with its fields\n",
           refused);
    CU_ASSERT_TRUE(refused >= 10); /* 600 N at 500-600 mm: beyond strength */
    fixture_close(&f);
}

static void test_no_convergence_code(void)
{
    fixture f;
    fixture_open(&f);
    CU_ASSERT_EQUAL(sm_solver_set_tolerance(f.solver, 1e-12, 1e-12, 1), SM_OK);
    sm_status st;
    sm_result *r = solve(&f, &st);
    CU_ASSERT_EQUAL(st, SM_E_NOCONVERGE);
    CU_ASSERT_PTR_NULL(r);
    CU_ASSERT_EQUAL(sm_solver_failure_code(f.solver),
                    SM_FAILURE_NO_CONVERGENCE);
    CU_ASSERT_PTR_NOT_NULL(
        strstr(sm_solver_failure_reason(f.solver), "no convergence"));
    double x = 0.0;
    CU_ASSERT_EQUAL(sm_solver_failure_level(f.solver, NULL, &x), SM_E_INVALID);
    CU_ASSERT_EQUAL(sm_solver_failure_external_moment(f.solver, &x), SM_OK);
    fixture_close(&f);
}

/* A comparator's failure after the KD answered names no level: the KD's
 * notes of saturations it recovered from are no refusal (the property test
 * found "the task needs 168 % of the trunk flexors' capacity at L4" on an
 * EMG gain that came out negative). */
static void test_comparator_failure_names_no_level(void)
{
    fixture f;
    fixture_open(&f);
    CU_ASSERT_EQUAL(sm_loadcase_set_trunk_flexion(f.lc, -26.48 * DEG), SM_OK);
    CU_ASSERT_EQUAL(sm_loadcase_set_hand_load(f.lc, 298.79), SM_OK);
    CU_ASSERT_EQUAL(sm_loadcase_set_emg(f.lc, "RA", 0.129), SM_OK);
    CU_ASSERT_EQUAL(sm_loadcase_set_emg(f.lc, "EO", 0.129), SM_OK);
    CU_ASSERT_EQUAL(sm_loadcase_set_emg(f.lc, "IO", 0.129), SM_OK);
    CU_ASSERT_EQUAL(sm_solver_set_rigid_translation(f.solver, 1), SM_OK);
    CU_ASSERT_EQUAL(
        sm_solver_set_method(f.solver, SM_METHOD_EMG, SM_LEVEL_L5_S1), SM_OK);
    sm_status st;
    sm_result *r = solve(&f, &st);
    sm_result_free(r);
    if (st != SM_OK && strstr(sm_solver_errmsg(f.solver), "EMG-assisted")) {
        double x = 0.0;
        CU_ASSERT_EQUAL(sm_solver_failure_level(f.solver, NULL, &x),
                        SM_E_INVALID);
        CU_ASSERT_STRING_EQUAL(sm_solver_failure_reason(f.solver), "");
        CU_ASSERT_EQUAL(sm_solver_failure_external_moment(f.solver, &x), SM_OK);
    }
    fixture_close(&f);
}

static void test_setter_failure_code(void)
{
    fixture f;
    fixture_open(&f);
    CU_ASSERT_EQUAL(sm_solver_failure_code(f.solver), SM_FAILURE_NONE);
    CU_ASSERT_EQUAL(sm_solver_set_max_stress(f.solver, -1.0), SM_E_INVALID);
    CU_ASSERT_EQUAL(sm_solver_failure_code(f.solver), SM_FAILURE_INVALID_INPUT);
    CU_ASSERT_STRING_EQUAL(sm_solver_failure_reason(f.solver), "");
    CU_ASSERT_EQUAL(sm_solver_set_max_stress(f.solver, 1.0e6), SM_OK);
    CU_ASSERT_EQUAL(sm_solver_failure_code(f.solver), SM_FAILURE_NONE);
    CU_ASSERT_EQUAL(sm_solver_failure_code(NULL), SM_FAILURE_INVALID_INPUT);
    CU_ASSERT_STRING_EQUAL(sm_solver_failure_reason(NULL), "");
    fixture_close(&f);
}

static void test_failure_code_names(void)
{
    static const char *const names[SM_FAILURE_CODE_COUNT] = {
        "none",           "invalid_input",  "out_of_memory", "beyond_strength",
        "posture_bound",  "no_convergence", "io_error",      "parse_error",
        "backend_failure"};
    for (int c = 0; c < SM_FAILURE_CODE_COUNT; c++)
        CU_ASSERT_STRING_EQUAL(sm_failure_code_name((sm_failure_code)c),
                               names[c]);
    CU_ASSERT_PTR_NULL(sm_failure_code_name(SM_FAILURE_CODE_COUNT));
    CU_ASSERT_PTR_NULL(sm_failure_code_name((sm_failure_code)-1));
    CU_ASSERT_EQUAL(sm_failure_code_of_status(SM_OK), SM_FAILURE_NONE);
    CU_ASSERT_EQUAL(sm_failure_code_of_status(SM_E_INVALID),
                    SM_FAILURE_INVALID_INPUT);
    CU_ASSERT_EQUAL(sm_failure_code_of_status(SM_E_NOMEM),
                    SM_FAILURE_OUT_OF_MEMORY);
    CU_ASSERT_EQUAL(sm_failure_code_of_status(SM_E_INFEASIBLE),
                    SM_FAILURE_BEYOND_STRENGTH);
    CU_ASSERT_EQUAL(sm_failure_code_of_status(SM_E_NOCONVERGE),
                    SM_FAILURE_NO_CONVERGENCE);
    CU_ASSERT_EQUAL(sm_failure_code_of_status(SM_E_IO), SM_FAILURE_IO);
    CU_ASSERT_EQUAL(sm_failure_code_of_status(SM_E_PARSE), SM_FAILURE_PARSE);
    CU_ASSERT_EQUAL(sm_failure_code_of_status(SM_E_BACKEND),
                    SM_FAILURE_BACKEND);
    CU_ASSERT_EQUAL(sm_failure_code_of_status((sm_status)99),
                    SM_FAILURE_INVALID_INPUT);
}

int main(void)
{
    static const cunit_test tests[] = {
        {"posture departure: the largest deviation",
         test_posture_departure_is_the_largest_deviation},
        {"no departure names the sacrum", test_no_departure_names_the_sacrum},
        {"strength demand follows load and capacity",
         test_strength_demand_follows_load_and_capacity},
        {"released levels are at capacity",
         test_released_levels_are_at_capacity},
        {"refusal beyond strength", test_refusal_beyond_strength},
        {"refusal beyond the posture bound", test_refusal_posture_bound},
        {"posture bound is on segments", test_posture_bound_is_on_segments},
        {"refusal moment is the task's", test_refusal_moment_is_the_tasks},
        {"refusal retried in load steps", test_refusal_retried_in_load_steps},
        {"refusal keeps the warm start", test_refusal_keeps_the_warm_start},
        {"refusal after the load steps is the first run's",
         test_refusal_after_the_steps_is_the_first_runs},
        {"every refusal has a finite demand",
         test_every_refusal_has_a_finite_demand},
        {"refusals of the grid corner", test_refusals_of_the_grid_corner},
        {"no convergence code", test_no_convergence_code},
        {"comparator failure names no level",
         test_comparator_failure_names_no_level},
        {"setter failure code", test_setter_failure_code},
        {"failure code names", test_failure_code_names},
    };
    return cunit_run("answers", NULL, NULL, tests,
                     sizeof tests / sizeof tests[0]);
}
