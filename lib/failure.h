/* The failure record of a solver (failure.c): what the latest failed call
 * was, in the stable codes of spinemech.h, and for a refused analysis the
 * level, the demand, the net external moment and a plain reason an
 * ergonomist can act on.  The KD iteration notes the level it refuses on
 * (failure_note_*); sm_solve completes the record (failure_finish).
 * Private. */
#ifndef SM_FAILURE_H
#define SM_FAILURE_H

#include "frame.h"
#include "spinemech.h"

#define FAILURE_REASON_LEN 320

typedef struct solver_failure {
    sm_failure_code code;
    int body;           /* the level refused on, -1 if none noted */
    double required;    /* N m, the moment it needed of its fascicles */
    double demand;      /* required over the capacity that way; inf: none */
    int posture;        /* 1: the latest note was the posture bound's */
    int segment_body;   /* posture: the upper vertebra of the segment that
                         * departs too far, -1: the level's own rotation */
    double deviation;   /* rad, signed, how far it would have turned or the
                         * segment bent (posture) */
    double tolerance;   /* rad, the bound it would have passed (posture) */
    int has_external;   /* the analysis started: external_nm is known */
    double external_nm; /* N m, net external moment at L5-S1 */
    /* every level's demand (demand_level) in the state the first KD run
     * of a failed analysis ended in (failure_note_levels) */
    double level_demand[FRAME_NBODY];
    /* the refusal's strength demand (failure_finish): the largest finite
     * demand of a level, the refused level's required over capacity when
     * its fascicles give that way (> 1), and where (-1: none) */
    double strength_demand;
    int strength_body;
    char reason[FAILURE_REASON_LEN];
} solver_failure;

/* No failure: SM_FAILURE_NONE, nothing noted. */
void failure_clear(solver_failure *f);

/* A level whose fascicles cannot give the moment @p required (N m), their
 * capacity that way being @p capacity (N m): the latest such note is the
 * one a refusal names (like the solver's message, written at every
 * saturation the iteration may still recover from). */
void failure_note_shortfall(solver_failure *f, int body, double required,
                            double capacity);

/* After a shortfall note on @p body: releasing it would take it @p
 * deviation (rad, signed, flexion +; inf when the spine has no stiffness
 * there) from its prescribed rotation relative to the pelvis, or, with
 * @p segment_body >= 0, bend the segment below @p segment_body that far
 * from its prescribed angle, beyond @p tolerance (rad; kd_posture_excess). */
void failure_note_posture(solver_failure *f, int body, int segment_body,
                          double deviation, double tolerance);

/* Every level's strength demand of the engine's present forces
 * (demand_level): kd_solve notes it when its first run fails, in the state
 * that run ended in, before it tries the task again in load steps. */
struct kd_engine; /* kd_engine.h */
void failure_note_levels(solver_failure *f, const struct kd_engine *s);

/* The net external moment at L5-S1 (N m) of the task in its prescribed
 * posture (kd_external_l5s1_prescribed). */
void failure_note_external(solver_failure *f, double external_nm);

/* Completes the record after sm_solve failed with @p status: the code,
 * the plain reason, and the solver's message rewritten as "<reason> (net
 * external moment ...); detail: <message>" when there is a reason. */
void failure_finish(sm_solver *s, sm_status status);

/* After an option setter: its status's code, nothing noted. */
void failure_set_status(solver_failure *f, sm_status status);

#endif
