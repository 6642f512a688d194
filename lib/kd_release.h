/* Released vertebrae of the KD iteration (lib/kd.c).  Where the fascicles
 * inserted on a vertebra cannot supply the moment its prescribed rotation
 * needs, the iteration frees that rotation: the fascicles stay at the
 * capacity they lacked and the passive spine carries the rest, which moves
 * the vertebra off its prescription, within the posture bound
 * (kd_posture_excess).  Private. */
#ifndef SM_KD_RELEASE_H
#define SM_KD_RELEASE_H
#include "kd_engine.h"

/* Saturation that persists while no force changes by more than this (N)
 * is real: the iteration then releases those vertebrae. */
#define KD_RELEASE_SETTLED 1.0
/* A level that lacks moment the same way this many iterations in a row is
 * released even while other levels' forces still change: with no fascicle
 * able to give that moment (upright, the lordotic vertebrae need a little
 * flexion that only the passive spine supplies) its neighbours otherwise
 * oscillate around it and the forces never settle. */
#define KD_RELEASE_PERSIST 8
/* KD iterations a release may take to converge; beyond them it goes on
 * only while it still settles: its force change halves at least every
 * KD_RELEASE_PROGRESS_ITER iterations (kd.c, kd_release_settling). */
#define KD_RELEASE_MAX_ITER 150
#define KD_RELEASE_PROGRESS_ITER 25
/* A vertebra predicted (by the FE tangent) this many tolerances away is
 * not released... */
#define KD_RELEASE_ABORT 3.0
/* ... and released ones found this many times beyond the posture bound
 * (kd_posture_excess) during the iteration end it: a freed rotation moves
 * toward its final value. */
#define KD_RELEASE_ABORT_FOUND 1.5
/* A load step short of the full load (kd.c, kd_solve_by_load_steps) is
 * only the start of the next step: its released vertebrae found beyond
 * the posture bound itself end it, and with it the steps (the first run's
 * refusal stands).  Giving a step up gives no answer that is not one; in
 * the 45 tasks of the 24,453-task grid that the steps answer, no step
 * short of the full load came within half the bound (largest 0.49 of it)
 * during its iteration, while 157 of the 555 that they fail to answer
 * passed the bound in such a step (docs/performance.md, Refusals). */
#define KD_STEP_ABORT_FOUND 1.0

typedef struct kd_release {
    unsigned mask;         /* bit b: body b released */
    unsigned undone;       /* bit b: a release of b was undone */
    unsigned final;        /* bit b: released again after an undo */
    int at;                /* iteration of the latest release */
    int high[FRAME_NBODY]; /* 1: it lacked flexion, 0: extension */
    /* per level, from its latest load sharing: the moment it lacked (0 if
     * none) and the capacity it reached; frozen once released */
    double lack[FRAME_NBODY];
    double capacity[FRAME_NBODY];
    /* iterations in a row the level has lacked moment the same way */
    int persist[FRAME_NBODY];
    int persist_high[FRAME_NBODY];
    /* the settling of a released run (kd.c, kd_settle_released): the
     * state the fascicles' geometry was last made in, and the geometric
     * lag of the latest settle per unit of configuration move, measured
     * with the vertebrae of lag_mask released (0: none measured) */
    frame_state geometry_at;
    double lag_ratio;
    unsigned lag_mask;
} kd_release;

static inline int kd_released(const kd_release *r, int body)
{
    return (int)(r->mask >> body & 1u);
}

/* Writes "<level>: required moment R N m exceeds the capacity C N m of the
 * fascicles inserted there (D % of it)" into buf: the demand as a
 * percentage of the capacity the fascicles reach in that direction (issue
 * 11), or "(no fascicle inserted there gives that direction)" when the
 * capacity is under KD_CAPACITY_NONE_NM. */
#define KD_CAPACITY_NONE_NM 0.05
void kd_shortfall_text(char *buf, size_t size, int body, double required,
                       double capacity);

/* Releases every level that lacks moment, has done so for at least
 * min_persist iterations in a row, and is not released yet (but one
 * whose release was undone: kd_release_undo_passing), at iteration `it`.
 * Returns 0, with the engine's message written, instead when the FE tangent
 * at the last solution (its rotational stiffness k_rot, as
 * frame_rotation_stiffness reports it) predicts a deviation beyond
 * KD_RELEASE_ABORT tolerances, or when the only level lacking moment is an
 * undone one. */
int kd_release_levels(kd_engine *s, kd_release *r,
                      const double k_rot[FRAME_NBODY], int it, int min_persist);
/* Counts, after a level's load sharing, how long it has lacked moment the
 * same way; returns 1 when that reaches KD_RELEASE_PERSIST. */
int kd_release_track(kd_release *r, int body);

/* Moves the fascicles of released `body` toward the capacity they lacked,
 * relaxed by omega; *max_change and *moment_step as in the load sharing. */
void kd_release_hold(kd_engine *s, const kd_release *r, int body, double omega,
                     double *max_change, double *moment_step);

/* At convergence: a vertebra that lacked flexion turns into extension when
 * released (its discs then supply the flexion), and the other way round.
 * One turned the other way was released on a saturation that did not
 * last; its bit is cleared (at most once per vertebra, in r->undone) and
 * 1 returned so that the iteration goes on with its load sharing; its
 * rotation in st is set back to the prescription. */
int kd_release_undo_passing(kd_release *r, frame_state *st,
                            const double theta[FRAME_NBODY], int it);

/* The posture bound (docs/model.md 8), on a configuration whose vertebrae
 * depart dev[b] (rad, flexion +; 0 for one held at its prescription and
 * for the pelvis, body 0) from their prescribed rotations:
 * - each segment, the angle between body b and the one below it, within
 *   the rotation tolerance tol: two SDs of the least variable lumbar
 *   segment in standing, L1-L2's 3.6 deg;
 * - each vertebra relative to the pelvis, which is the lordosis from it to
 *   the sacrum, within tol * KD_PELVIS_BOUND_PER_TOLERANCE: one SD of the whole
 *   lordosis T12-S1 in standing, 11.2 deg, with the default 7.2 deg.
 * Returns the largest departure over its bound (0 when nothing departs)
 * and describes that one in *worst. */
#define KD_PELVIS_BOUND_PER_TOLERANCE (11.2 / 7.2)
typedef struct kd_posture_worst {
    int body;         /* the vertebra, the upper one of a segment */
    int segment;      /* 1: the segment below body; 0: body to the pelvis */
    double departure; /* rad, signed, flexion + */
    double bound;     /* rad */
} kd_posture_worst;
double kd_posture_excess(const double dev[FRAME_NBODY], double tol,
                         kd_posture_worst *worst);

/* SM_E_INFEASIBLE, with a message naming the released level, when the
 * released vertebrae of st pass `factor` times the posture bound
 * (kd_posture_excess) of the rotation tolerance; else SM_OK. */
sm_status kd_release_check(kd_engine *s, const kd_release *r,
                           const frame_state *st,
                           const double theta[FRAME_NBODY], double factor);

/* SM_E_INFEASIBLE with a message naming the first released level and why
 * releasing it gave no answer. */
sm_status kd_release_failed(kd_engine *s, const kd_release *r, const char *why);

/* SM_E_NOCONVERGE, with kd_release_failed's message "... and with that
 * rotation released the iteration does not settle": a released run that
 * stopped settling (kd.c, kd_release_settling) has found no answer, which
 * says nothing of whether the posture could adapt, so it is not refused
 * as beyond strength (error code no_convergence, docs/model.md 9). */
sm_status kd_release_unsettled(kd_engine *s, const kd_release *r);
#endif
