/* The solver handle: its options and their setters, the private copy of the
 * FE model with the stiffness options applied, the workspace sized for the
 * muscle set, and sm_solve, which runs the KD iteration and the comparator
 * chosen.  The result handle it fills is in result.c. */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "demand.h"
#include "error.h"
#include "failure.h"
#include "kd.h"
#include "params.h"
#include "result.h"
#include "slfbd.h"
#include "solver.h"
#include "subject.h"

#define SM_MAX_SEGMENT_SCALE 1000.0
/* [K] Share of the compression stiffening of the sagittal moment, g(P) - 1,
 * that a translation-rigid segment keeps: the part that comes with the
 * disc's own axial deformation cannot act in a disc 1000 times stiffer.
 * Calibrated so that rigid translation raises the global muscle forces
 * (LGPT + ICPT) of the paper's 65 deg case by 10 %, as its Table 5 text
 * reports (docs/model.md section 3.2). */
#define SM_RIGID_FOLLOWER_SHARE 0.65
/* The solver's private copy of the FE model, with the stiffness options
 * applied.  Made again by sm_solve() whenever the borrowed spine or muscle
 * set changed since (their generation counters), so every setter on them
 * is seen by the next analysis; the warm start of an older model is
 * dropped. */
static void solver_rebuild_model(sm_solver *s, const sm_spine *spine,
                                 const sm_muscles *muscles)
{
    s->model_spine = spine;
    s->model_muscles = muscles;
    s->spine_generation = spine->generation;
    s->muscles_generation = muscles->generation;
    s->kd.warm_valid = 0;
    s->model = spine->frame;
    if (s->def.rigid_translation)
        for (int l = 0; l < FRAME_NSEG; l++) {
            segment_scale(&s->model.law[l], SM_MAX_SEGMENT_SCALE,
                          SM_MAX_SEGMENT_SCALE, 1.0);
            s->model.law[l].follower_a *= SM_RIGID_FOLLOWER_SHARE;
        }
}

/* The KD engine's views of the handle (kd_engine.h): its options, FE
 * model, workspace, failure record and message. */
static void engine_init(sm_solver *s)
{
    kd_engine *e = &s->kd;
    e->def = &s->def;
    e->model = &s->model;
    e->muscles = s->muscles;
    e->nmuscle = s->nmuscle;
    e->ms = s->ms;
    e->level_fascicles = s->level_fascicles;
    e->loads = s->loads;
    e->fw = &s->fw;
    e->ls = s->ls;
    e->failure = &s->failure;
    e->msg = s->errmsg;
}

static void free_workspace(sm_solver *s)
{
    ls_batch_free(s->ls);
    free(s->ms);
    free(s->level_fascicles);
    free(s->emg);
    free(s->loads);
}

sm_status sm_solver_create(const sm_spine *spine, const sm_muscles *muscles,
                           sm_solver **out)
{
    if (!out)
        return SM_E_INVALID;
    *out = NULL;
    if (!spine || !muscles)
        return SM_E_INVALID;
    sm_solver *s = calloc(1, sizeof *s);
    if (!s)
        return SM_E_NOMEM;
    s->spine = spine;
    s->muscles = muscles;
    failure_clear(&s->failure);
    sm_solver_def_init(&s->def, SM_SOLVER_DEF_VERSION);
    solver_rebuild_model(s, spine, muscles);
    int n = muscles->n > 0 ? muscles->n : 1;
    s->nmuscle = muscles->n;
    /* Every active wrap point can be a contact: the result holds them all
     * (a fixed 56 once cut larger models' lists short). */
    for (int i = 0; i < muscles->n; i++)
        for (int b = 0; muscles->m[i].wraps && b < FRAME_NBODY; b++)
            s->contact_cap += muscles->m[i].crit_lever[b] > 0.0;
    s->nloads_max = SM_MAX_GRAVITY + 1 + n * MUSCLE_MAX_PATH;
    s->ms = calloc((size_t)n, sizeof *s->ms);
    s->level_fascicles = calloc((size_t)n, sizeof *s->level_fascicles);
    s->emg = calloc((size_t)n, sizeof *s->emg);
    s->loads = calloc((size_t)s->nloads_max, sizeof *s->loads);
    sm_status st = ls_batch_create(n, &s->ls);
    if (st != SM_OK || !s->ms || !s->level_fascicles || !s->emg || !s->loads) {
        free_workspace(s);
        free(s);
        return SM_E_NOMEM;
    }
    engine_init(s);
    *out = s;
    return SM_OK;
}

