/* Released runs (lib/kd_release.c, the settling of lib/kd.c, lib/anderson.c):
 * the Anderson acceleration the settling rests on, and the error code of a
 * released run that stops settling. */
#include <CUnit/Basic.h>

#include "cunit_main.h"
#include <math.h>
#include <string.h>

#include "anderson.h"
#include "fixture.h"
#include "spinemech.h"

#define DEG (3.14159265358979323846 / 180.0)

/* The map of the settling's motivating case (docs/model.md 8): a
 * fixed-point map whose slope is -1.4 in one direction and 0.5 in another
 * (x = G(x) with G(x) = c + A x).  The plain iteration diverges along the
 * first; Anderson's with the settling's mixing of 1/2 reaches the fixed
 * point to 1e-12 in a few steps. */
static void test_anderson_converges_where_plain_cycles(void)
{
    const double a[2] = {-1.4, 0.5}, c[2] = {1.0, -2.0};
    const double fixed[2] = {c[0] / (1.0 - a[0]), c[1] / (1.0 - a[1])};
    double plain[2] = {0.0, 0.0};
    for (int n = 0; n < 30; n++)
        for (int i = 0; i < 2; i++)
            plain[i] = c[i] + a[i] * plain[i];
    CU_ASSERT_TRUE(fabs(plain[0] - fixed[0]) > 1e3); /* diverged */

    anderson acc;
    anderson_init(&acc, 2, 0.5);
    double x[2] = {0.0, 0.0}, g[2];
    int steps = 0;
    for (; steps < 30; steps++) {
        double worst = 0.0;
        for (int i = 0; i < 2; i++) {
            g[i] = c[i] + a[i] * x[i] - x[i];
            worst = fmax(worst, fabs(g[i]));
        }
        if (worst < 1e-12)
            break;
        anderson_next(&acc, x, g);
    }
    CU_ASSERT_TRUE(steps < 10);
    CU_ASSERT_DOUBLE_EQUAL(x[0], fixed[0], 1e-11);
    CU_ASSERT_DOUBLE_EQUAL(x[1], fixed[1], 1e-11);
}

/* A released run that stops settling has found no answer: it is
 * SM_E_NOCONVERGE, error code no_convergence, with a plain reason that
 * claims nothing of the subject's strength; the detail still names the
 * released level and that the iteration did not settle.  The light case
 * (20 deg, no hand load, gravity x0.3, 13 N m at L5-S1) releases L1;
 * asked for force and moment tolerances of 1e-12 its force change stalls
 * at roundoff and never halves, and the release rule ends it (kd.c,
 * kd_release_settling).  Until 2026-12-24 that was refused
 * beyond_strength: "the lift cannot be held in this posture". */
static void test_unsettled_release_is_no_convergence(void)
{
    fixture f;
    fixture_open(&f);
    sm_solver *s = f.solver;
    sm_loadcase *lc = f.lc;
    CU_ASSERT_EQUAL(sm_loadcase_set_trunk_flexion(lc, 20.0 * DEG), SM_OK);
    CU_ASSERT_EQUAL(sm_loadcase_set_hand_load(lc, 0.0), SM_OK);
    CU_ASSERT_EQUAL(sm_loadcase_scale_gravity(lc, 0.3), SM_OK);

    /* at the default tolerances it is an answer, with L1 released */
    sm_result *r = NULL;
    CU_ASSERT_EQUAL_FATAL(sm_solve(s, lc, &r), SM_OK);
    double dev = 0.0;
    CU_ASSERT_EQUAL(sm_result_rotation_deviation(r, SM_BODY_L1, &dev), SM_OK);
    CU_ASSERT_TRUE(dev != 0.0);
    sm_result_free(r);
    r = NULL;

    CU_ASSERT_EQUAL_FATAL(sm_solver_set_tolerance(s, 1e-12, 1e-12, 10000),
                          SM_OK);
    CU_ASSERT_EQUAL(sm_solve(s, lc, &r), SM_E_NOCONVERGE);
    CU_ASSERT_PTR_NULL(r);
    CU_ASSERT_EQUAL(sm_solver_failure_code(s), SM_FAILURE_NO_CONVERGENCE);
    const char *msg = sm_solver_errmsg(s);
    CU_ASSERT_PTR_NOT_NULL(strstr(msg, "L1: required moment"));
    CU_ASSERT_PTR_NOT_NULL(
        strstr(msg, "with that rotation released the iteration does not "
                    "settle"));
    const char *reason = sm_solver_failure_reason(s);
    CU_ASSERT_PTR_NOT_NULL(strstr(reason, "no convergence"));
    CU_ASSERT_PTR_NULL(strstr(reason, "strength"));
    CU_ASSERT_PTR_NULL(strstr(reason, "cannot be held"));
    /* no level is refused on */
    sm_body body;
    CU_ASSERT_EQUAL(sm_solver_failure_level(s, &body, NULL), SM_E_INVALID);

    fixture_close(&f);
}

static const cunit_test tests[] = {
    {"Anderson converges a map of slope -1.4 the plain iteration diverges on",
     test_anderson_converges_where_plain_cycles},
    {"a released run that stops settling is no_convergence",
     test_unsettled_release_is_no_convergence},
};

int main(void) { return CUNIT_RUN("release", NULL, NULL, tests); }
