/* The four handles an analysis needs, made from the library's defaults
 * (the default spine and muscle set, the paper's 46 deg lift with 180 N,
 * default solver options), and their release.  Suites adjust the load case
 * and the solver after fixture_open(). */
#ifndef SM_TESTS_FIXTURE_H
#define SM_TESTS_FIXTURE_H

#include <CUnit/Basic.h>
#include <math.h>

#include "spinemech.h"

typedef struct fixture {
    sm_spine *spine;
    sm_muscles *muscles;
    sm_loadcase *lc;
    sm_solver *solver;
} fixture;

static inline void fixture_open(fixture *f)
{
    CU_ASSERT_EQUAL_FATAL(sm_spine_create_default(&f->spine), SM_OK);
    CU_ASSERT_EQUAL_FATAL(sm_muscles_create_default(&f->muscles), SM_OK);
    CU_ASSERT_EQUAL_FATAL(sm_loadcase_create(&f->lc), SM_OK);
    CU_ASSERT_EQUAL_FATAL(sm_solver_create(f->spine, f->muscles, &f->solver),
                          SM_OK);
}

/* The posture bound (docs/model.md section 8) on an answered result with
 * rotation tolerance tol (rad): each segment, the angle between a vertebra
 * and the body below it, within tol of its prescribed angle, and each
 * vertebra within tol * 11.2 / 7.2 of its prescribed rotation relative to
 * the pelvis (whose rotation is the prescribed one). */
#define POSTURE_LORDOSIS_PER_SEGMENT (11.2 / 7.2)
static inline int posture_within_bound(const sm_result *r, double tol)
{
    double below = 0.0; /* the sacrum departs nothing */
    for (int b = SM_BODY_L5; b <= SM_BODY_T12; b++) {
        double dev = 0.0;
        if (sm_result_rotation_deviation(r, (sm_body)b, &dev) != SM_OK
            || fabs(dev - below) > tol
            || fabs(dev) > tol * POSTURE_LORDOSIS_PER_SEGMENT)
            return 0;
        below = dev;
    }
    return 1;
}

static inline void fixture_close(fixture *f)
{
    sm_solver_free(f->solver);
    sm_loadcase_free(f->lc);
    sm_muscles_free(f->muscles);
    sm_spine_free(f->spine);
}

/* The paper's flexed lifts (46 and 65 deg) hold the load this far (mm)
 * behind the line below the shoulders, where the arms-hanging rule puts it:
 * the calibration `spinemech paper` uses (src/paper/paper_runs.c,
 * docs/model.md section 4).  The two numbers must agree; the paper
 * acceptance test (tests/paper) checks the CLI's outcome. */
#define PAPER_HANDS_BEHIND_SHOULDERS_MM 107.0
/* Where the paper's upright EMG cases hold the bar: mm anterior of the
 * L5-S1 disc centre, loaded posture (the same file's other calibration). */
#define PAPER_UPRIGHT_HAND_DISTANCE_MM 136.131

/* Places the load of @p lc for the paper's flexed lifts with the solver's
 * present options: solves with the arms hanging, then sets the hand
 * distance PAPER_HANDS_BEHIND_SHOULDERS_MM behind where they held it. */
static inline void fixture_paper_hands(sm_solver *solver, sm_loadcase *lc)
{
    sm_result *r = NULL;
    double hanging = 0.0;
    CU_ASSERT_EQUAL_FATAL(sm_loadcase_reset_hand_position(lc), SM_OK);
    CU_ASSERT_EQUAL_FATAL(sm_solve(solver, lc, &r), SM_OK);
    CU_ASSERT_EQUAL_FATAL(sm_result_hand_distance(r, &hanging), SM_OK);
    sm_result_free(r);
    CU_ASSERT_EQUAL_FATAL(
        sm_loadcase_set_hand_distance(
            lc, hanging - PAPER_HANDS_BEHIND_SHOULDERS_MM / 1000.0),
        SM_OK);
}

#endif