void sm_solver_free(sm_solver *solver)
{
    if (!solver)
        return;
    free_workspace(solver);
    subject_cache_free(solver->subject);
    free(solver);
}

const char *sm_solver_errmsg(const sm_solver *solver)
{
    return solver ? solver->errmsg : "solver is NULL";
}

/* The solver's options are a definition: the caller's, of any version it
 * was built with, read as a current one (solver_def.c), checked whole,
 * then kept whole, so a bad field changes nothing.  Success clears the
 * message of an earlier failure. */
static sm_status solver_apply_def(sm_solver *s, const sm_solver_def *def,
                                  const char *fn)
{
    if (!def) {
        failure_set_status(&s->failure, SM_E_INVALID);
        return sm_fail(s->errmsg, sizeof s->errmsg, SM_E_INVALID,
                       "%s: definition is NULL", fn);
    }
    sm_solver_def full;
    sm_status st = solver_def_read(def, &full, fn, s->errmsg, sizeof s->errmsg);
    if (st == SM_OK)
        st = solver_def_check(&full, fn, s->errmsg, sizeof s->errmsg);
    failure_set_status(&s->failure, st);
    if (st != SM_OK)
        return st;
    int rigid_before = s->def.rigid_translation;
    s->def = full;
    s->errmsg[0] = '\0';
    /* The stiffness copy carries the rigid-translation option. */
    if (s->def.rigid_translation != rigid_before)
        solver_rebuild_model(s, s->spine, s->muscles);
    return SM_OK;
}

sm_status sm_solver_get_def_version(const sm_solver *s, sm_solver_def *def,
                                    int version)
{
    if (!s || !def || !solver_def_version_size(version))
        return SM_E_INVALID; /* const handle: status only */
    solver_def_write(&s->def, def, version);
    return SM_OK;
}

sm_status sm_solver_get_def(const sm_solver *s, sm_solver_def *def)
{
    return sm_solver_get_def_version(s, def, 1); /* the 1.0 shape */
}

sm_status sm_solver_set_def(sm_solver *s, const sm_solver_def *def)
{
    if (!s)
        return SM_E_INVALID;
    return solver_apply_def(s, def, "sm_solver_set_def");
}

sm_status sm_solver_create_def(const sm_spine *spine, const sm_muscles *muscles,
                               const sm_solver_def *def, sm_solver **out,
                               char *errbuf, size_t errlen)
{
    param_copy_message(errbuf, errlen, "");
    if (!out)
        return SM_E_INVALID;
    *out = NULL;
    sm_solver *s = NULL;
    sm_status st = sm_solver_create(spine, muscles, &s);
    if (st != SM_OK)
        return st;
    if (def) {
        st = solver_apply_def(s, def, "sm_solver_create_def");
        if (st != SM_OK) {
            param_copy_message(errbuf, errlen, s->errmsg);
            sm_solver_free(s);
            return st;
        }
    }
    *out = s;
    return SM_OK;
}

/* Every option setter changes fields of the solver's definition and sets
 * it whole (solver_apply_def), so each is checked against the one parameter
 * table and fails naming its field. */
static int def_begin(const sm_solver *s, sm_solver_def *d)
{
    if (!s)
        return 0;
    *d = s->def;
    return 1;
}

/* A setter of one number of the definition: the field at @p offset. */
static sm_status set_number(sm_solver *s, size_t offset, double value,
                            const char *fn)
{
    sm_solver_def d;
    if (!def_begin(s, &d))
        return SM_E_INVALID;
    memcpy((char *)&d + offset, &value, sizeof value);
    return solver_apply_def(s, &d, fn);
}

sm_status sm_solver_set_method(sm_solver *s, sm_method method, sm_level cut)
{
    /* The header: the cut is ignored for SM_METHOD_KD (kept as it was). */
    sm_solver_def d;
    if (!def_begin(s, &d))
        return SM_E_INVALID;
    d.method = method;
    if (method != SM_METHOD_KD)
        d.cut = cut;
    return solver_apply_def(s, &d, "sm_solver_set_method");
}

