/* The kinematics-driven iteration (the paper's Figure 3, kd.c): its entry
 * points, used by the solver (solver.c), the comparators (slfbd.c) and the
 * release logic (kd_release.c). */
#ifndef SM_KD_H
#define SM_KD_H
#include "kd_engine.h"
#include "result.h"
#include "task.h"

/* Runs the KD iteration on the resolved task t (task.h); fills sol and the
 * engine's muscle states (and its warm start).  On failure the engine's
 * message says why. */
sm_status kd_solve(kd_engine *s, const resolved_task *t, kd_solution *sol);

/* Builds the FE loads (the task's gravity and hand load, every muscle at
 * its current force) in the engine's buffer; returns their count. */
int kd_build_loads(kd_engine *s, const resolved_task *t, const frame_state *st,
                   int with_muscles);

/* The task's hand point (global, m) in state st: its resolved rule
 * (task_hands) placed in st, on model m. */
void kd_hand_point(const resolved_task *t, const frame_model *m,
                   const frame_state *st, double p[2]);

/* The task's net external moment (N m, flexion +) about L5-S1 in state
 * st, its hands placed by kd_hand_point. */
double kd_external_l5s1(const resolved_task *t, const frame_model *m,
                        const frame_state *st);

/* The same in the task's prescribed posture: every body at its prescribed
 * rotation, the passive spine undeformed (frame_state_rigid).  A refusal
 * reports this moment, the task's, rather than that of the configuration
 * the iteration ended in (a released vertebra may have turned the thorax,
 * and the load with it, before the iteration gave up). */
double kd_external_l5s1_prescribed(const resolved_task *t,
                                   const frame_model *m);

/* Recomputes every fascicle's path, passive force and bounds in st. */
void kd_update_geometry(kd_engine *s, const frame_state *st);

/* Fills the result's disc loads, muscles, contacts and poses from the
 * engine's state. */
void kd_fill_result(const kd_engine *s, const kd_solution *sol, sm_result *r);

/* Horizontal distance (m) anterior of the L5-S1 disc centre, in state st,
 * of the hand point kd_build_loads last placed. */
double kd_hand_distance(const kd_engine *s, const frame_state *st);

/* Fills the result's hand distance and net external moments from the KD
 * final configuration and the hand point of its last FE solve. */
void kd_fill_external(const kd_engine *s, const resolved_task *t,
                      const kd_solution *sol, sm_result *r);

/* Adds fascicle `muscle` to the engine's load-sharing batch (s->ls): its
 * PCSA, side count, bounds, constraint coefficient and current force as the
 * warm start. */
void kd_stage_fascicle(kd_engine *s, int muscle, double coeff);

#endif