sm_status sm_solver_set_wrap(sm_solver *s, sm_wrap_mode mode, double reduction)
{
    sm_solver_def d;
    if (!def_begin(s, &d))
        return SM_E_INVALID;
    d.wrap = mode;
    d.wrap_reduction = reduction;
    return solver_apply_def(s, &d, "sm_solver_set_wrap");
}

sm_status sm_solver_set_backend(sm_solver *s, sm_backend backend)
{
    sm_solver_def d;
    if (!def_begin(s, &d))
        return SM_E_INVALID;
    d.backend = backend;
    return solver_apply_def(s, &d, "sm_solver_set_backend");
}

sm_status sm_solver_set_rigid_translation(sm_solver *s, int on)
{
    sm_solver_def d;
    if (!def_begin(s, &d))
        return SM_E_INVALID;
    d.rigid_translation = on != 0;
    return solver_apply_def(s, &d, "sm_solver_set_rigid_translation");
}

sm_status sm_solver_set_cost_exponent(sm_solver *s, double p)
{
    return set_number(s, offsetof(sm_solver_def, cost_exponent), p,
                      "sm_solver_set_cost_exponent");
}

sm_status sm_solver_set_max_stress(sm_solver *s, double pa)
{
    return set_number(s, offsetof(sm_solver_def, max_stress_pa), pa,
                      "sm_solver_set_max_stress");
}

sm_status sm_solver_set_tolerance(sm_solver *s, double force_n,
                                  double moment_nm, int max_iter)
{
    sm_solver_def d;
    if (!def_begin(s, &d))
        return SM_E_INVALID;
    d.tol_force_n = force_n;
    d.tol_moment_nm = moment_nm;
    d.max_iter = max_iter;
    return solver_apply_def(s, &d, "sm_solver_set_tolerance");
}

sm_status sm_solver_set_warm_start(sm_solver *s, double max_angle_rad)
{
    return set_number(s, offsetof(sm_solver_def, warm_start_max_angle_rad),
                      max_angle_rad, "sm_solver_set_warm_start");
}

sm_status sm_solver_set_rotation_tolerance(sm_solver *s, double max_rad)
{
    return set_number(s, offsetof(sm_solver_def, rotation_tolerance_rad),
                      max_rad, "sm_solver_set_rotation_tolerance");
}

static double now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static sm_status solve_model(sm_solver *s, const resolved_task *t,
                             sm_result **out);

static sm_status solve_checked(sm_solver *s, const sm_loadcase *lc,
                               sm_result **out);

/* Every call records its failure kind (failure.h): a refusal gets its
 * plain reason, level, demand and external moment there. */
sm_status sm_solve(sm_solver *s, const sm_loadcase *lc, sm_result **out)
{
    if (s)
        failure_clear(&s->failure);
    sm_status st = solve_checked(s, lc, out);
    if (s && st != SM_OK)
        failure_finish(s, st);
    return st;
}

static void rebuild_model_if_stale(sm_solver *s, const resolved_task *t);

/* The task of @p lc resolved once on the borrowed model (task.c: the
 * subject's model, rotations, loads, hands; the EMG with @p emg), the FE
 * model rebuilt for the model it solves when stale, and the engine
 * pointed at its fascicles.  The solver handle keeps the borrowed
 * model. */
static sm_status use_task(sm_solver *s, const sm_loadcase *lc, resolved_task *t,
                          double *emg, const char *caller)
{
    if (task_resolve(t, &s->subject, s->spine, s->muscles, lc, emg) != SM_OK)
        return sm_fail(s->errmsg, sizeof s->errmsg, SM_E_NOMEM,
                       "%s: out of memory for the subject's model", caller);
    rebuild_model_if_stale(s, t);
    s->kd.muscles = t->muscles;
    return SM_OK;
}

/* The FE model and fascicle tables follow the spine and muscles solved on
 * (the task's): rebuilt when those are other handles or were edited
 * since. */
static void rebuild_model_if_stale(sm_solver *s, const resolved_task *t)
{
    if (s->model_spine != t->spine || s->model_muscles != t->muscles
        || s->spine_generation != t->spine->generation
        || s->muscles_generation != t->muscles->generation)
        solver_rebuild_model(s, t->spine, t->muscles);
}

static sm_status solve_checked(sm_solver *s, const sm_loadcase *lc,
                               sm_result **out)
{
    if (!out)
        return s ? sm_fail(s->errmsg, sizeof s->errmsg, SM_E_INVALID,
                           "sm_solve: out is NULL")
                 : SM_E_INVALID;
    *out = NULL;
    if (!s)
        return SM_E_INVALID;
    if (!lc)
        return sm_fail(s->errmsg, sizeof s->errmsg, SM_E_INVALID,
                       "sm_solve: load case is NULL");
    s->errmsg[0] = '\0';
    /* Any name is accepted as an EMG input (custom models have their own
     * names); the EMG-assisted comparator refuses one its set lacks. */
    const char *unmatched = s->def.method == SM_METHOD_EMG
                                ? loadcase_emg_unmatched(lc, s->muscles)
                                : NULL;
    if (unmatched)
        return sm_fail(s->errmsg, sizeof s->errmsg, SM_E_INVALID,
                       "sm_solve: EMG of \"%s\": the muscle set has no "
                       "fascicle or group of that name",
                       unmatched);
    /* the task once: the subject's model, posture, loads, hands, EMG */
    resolved_task t;
    if (use_task(s, lc, &t, s->def.method == SM_METHOD_EMG ? s->emg : NULL,
                 "sm_solve")
        != SM_OK)
        return SM_E_NOMEM;
    return solve_model(s, &t, out);
}

static sm_status solve_model(sm_solver *s, const resolved_task *t,
                             sm_result **out)
{
    double t0 = now_seconds();
    sm_result *r = result_alloc(s->nmuscle, s->contact_cap);
    if (!r)
        return sm_fail(s->errmsg, sizeof s->errmsg, SM_E_NOMEM,
                       "sm_solve: out of memory for the result");
    kd_solution sol;
    sm_status st = kd_solve(&s->kd, t, &sol);
    if (st != SM_OK) /* the task's moment, in its prescribed posture */
        failure_note_external(&s->failure,
                              kd_external_l5s1_prescribed(t, &s->model));
    if (st == SM_OK) {
        result_set_method(r, SM_METHOD_KD, s->def.cut);
        kd_fill_result(&s->kd, &sol, r);
        demand_fill(&s->kd, sol.released, r);
        kd_fill_external(&s->kd, t, &sol, r);
        /* the KD answered: its notes of transient saturations name no
         * refusal, and a comparator's failure has no level (failure.h) */
        failure_clear(&s->failure);
        if (s->def.method != SM_METHOD_KD)
            st = slfbd_run(&s->kd, t, &sol, r);
        if (st != SM_OK)
            failure_note_external(&s->failure,
                                  kd_external_l5s1(t, &s->model, &sol.state));
    }
    if (st != SM_OK) {
        sm_result_free(r);
        return st;
    }
    result_set_method(r, s->def.method, s->def.cut);
    result_set_time(r, now_seconds() - t0);
    /* The iteration writes a message at every transient saturation it
     * recovers from; after success the header promises "". */
    s->errmsg[0] = '\0';
    *out = r;
    return SM_OK;
}

sm_status solver_task(sm_solver *s, const sm_loadcase *lc, resolved_task *t)
{
    return use_task(s, lc, t, s->emg, "solver_task");
}

/* The KD analysis of sm_solve without a result (batch.c): the same
 * subject's model and rebuild, then kd_solve; sol and the solver's
 * fascicle states hold the answer, s->model the FE model it was solved
 * on. */
sm_status solver_solve_kd(sm_solver *s, const sm_loadcase *lc, kd_solution *sol)
{
    s->errmsg[0] = '\0';
    resolved_task t;
    if (use_task(s, lc, &t, NULL, "sm_solve_batch") != SM_OK)
        return SM_E_NOMEM;
    failure_clear(&s->failure);
    sm_status st = kd_solve(&s->kd, &t, sol);
    if (st != SM_OK) /* as sm_solve: the failure's kind and moment */
        failure_note_external(&s->failure,
                              kd_external_l5s1_prescribed(&t, &s->model));
    if (st == SM_OK)
        s->errmsg[0] = '\0';
    else
        failure_finish(s, st);
    return st;
}
