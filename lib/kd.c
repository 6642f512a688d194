/* Kinematics-driven analysis.  With every vertebral rotation prescribed,
 * the FE model returns the moment each level still needs; the fascicles
 * inserted on that level share it by optimisation; their forces (all three
 * components) and the wrap contact forces go back into the FE model; and so
 * on until the forces stop changing and no level needs any moment: then
 * equilibrium holds in every direction at every level. */
#include "kd.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "anderson.h"
#include "external.h"
#include "kd_newton.h"
#include "kd_release.h"
#include "names.h"
#include "wrap.h"

#define KD_MIN_LEVER_M 1e-4
/* Geometry updates in a row in which a fascicle's wrap contact set flips
 * back to the one before, after which the set is held (below). */
#define KD_WRAP_FLIPS 20

/* How far (m) a held contact set may break the contact rule at the end
 * (wrap_violation): 1 mm, the precision to which the paper gives the
 * critical lever arms (whole millimetres). */
#define KD_WRAP_HOLD_TOL 1e-3

/* A contact that comes and goes every iteration: the path lies at the
 * critical lever arm, where the contact force is near zero, but the spine
 * under it is soft (vertebrae released under a high compression), so that
 * the contact's push moves it off the boundary and its absence back, and
 * the plain iteration cycles between the two sets for ever (upright with
 * the load 550 mm in front: LGPT and ICPT, a period-2 cycle that ended
 * "does not settle" or beyond the posture bound).  After KD_WRAP_FLIPS
 * such flips the fascicle keeps only the contacts both sets share: the
 * path is then straight where it flickered, and kd_wrap_hold_check bounds
 * how far inside the critical lever arm it passes.  Keeping both sets'
 * contacts instead pulled the path outward where it had lifted off, and
 * drove the released vertebrae 6 deg away.  set: the contact set of the
 * fascicle's new path (wrap_contact_set). */
static void kd_track_wrap_flips(muscle_state *x, unsigned set)
{
    if (set != x->wrap_set && set == x->wrap_set_before)
        x->wrap_flips++;
    else if (set == x->wrap_set)
        x->wrap_flips = 0;
    if (x->wrap_flips >= KD_WRAP_FLIPS) {
        x->wrap_held = 1;
        x->wrap_hold_set = set & x->wrap_set;
    }
    x->wrap_set_before = x->wrap_set;
    x->wrap_set = set;
}

/* The geometry in state st.  track: the KD iteration's update, which
 * also counts the wrap contact sets' flips (kd_track_wrap_flips) and sets
 * the passive forces, bounds and lever arms its load sharing reads; the
 * trial configurations of kd_settle_released need only the paths and unit
 * loads their FE solves read, and kd_update_geometry sets the rest once
 * they have settled. */
static void kd_geometry(kd_engine *s, const frame_state *st, int track);

void kd_update_geometry(kd_engine *s, const frame_state *st)
{
    kd_geometry(s, st, 1);
}

/* Fascicle i's passive force, bounds and lever arm about its insertion
 * body's node, from its path and unit loads in state st. */
static void kd_fascicle_bounds(kd_engine *s, int i, const frame_state *st)
{
    const muscle_def *m = &s->muscles->m[i];
    muscle_state *x = &s->ms[i];
    x->passive = muscle_passive_force(s->muscles, m, x->path.length,
                                      &x->strain);
    x->lower = x->passive;
    x->upper = x->passive + s->def->max_stress_pa * m->pcsa;
    const double *node = st->q[m->insertion_body];
    x->coeff = m->sides
               * muscle_moment_of_units(&x->path, x->unit, m->insertion_body,
                                        node);
    /* A line through its vertebra's centre (IP-L1 ... IP-L3 upright) has a
     * lever of rounding size: its sign is noise, and the load sharing would
     * drive it to any force to give a need of rounding size.  Below 0.1 mm
     * it has none. */
    if (fabs(x->coeff) < KD_MIN_LEVER_M * m->sides)
        x->coeff = 0.0;
}

/* The tracked part of the geometry update, on the paths kd_geometry just
 * placed at st: each contact set's flips counted, and the passive forces,
 * bounds and lever arms the load sharing reads (kd_update_geometry, and a
 * released iteration that goes without settling, settle_skippable). */
static void kd_track_and_bound(kd_engine *s, const frame_state *st)
{
    for (int i = 0; i < s->nmuscle; i++) {
        muscle_state *x = &s->ms[i];
        /* a fascicle that does not wrap has no contacts to look for */
        if (!x->wrap_held)
            kd_track_wrap_flips(
                x, s->muscles->m[i].wraps ? wrap_contact_set(&x->path) : 0u);
        kd_fascicle_bounds(s, i, st);
    }
}

static void kd_geometry(kd_engine *s, const frame_state *st, int track)
{
    frame_pose pose; /* trigonometry once per body, not once per point */
    frame_pose_of(st, &pose);
    for (int i = 0; i < s->nmuscle; i++) {
        muscle_state *x = &s->ms[i];
        wrap_path(&s->muscles->m[i], &pose, s->def->wrap,
                  s->def->wrap_reduction,
                  x->wrap_held ? &x->wrap_hold_set : NULL, &x->path);
        muscle_unit_loads(&x->path, x->unit);
    }
    if (track)
        kd_track_and_bound(s, st);
}

static void push_load(kd_engine *s, int *n, int body, const double offset[2],
                      double fx, double fz)
{
    frame_force *ld = &s->loads[(*n)++];
    ld->body = body;
    ld->offset[0] = offset[0];
    ld->offset[1] = offset[1];
    ld->f[0] = fx;
    ld->f[1] = fz;
}

void kd_hand_point(const resolved_task *t, const frame_model *m,
                   const frame_state *st, double p[2])
{
    const task_hands *h = &t->hands;
    frame_point(st, SM_BODY_T12, h->offset, p);
    p[0] += h->forward;
    p[1] -= h->below;
    if (h->at_distance) {
        /* same height, moved onto the given line of action */
        double c[2];
        frame_disc_centre(m, st, SM_LEVEL_L5_S1, c);
        p[0] = c[0] + h->distance;
    }
}

double kd_external_l5s1(const resolved_task *t, const frame_model *m,
                        const frame_state *st)
{
    double hand[2], moment[SM_LEVEL_COUNT];
    kd_hand_point(t, m, st, hand);
    external_moments(t, m, st, hand, moment);
    return moment[SM_LEVEL_L5_S1];
}

double kd_external_l5s1_prescribed(const resolved_task *t, const frame_model *m)
{
    frame_state rigid;
    frame_state_rigid(m, t->theta, &rigid);
    return kd_external_l5s1(t, m, &rigid);
}

/* The task's hand point in state st, as an offset in the thorax's
 * reference orientation; kept in the solver, so the result can say where
 * the load acted. */
static void hand_point(kd_engine *s, const resolved_task *t,
                       const frame_state *st, double offset[2])
{
    const double *c = st->q[SM_BODY_T12];
    double p[2];
    kd_hand_point(t, s->model, st, p);
    double d[2] = {p[0] - c[0], p[1] - c[1]};
    double th = st->q[SM_BODY_T12][2], cs = cos(th), sn = sin(th);
    offset[0] = d[0] * cs - d[1] * sn;
    offset[1] = d[0] * sn + d[1] * cs;
    s->hand_offset[0] = offset[0];
    s->hand_offset[1] = offset[1];
}

int kd_build_loads(kd_engine *s, const resolved_task *task,
                   const frame_state *st, int with_muscles)
{
    int n = 0;
    const sm_spine *sp = task->spine;
    for (int g = 0; g < sp->ngravity; g++) {
        const gravity_point *gp = &sp->gravity[g];
        push_load(s, &n, gp->body, gp->offset, 0.0,
                  -gp->weight * task->gravity_scale);
    }
    double off[2];
    hand_point(s, task, st, off);
    if (task->hand_load > 0.0)
        push_load(s, &n, SM_BODY_T12, off, 0.0, -task->hand_load);
    if (!with_muscles)
        return n;
    for (int i = 0; i < s->nmuscle; i++) {
        const muscle_state *x = &s->ms[i];
        const double(*f)[2] = x->unit;
        double t = x->force * s->muscles->m[i].sides;
        for (int j = 0; j < x->path.npts; j++)
            push_load(s, &n, x->path.body[j], x->path.offset[j], t * f[j][0],
                      t * f[j][1]);
    }
    return n;
}

double kd_hand_distance(const kd_engine *s, const frame_state *st)
{
    double p[2];
    frame_point(st, SM_BODY_T12, s->hand_offset, p);
    return external_l5s1_distance(s->model, st, p);
}

void kd_stage_fascicle(kd_engine *s, int muscle, double coeff)
{
    const muscle_def *m = &s->muscles->m[muscle];
    const muscle_state *x = &s->ms[muscle];
    /* warm start from the current force (clamped to the current bounds) */
    ls_batch_add(s->ls, muscle, m->pcsa, m->sides, x->lower, x->upper, coeff,
                 x->force);
}

/* Load sharing at one level: the fascicles inserted on `body` must add the
 * moment `need` to what they already give.  A level whose need exceeds its
 * capacity is saturated at that capacity and flagged: early iterations can
 * overshoot, and only a level still saturated at convergence is an error
 * (*shortfall receives the moment it lacks, 0 if none). */
static sm_status share_level(kd_engine *s, int body, double need, double omega,
                             double *max_change, double *moment_step,
                             double *shortfall, double *capacity)
{
    double target = need;
    *shortfall = 0.0;
    *moment_step = 0.0;
    ls_batch *batch = s->ls;
    ls_batch_clear(batch);
    batch->dual = s->share_dual[body]; /* the level's last answer */
    batch->quiet_refusal = 1;          /* kd_shortfall_text words a refusal */
    for (int k = s->level_begin[body]; k < s->level_begin[body + 1]; k++) {
        int i = s->level_fascicles[k];
        const muscle_state *x = &s->ms[i];
        kd_stage_fascicle(s, i, x->coeff);
        target += x->coeff * x->force;
    }
    if (batch->n == 0)
        return SM_OK;
    ls_info info;
    char msg[256];
    sm_status st = ls_batch_solve(batch, target, s->def->cost_exponent,
                                  s->def->backend, &info, msg, sizeof msg);
    s->share_dual[body] = batch->dual;
    if (st == SM_E_INFEASIBLE) {
        int high = target > info.capacity_high;
        double cap = high ? info.capacity_high : info.capacity_low;
        *shortfall = target - cap;
        *capacity = cap;
        ls_batch_saturate(batch, high);
        kd_shortfall_text(s->msg, KD_MSG_LEN, body, target, cap);
        failure_note_shortfall(s->failure, body, target, cap);
    } else if (st != SM_OK) {
        snprintf(s->msg, KD_MSG_LEN, "%s: load sharing: %s", body_label(body),
                 msg);
        return st;
    }
    /* Relaxed update: a convex combination of two solutions within the
     * bounds stays within them.  *moment_step is the change of this
     * level's muscle moment, whose sign history sets omega. */
    for (int k = 0; k < batch->n; k++) {
        muscle_state *x = &s->ms[batch->id[k]];
        /* the sharing's own answer, for the Newton step (kd_newton.h) */
        x->ls_force = batch->x[k];
        x->ls_free = st == SM_OK && batch->a[k] != 0.0
                     && batch->x[k] > batch->lower[k]
                     && batch->x[k] < batch->upper[k];
        double full = batch->x[k] - x->force;
        double step = omega * full;
        /* convergence is judged on the unrelaxed change */
        if (fabs(full) > *max_change)
            *max_change = fabs(full);
        *moment_step += batch->a[k] * step;
        x->force += step;
    }
    return SM_OK;
}

/* Per-level relaxation of the fixed-point iteration.  A level's muscles
 * also load the discs next to it, and those disc forces act on the same
 * vertebra: when that feedback is strong the plain iteration overshoots
 * and oscillates between two states.  A level whose moment step changes
 * sign has its factor halved; one that keeps its direction earns it back. */
#define KD_OMEGA_MIN 0.05
#define KD_OMEGA_GROWTH 1.25

static double next_omega(double omega, double step, double previous_step)
{
    if (step * previous_step < 0.0)
        return fmax(KD_OMEGA_MIN, 0.5 * omega);
    return fmin(1.0, KD_OMEGA_GROWTH * omega);
}

static double max_level_reaction(const frame_report *rep, double *per_level)
{
    double worst = 0.0;
    for (int b = 1; b < FRAME_NBODY; b++) {
        double v = fabs(rep->reaction[b][2]);
        if (per_level)
            per_level[b] = rep->reaction[b][2];
        if (v > worst)
            worst = v;
    }
    return worst;
}

/* Loose FE solves while the forces still move: the FE equilibrium of an
 * iteration only has to be as exact as the forces it is solved with, so
 * its residual tolerances grow with the latest force change (N): by
 * KD_FE_LOOSE_FORCE per newton of change on the free translations (N),
 * KD_FE_LOOSE_MOMENT on the free rotations (N m), never below the FE's
 * own tolerances.  The checks that decide convergence and the final
 * solve are tight (change 0). */
#define KD_FE_LOOSE_FORCE 1e-2
#define KD_FE_LOOSE_MOMENT 1e-3

static void fe_tolerances(frame_options *fo, double change)
{
    if (!(change > 0.0) || !isfinite(change))
        return;
    fo->tol_force = fmax(fo->tol_force, KD_FE_LOOSE_FORCE * change);
    fo->tol_moment = fmax(fo->tol_moment, KD_FE_LOOSE_MOMENT * change);
}

static sm_status fe_solve(kd_engine *s, const resolved_task *t,
                          unsigned released, double change, frame_state *st,
                          frame_report *rep)
{
    frame_options fo;
    frame_options_default(&fo);
    fe_tolerances(&fo, change);
    fo.free_rotations = released;
    char msg[256];
    sm_status status;
    /* A hand distance is a distance in the solved state: place the hands
     * again from it and solve again until it holds (external.h).  A loose
     * solve (change > 0) makes one pass: the next KD iteration places the
     * hands again from its state anyway, and the tight solves that judge
     * convergence and give the answer make every pass. */
    int passes = change > 0.0 ? 0 : EXTERNAL_HAND_MAX_PASSES;
    for (int pass = 0;; pass++) {
        int nl = kd_build_loads(s, t, st, 1);
        s->fe_nloads = nl;
        status = frame_solve(s->model, s->loads, nl, FRAME_ROTATIONS_PRESCRIBED,
                             &fo, st, s->fw, rep, msg, sizeof msg);
        if (status != SM_OK || !t->hands.at_distance || pass >= passes
            || fabs(kd_hand_distance(s, st) - t->hands.distance)
                   <= EXTERNAL_HAND_TOLERANCE)
            break;
    }
    if (status != SM_OK)
        snprintf(s->msg, KD_MSG_LEN, "%s", msg);
    return status;
}

/* Options that shape the KD problem (not the method run after it, nor the
 * tolerances): a warm start needs them unchanged. */
static int same_problem_options(const sm_solver_def *a, const sm_solver_def *b)
{
    return a->wrap == b->wrap && a->wrap_reduction == b->wrap_reduction
           && a->backend == b->backend
           && a->rigid_translation == b->rigid_translation
           && a->cost_exponent == b->cost_exponent
           && a->max_stress_pa == b->max_stress_pa
           && a->rotation_tolerance_rad == b->rotation_tolerance_rad;
}

/* Relative slack of the warm-start angle test: a neighbour exactly
 * warm_start_max_angle_rad away (a 5 deg grid with a 5 deg limit) differs by that
 * angle plus the roundoff of the rotations' sums, and was refused. */
#define KD_WARM_SLACK 1e-9

/* A warm start is used when enabled, a converged analysis that released
 * no vertebra is stored, the options agree and no body rotation differs by
 * more than warm_start_max_angle_rad.  A released neighbour is no start: its
 * neighbours mostly release too, and kd_solve gives a released case the
 * cold answer, so warm they cost a warm run and a cold one. */
static int warm_usable(const kd_engine *s, const double theta[FRAME_NBODY])
{
    if (!(s->def->warm_start_max_angle_rad > 0.0) || !s->warm_valid
        || s->warm_released || !same_problem_options(s->def, &s->warm_def))
        return 0;
    for (int b = 0; b < FRAME_NBODY; b++)
        if (!(fabs(theta[b] - s->warm_theta[b])
              <= s->def->warm_start_max_angle_rad * (1.0 + KD_WARM_SLACK)))
            return 0;
    return 1;
}

/* The fascicles of each level in index order (kd_engine.level_fascicles):
 * share_level stages its own without scanning the whole set. */
static void kd_list_levels(kd_engine *s)
{
    int count[FRAME_NBODY] = {0};
    for (int i = 0; i < s->nmuscle; i++) {
        int b = s->muscles->m[i].insertion_body;
        if (b >= 0 && b < FRAME_NBODY)
            count[b]++;
    }
    s->level_begin[0] = 0;
    for (int b = 0; b < FRAME_NBODY; b++)
        s->level_begin[b + 1] = s->level_begin[b] + count[b];
    int next[FRAME_NBODY];
    memcpy(next, s->level_begin, sizeof next);
    for (int i = 0; i < s->nmuscle; i++) {
        int b = s->muscles->m[i].insertion_body;
        if (b >= 0 && b < FRAME_NBODY)
            s->level_fascicles[next[b]++] = i;
    }
}

/* How a run starts (kd_run, kd_start): from the passive spine, from the
 * stored analysis (kd_solve's warm start: abandoned if it comes to a
 * release), or as a load step of kd_solve_by_load_steps from the answer of
 * the run before it (a step may release vertebrae).  A step reads that answer
 * where the run left it (sol, the fascicles' forces, run_omega), not from
 * the stored analysis: the steps leave the warm start of the user's
 * sequence (sm_solver_set_warm_start) as it was. */
enum { KD_START_COLD = 0, KD_START_WARM = 1, KD_START_STEP = 2 };

/* The translational deformation of the analysis `from`, made at the rigid
 * placement `rigid`, carried over to st's rigid placement (kd_start). */
static void carry_deformation(frame_state *st, const frame_state *from,
                              const frame_state *rigid)
{
    for (int b = 1; b < FRAME_NBODY; b++)
        for (int c = 0; c < 2; c++)
            st->q[b][c] += from->q[b][c] - rigid->q[b][c];
}

/* The starting point of a run: from a cold start every force at its
 * passive lower bound, the spine strain-free, every relaxation factor 1;
 * warm, the stored analysis, or as a load step, the answer the run before
 * it left in sol, the fascicles' forces and run_omega: its translational
 * deformation carried over to the new rigid placement, its forces clamped
 * to the new bounds and its final relaxation factors. */
static void kd_start(kd_engine *s, const double theta[FRAME_NBODY], int from,
                     kd_solution *sol, double omega[FRAME_NBODY])
{
    frame_state before; /* a step's start */
    if (from == KD_START_STEP)
        before = sol->state;
    memset(sol, 0, sizeof *sol);
    kd_list_levels(s);
    frame_forget_tangent(s->fw); /* an analysis is its own (chord steps) */
    for (int i = 0; i < s->nmuscle; i++) {
        muscle_state *x = &s->ms[i];
        x->wrap_set = x->wrap_set_before = x->wrap_hold_set = 0u;
        x->wrap_flips = x->wrap_held = 0;
    }
    frame_state_rigid(s->model, theta, &sol->state);
    const frame_state rigid = sol->state; /* a step's: the same rotations */
    if (from == KD_START_WARM)
        carry_deformation(&sol->state, &s->warm_state, &s->warm_rigid);
    else if (from == KD_START_STEP)
        carry_deformation(&sol->state, &before, &rigid);
    kd_update_geometry(s, &sol->state);
    for (int i = 0; i < s->nmuscle; i++) {
        muscle_state *x = &s->ms[i];
        double f = from == KD_START_STEP ? x->force : x->warm_force;
        x->force = from == KD_START_COLD ? x->lower
                                         : fmin(fmax(f, x->lower), x->upper);
        x->ls_free = 0; /* no load sharing in this run yet */
    }
    const double *w = from == KD_START_STEP ? s->run_omega : s->warm_omega;
    for (int b = 0; b < FRAME_NBODY; b++) {
        omega[b] = from == KD_START_COLD ? 1.0 : w[b];
        s->share_dual[b] = NAN; /* the first sharing starts from the forces */
    }
}

/* The FE solve of an iteration, loose by the latest force change
 * (fe_tolerances; 0: tight); with vertebrae released, a failure means
 * that releasing them gave no answer. */
static sm_status kd_fe_step(kd_engine *s, const resolved_task *t,
                            const kd_release *rel, double change,
                            kd_solution *sol)
{
    sm_status st = fe_solve(s, t, rel->mask, change, &sol->state, &sol->report);
    if (st != SM_OK && rel->mask)
        return kd_release_failed(s, rel,
                                 "the passive spine finds no "
                                 "equilibrium");
    return st;
}

/* Share of the previous step's change the stopping test also asks to be
 * below the tolerance (kd_step_small). */
#define KD_PREVIOUS_SHARE 0.5
/* The same share after a Newton step (kd_step_small). */
#define KD_NEWTON_PREVIOUS_SHARE 0.25
/* Newton steps start once a plain step changed no force by this much (N)
 * (kd_level_needs). */
#define KD_NEWTON_FROM 1000.0

/* The state of one KD run besides the solution: per-level relaxation, the
 * releases, the Newton step's acceleration, the latest sharing's flags. */
typedef struct kd_run_state {
    double omega[FRAME_NBODY];     /* plain steps' relaxation factors */
    double last_step[FRAME_NBODY]; /* each level's latest moment step */
    kd_release rel;
    kd_accel accel;
    kd_jacobian jacobian;
    unsigned newton;        /* levels the latest step moved by Newton */
    double change;          /* largest unrelaxed force change of that step */
    double previous_change; /* that of the step before */
    int saturated;          /* a level lacked moment in it */
    int warm;               /* the run started from the stored analysis */
    int stepping;           /* a load step of kd_solve_by_load_steps: warm,
                             * and it may release */
    int abandoned;          /* warm, and it came to a release: redone cold */
    double found_factor;    /* of the posture bound, kd_fe_half's check */
    int persistent;         /* a level has lacked moment long enough */
    double settle_mark;     /* force change at the last settling check */
} kd_run_state;

/* What each level is asked to add in this step: the moment it lacks (the
 * plain step), or for the levels a Newton step can move (kd_newton_levels),
 * their share of the coupled step (kd_newton.h), relaxed by kd_accel_relax.
 * The KD problem can have more than one answer at low trunk angles (which
 * levels saturate and get released depends on the path), so Newton steps
 * are taken only while no level is saturated or released (the release
 * rules, kd_release.h, were made for the plain iteration's path), and only
 * after a plain step that changed no force by KD_NEWTON_FROM (the first
 * iteration is always plain: the load sharing's free sets, which the step
 * needs, come from it).  Before the load stiffness and the consistent
 * configuration that threshold was 10 N: Newton steps started from the
 * first iteration moved the in vivo case of tests/test_invivo.c (10 deg,
 * 98 N) and 8 bench cases onto another answer; with Newton steps in
 * released runs too, a D4 case of tests/test_kd.c ended infeasible and 8
 * infeasible bench cases became feasible.  With them, 10 N, 100 N and
 * 1000 N give the same status in every analysis of kd_dump all (default
 * and 1e-7 tolerances) and every grid row and the same Takahashi table,
 * in 18,949, 17,450 and 15,681 iterations of kd_dump all; with no
 * threshold a refusal beyond strength (reference grid row 336: 45 deg,
 * 300 N at 600 mm, after a first step of over 1000 N) ended at T12 19.0
 * deg from the posture instead of 16.2 (docs/performance.md).  A Newton step starts from the configuration
 * consistent with the current lines of action (kd_newton_consistent): the
 * spine is moved there and the geometry updated to it (not counted as a
 * wrap contact update), and the step zeroes its predicted reactions.  A
 * Newton step after which the largest residual moment (the predicted one)
 * did not fall is followed by one plain step, from the FE answer as it
 * stands.  Returns the Newton levels. */
static unsigned kd_level_needs(kd_engine *s, const resolved_task *t,
                               kd_solution *sol, kd_run_state *k,
                               double need[FRAME_NBODY])
{
    for (int b = 1; b < FRAME_NBODY; b++)
        need[b] = sol->report.reaction[b][2];
    unsigned levels = 0u;
    int settling = k->change < KD_NEWTON_FROM || k->newton;
    if (settling && !k->saturated && !k->rel.mask)
        levels = kd_newton_levels(s, k->rel.mask);
    kd_consistent c;
    double judged = max_level_reaction(&sol->report, NULL), hand[2];
    if (levels)
        kd_hand_point(t, s->model, &sol->state, hand);
    if (levels && kd_newton_consistent(s, t, sol, hand, &c))
        judged = c.worst;
    else
        levels = 0u;
    kd_accel_judge(&k->accel, k->newton, judged);
    if (kd_accel_paused(&k->accel))
        levels = 0u;
    if (levels) {
        for (int i = 0; i < FRAME_NDOF; i++)
            sol->state.q[i / 3][i % 3] += c.dq[i];
        kd_geometry(s, &sol->state, 0);
        for (int i = 0; i < s->nmuscle; i++)
            kd_fascicle_bounds(s, i, &sol->state);
        for (int b = 1; b < FRAME_NBODY; b++)
            need[b] = c.reaction[b];
        if (!kd_newton_need(s, t, sol, levels, &k->jacobian, c.reaction, need))
            levels = 0u;
    }
    kd_accel_relax(&k->accel, levels, need);
    return levels;
}

/* One load-sharing pass over the levels T12 ... L5 (released ones held at
 * their capacity), each asked for need[b]: a Newton level unrelaxed (its
 * step is relaxed in need), the others relaxed by their own factor.  Sets
 * k's change, saturated and persistent. */
static sm_status kd_share_levels(kd_engine *s, const double need[FRAME_NBODY],
                                 kd_run_state *k)
{
    k->previous_change = k->change;
    k->change = 0.0;
    k->saturated = 0;
    k->persistent = 0;
    for (int b = 1; b < FRAME_NBODY; b++) {
        double step;
        int by_newton = (int)(k->newton >> b & 1u);
        if (kd_released(&k->rel, b)) {
            kd_release_hold(s, &k->rel, b, k->omega[b], &k->change, &step);
        } else {
            sm_status st = share_level(
                s, b, need[b], by_newton ? 1.0 : k->omega[b], &k->change, &step,
                &k->rel.lack[b], &k->rel.capacity[b]);
            if (st != SM_OK)
                return st;
            k->saturated |= k->rel.lack[b] != 0.0;
            k->persistent |= kd_release_track(&k->rel, b);
        }
        if (!by_newton)
            k->omega[b] = next_omega(k->omega[b], step, k->last_step[b]);
        k->last_step[b] = step;
    }
    return SM_OK;
}

/* Whether the forces as they now stand leave every level within the
 * moment tolerance (an FE solve; sol's state and report become its). */
static int kd_final_moment_within(kd_engine *s, const resolved_task *t,
                                  const kd_release *rel, kd_solution *sol)
{
    if (kd_fe_step(s, t, rel, 0.0, sol) != SM_OK)
        return 1; /* the final check after the loop reports it */
    return max_level_reaction(&sol->report, NULL) <= s->def->tol_moment_nm;
}

/* Whether a released run still settles (kd_release.h): within
 * KD_RELEASE_MAX_ITER iterations of its latest release always; after, only
 * if its force change (the larger of the last two steps', which an
 * oscillation alternates) has halved since the check
 * KD_RELEASE_PROGRESS_ITER iterations before.  A released run that
 * converges steadily but slowly then reaches its answer within the
 * iteration cap (upright, 180 N held 550 mm in front, a 100 kg subject:
 * the change was 0.006 N at 150 iterations after the release, which
 * ended it, and it converges in 184); one that cycles still ends here. */
static int kd_release_settling(kd_run_state *k, int it)
{
    int since = it - k->rel.at;
    double progress = fmax(k->change, k->previous_change);
    if (since == KD_RELEASE_MAX_ITER - KD_RELEASE_PROGRESS_ITER)
        k->settle_mark = progress;
    if (since < KD_RELEASE_MAX_ITER
        || (since - KD_RELEASE_MAX_ITER) % KD_RELEASE_PROGRESS_ITER != 0)
        return 1;
    if (!(progress < 0.5 * k->settle_mark))
        return 0;
    k->settle_mark = progress;
    return 1;
}

/* A released run's configuration made consistent with its own geometry.
 * The FE solve takes the fascicles' lines and wrap contacts from the
 * configuration before it (kd_update_geometry), and with vertebrae
 * released that lag is no longer small: their rotations and the thorax's
 * translation are soft, and a few millimetres of it move the global
 * extensors' paths onto or off their wrap points, whose contact forces
 * move the spine back.  Upright with 200 N held 600 mm in front, the FE
 * solve from the geometry of the prescribed posture turned L3 -3.98 deg,
 * the one from the geometry of that answer +1.41 deg: the plain
 * iteration's map has a slope about -1.4 there, and it cycled between the
 * two wrap contact sets ("came and went every iteration") and between
 * extended and flexed upper lumbar vertebrae until a bound ended it.  At
 * the forces of the iteration, the configuration x is therefore solved as
 * the fixed point x = FE(geometry(x)) by Anderson acceleration
 * (anderson.h): every coordinate, translations in units of
 * 1/KD_SETTLE_TRANS_SCALE m, until no coordinate of the FE answer differs
 * from its start by more than the settle tolerance (rad), or KD_SETTLE_MAX
 * FE solves.  Then the load sharing reads the geometry of the configuration
 * it is sharing for, wrap contacts included.
 *
 * The tolerance is KD_SETTLE_TOL once the forces have settled, and looser
 * while they still move: KD_SETTLE_LOOSE (rad) per newton of the latest
 * force change, as the loose FE solves (fe_tolerances).  A configuration
 * settled far below what the next load sharing moves it by is settled in
 * vain; the last iterations, whose change is under 0.005 N, settle as
 * tightly as before.  Settled to 1e-7 throughout, the released runs of
 * kd_dump all made 22,239 settle FE solves; with the loose tolerance 9,903,
 * the tight (1e-7) answers within 2e-7 N of before and the three grids of
 * issue 21 with the same status and error code in every row (5e-6 and
 * 3e-5 per newton turned one refused 600 mm task of the reference grid,
 * 30 deg 300 N, into an answer: a task beyond strength whose outcome
 * depends on the path, docs/performance.md). */
#define KD_SETTLE_MAX 30
#define KD_SETTLE_TOL 1e-7
#define KD_SETTLE_LOOSE 2e-5
/* While the tolerance is loose, an iteration whose FE answer moved the
 * configuration so little that the lag of its geometry, predicted from
 * the latest settle, stays under the tolerance with this factor to spare
 * is not settled (settle_skippable): in the light case the lag of the
 * first settle was 0.012 of the move, and 12 of its 13 released
 * iterations go without (callgrind 1.80 M -> 1.38 M instructions;
 * kd_dump all 2.50 G -> 2.32 G, the tight answers within 2.5e-7 N of
 * base24's, the grids' rows unchanged).  The last iterations (tolerance
 * KD_SETTLE_TOL) always settle: skipped there too, the tight runs of
 * kd_dump all took 50,068 KD iterations instead of 47,585 (heavy flexed
 * lifts 78 instead of 44), the lagged geometry slowing the tail. */
#define KD_SETTLE_SKIP_SAFETY 3.0
#define KD_SETTLE_TRANS_SCALE 10.0
/* The plain step's mixing: half, which alone makes a slope of -1 (a
 * period-2 cycle) converge; the history does the rest. */
#define KD_SETTLE_BETA 0.5

static void settle_coordinates(const frame_state *st, double *x)
{
    for (int b = 0; b < FRAME_NBODY; b++)
        for (int c = 0; c < 3; c++)
            x[3 * b + c] = st->q[b][c] * (c < 2 ? KD_SETTLE_TRANS_SCALE : 1.0);
}

static void settle_state(const double *x, frame_state *st)
{
    for (int b = 0; b < FRAME_NBODY; b++)
        for (int c = 0; c < 3; c++)
            st->q[b][c] = x[3 * b + c] / (c < 2 ? KD_SETTLE_TRANS_SCALE : 1.0);
}

/* g = FE answer - start, in settle_coordinates; returns max |g|. */
static double settle_residual(const frame_state *answer, const double *x,
                              double *g)
{
    double fx[FRAME_NDOF], worst = 0.0;
    settle_coordinates(answer, fx);
    for (int i = 0; i < FRAME_NDOF; i++) {
        g[i] = fx[i] - x[i];
        worst = fmax(worst, fabs(g[i]));
    }
    return worst;
}

/* The settle tolerance (rad) at the latest force change (N). */
static double settle_tolerance(double change)
{
    if (!isfinite(change))
        return KD_SETTLE_TOL;
    return fmax(KD_SETTLE_TOL, KD_SETTLE_LOOSE * change);
}

/* sol holds the FE answer from the previous geometry; on return the
 * configuration settled to settle_tolerance(change) (geometry not yet
 * updated to it).  An FE failure at a trial configuration after the first
 * keeps the last answer: the iteration goes on from it, and its own FE
 * solves judge it. */
static sm_status kd_settle_released(kd_engine *s, const resolved_task *t,
                                    kd_release *rel, double change, double move,
                                    kd_solution *sol)
{
    double tol = settle_tolerance(change);
    anderson acc;
    anderson_init(&acc, FRAME_NDOF, KD_SETTLE_BETA);
    double x[FRAME_NDOF], g[FRAME_NDOF];
    settle_coordinates(&sol->state, x);
    kd_solution trial = *sol;
    for (int n = 0; n < KD_SETTLE_MAX; n++) {
        settle_state(x, &trial.state);
        kd_geometry(s, &trial.state, 0);
        sm_status st = fe_solve(s, t, rel->mask, 0.0, &trial.state,
                                &trial.report);
        if (st != SM_OK)
            return n == 0 ? kd_release_failed(s, rel,
                                              "the passive spine finds no "
                                              "equilibrium")
                          : SM_OK;
        *sol = trial;
        double lag = settle_residual(&trial.state, x, g);
        if (n == 0) { /* the lag of the FE answer's own geometry */
            rel->lag_mask = move > 0.0 ? rel->mask : 0u;
            rel->lag_ratio = move > 0.0 ? lag / move : 0.0;
        }
        if (lag <= tol)
            break;
        anderson_next(&acc, x, g);
    }
    return SM_OK;
}

/* The largest coordinate difference of two states, in settle_coordinates. */
static double settle_move(const frame_state *a, const frame_state *b)
{
    double xa[FRAME_NDOF], xb[FRAME_NDOF], worst = 0.0;
    settle_coordinates(a, xa);
    settle_coordinates(b, xb);
    for (int i = 0; i < FRAME_NDOF; i++)
        worst = fmax(worst, fabs(xa[i] - xb[i]));
    return worst;
}

/* Whether the FE answer st, which moved the configuration by `move` from
 * where the geometry was made, may go without settling: the lag its own
 * geometry would show, predicted from the latest settle's lag per unit of
 * move with the same vertebrae released and KD_SETTLE_SKIP_SAFETY to
 * spare, is within the settle tolerance, and no fascicle's wrap contact
 * set changes at st (a contact that comes or goes is the discontinuity
 * the settling is for, and no ratio predicts it).  When it may, the
 * fascicles' geometry is made at st as kd_update_geometry makes it, and 1
 * returned. */
static int settle_skippable(kd_engine *s, const kd_release *rel, double tol,
                            double move, const frame_state *st)
{
    if (rel->lag_mask != rel->mask || !(tol > KD_SETTLE_TOL)
        || KD_SETTLE_SKIP_SAFETY * rel->lag_ratio * move > tol)
        return 0;
    kd_geometry(s, st, 0);
    for (int i = 0; i < s->nmuscle; i++) {
        const muscle_state *x = &s->ms[i];
        if (!x->wrap_held && s->muscles->m[i].wraps
            && wrap_contact_set(&x->path) != x->wrap_set)
            return 0;
    }
    /* the rest of kd_update_geometry at st (every contact set is the one
     * before, so it is tracked as unchanged) */
    kd_track_and_bound(s, st);
    return 1;
}

/* The settling of a released iteration's FE answer sol (kd_settle_released
 * unless settle_skippable); *geometry_made is set when the fascicles'
 * geometry is already that of the answer. */
static sm_status kd_settle_step(kd_engine *s, const resolved_task *t,
                                kd_release *rel, double change,
                                kd_solution *sol, int *geometry_made)
{
    double move = settle_move(&rel->geometry_at, &sol->state);
    *geometry_made = settle_skippable(s, rel, settle_tolerance(change), move,
                                      &sol->state);
    if (*geometry_made)
        return SM_OK;
    return kd_settle_released(s, t, rel, change, move, sol);
}

/* The FE half of an iteration: the FE solve with the current forces, the
 * released vertebrae checked against their allowance, and the geometry of
 * the new configuration (kd_level_needs judges the Newton step).  *reaction receives the largest residual moment. */
static sm_status kd_fe_half(kd_engine *s, const resolved_task *t,
                            const double theta[FRAME_NBODY], int it,
                            kd_run_state *k, kd_solution *sol, double *reaction)
{
    if (k->rel.mask && !kd_release_settling(k, it))
        return kd_release_unsettled(s, &k->rel);
    sm_status st = kd_fe_step(s, t, &k->rel, k->change, sol);
    int geometry_made = 0;
    if (st == SM_OK && k->rel.mask)
        st = kd_settle_step(s, t, &k->rel, k->change, sol, &geometry_made);
    if (st != SM_OK)
        return st;
    if (k->rel.mask
        && kd_release_check(s, &k->rel, &sol->state, theta, k->found_factor)
               != SM_OK)
        return SM_E_INFEASIBLE;
    *reaction = max_level_reaction(&sol->report, NULL);
    /* geometry of the new configuration; the reactions were computed with
     * the previous forces, so each level needs what it lacked */
    if (!geometry_made)
        kd_update_geometry(s, &sol->state);
    k->rel.geometry_at = sol->state;
    return SM_OK;
}

/* A level still saturated once the forces have (nearly) settled, or for
 * long, cannot hold its prescribed rotation with muscle alone: release it
 * (kd_release.h).  Returns 1 when the iteration goes on released, 0 when
 * releasing is not tried or it would go too far (*stop set: the message
 * says how far). */
static int kd_try_release(kd_engine *s, kd_run_state *k, const kd_solution *sol,
                          int it, int *stop)
{
    int settled = k->change < fmax(s->def->tol_force_n, KD_RELEASE_SETTLED);
    if (!k->saturated || !(s->def->rotation_tolerance_rad > 0.0)
        || !(settled || k->persistent))
        return 0;
    if (k->warm && !k->stepping) {
        /* kd_solve gives a released case the cold answer (which vertebrae
         * saturate first depends on the path): stop here rather than
         * after a whole released warm run */
        k->abandoned = 1;
        *stop = 1;
        return 0;
    }

    /* kd_release_levels estimates from the FE tangent's rotational
     * diagonal: the FE reports it at this solution (frame_solve builds no
     * tangent at a converged iterate) */
    double k_rot[FRAME_NBODY];
    frame_rotation_stiffness(s->model, s->loads, s->fe_nloads, &sol->state,
                             s->fw, k_rot);
    if (!kd_release_levels(s, &k->rel, k_rot, it,
                           settled ? 0 : KD_RELEASE_PERSIST)) {
        *stop = 1;
        return 0;
    }
    k->saturated = 0;
    return 1;
}

/* The stopping test on the step just taken.  The change of one step can
 * be small by chance in a sequence that oscillates (relaxation factors
 * halving, Newton steps alternating in sign) and converges slowly, and
 * stopping there left the bench sweep up to 2.3e-3 N from a 1e-9
 * reference: half the change of the step before must pass too.  A Newton
 * step's change is scaled back to the full step (it may be relaxed) and
 * judged against KD_NEWTON_TOL_SHARE of the tolerance, with a quarter of
 * the change before it: its tail converges superlinearly (kd_newton.h). */
static int kd_step_small(const kd_engine *s, const kd_run_state *k,
                         double reaction)
{
    double judged = fmax(k->change, KD_PREVIOUS_SHARE * k->previous_change);
    if (k->newton)
        judged = fmax(k->change / fmin(1.0, k->accel.factor),
                      KD_NEWTON_PREVIOUS_SHARE * k->previous_change)
                 / KD_NEWTON_TOL_SHARE;
    return judged < s->def->tol_force_n
           && (reaction < s->def->tol_moment_nm || k->saturated);
}

/* At a small step: 1 when the run has converged (sol->converged set, or
 * a level still saturated: then infeasible), 0 when it must go on. */
static int kd_accept(kd_engine *s, const resolved_task *t,
                     const double theta[FRAME_NBODY], int it, kd_run_state *k,
                     kd_solution *sol)
{
    /* a release made on a passing saturation shows as a vertebra turned
     * the way its held muscles pull: give it back to them */
    if (!k->saturated
        && kd_release_undo_passing(&k->rel, &sol->state, theta, it))
        return 0;
    /* the last relaxed step moved every force by less than the tolerance,
     * but many fascicles (thousands in a model file) can still add up to a
     * moment above it: iterate on then */
    if (!k->saturated && !kd_final_moment_within(s, t, &k->rel, sol))
        return 0;
    sol->converged = !k->saturated;
    return 1;
}

/* One KD iteration: FE solve, load sharing, then a release or the
 * stopping test.  *stop is set when the run ends. */
static sm_status kd_iteration(kd_engine *s, const resolved_task *t,
                              const double theta[FRAME_NBODY], int it,
                              kd_run_state *k, kd_solution *sol, int *stop)
{
    double reaction = INFINITY;
    sm_status st = kd_fe_half(s, t, theta, it, k, sol, &reaction);
    if (st != SM_OK)
        return st;
    double need[FRAME_NBODY];
    k->newton = kd_level_needs(s, t, sol, k, need);
    st = kd_share_levels(s, need, k);
    if (st != SM_OK)
        return st;
    sol->iterations = it;
    if (kd_try_release(s, k, sol, it, stop) || *stop)
        return SM_OK;
    if (kd_step_small(s, k, reaction))
        *stop = kd_accept(s, t, theta, it, k, sol);
    return SM_OK;
}

/* The message of a run that reached the iteration cap; with a level
 * still lacking moment then, what share_level said of it follows. */
static void kd_noconverge_message(kd_engine *s, const kd_solution *sol,
                                  int saturated)
{
    char lacking[KD_MSG_LEN];
    snprintf(lacking, sizeof lacking, "%s", saturated ? s->msg : "");
    snprintf(
        s->msg, KD_MSG_LEN,
        "kinematics-driven iteration did not converge in %d "
        "iterations (largest residual moment %.3g N m, force %.3g N)%s%.300s",
        sol->iterations, sol->residual_moment, sol->residual_force,
        saturated ? "; still saturated then: " : "", lacking);
}

/* A fascicle whose contact set was held (kd_track_wrap_flips) must end
 * within KD_WRAP_HOLD_TOL of the contact rule; SM_E_NOCONVERGE names it
 * otherwise. */
static sm_status kd_wrap_hold_check(kd_engine *s, const frame_state *st)
{
    frame_pose pose;
    frame_pose_of(st, &pose);
    for (int i = 0; i < s->nmuscle; i++) {
        const muscle_state *x = &s->ms[i];
        if (!x->wrap_held)
            continue;
        double v = wrap_violation(&s->muscles->m[i], &pose, s->def->wrap,
                                  s->def->wrap_reduction, &x->path);
        if (v > KD_WRAP_HOLD_TOL) {
            snprintf(s->msg, KD_MSG_LEN,
                     "%s: its wrap contacts came and went every iteration; "
                     "held, its path ends %.2f mm from the critical lever "
                     "arm, beyond %.2f mm",
                     s->muscles->m[i].name, 1e3 * v, 1e3 * KD_WRAP_HOLD_TOL);
            return SM_E_NOCONVERGE;
        }
    }
    return SM_OK;
}

/* Converged means the equilibrium residuals meet the tolerances: a run
 * that reached the iteration cap with no level lacking moment, whose final
 * FE solve leaves every level's residual moment within tol_moment and
 * every free translation within tol_force, is an answer (the forces hold
 * the prescribed posture to the tolerances), whatever its last force
 * change.  The stopping test (kd_step_small) asks more, a settled change,
 * to stop early; at the cap a run whose load sharing still moved forces
 * by 0.01 N with residual moments of 3e-5 N m failed "did not converge"
 * (issue 21, R3). */
static int kd_residuals_within(const kd_engine *s, const kd_run_state *k,
                               const kd_solution *sol)
{
    return !k->saturated && sol->residual_moment <= s->def->tol_moment_nm
           && sol->residual_force <= s->def->tol_force_n;
}

/* After the loop: the final equilibrium check with the final forces at the
 * final geometry, the residuals and deviations, and the run's status. */
static sm_status kd_finish(kd_engine *s, const resolved_task *t,
                           const double theta[FRAME_NBODY],
                           const kd_run_state *k, int stopped, kd_solution *sol)
{
    memcpy(s->run_omega, k->omega, sizeof k->omega); /* kept if converged */
    sm_status st = kd_fe_step(s, t, &k->rel, 0.0, sol);
    if (st != SM_OK)
        return st;
    sol->residual_moment = max_level_reaction(&sol->report,
                                              sol->level_residual);
    sol->residual_force = sol->report.residual_force;
    sol->released = k->rel.mask;
    for (int b = 1; b < FRAME_NBODY; b++)
        sol->deviation[b] = kd_released(&k->rel, b)
                                ? sol->state.q[b][2] - theta[b]
                                : 0.0;
    /* Infeasible only when the iteration stopped on it (a release refused
     * or a level saturated at a settled step); a level saturated when the
     * iteration cap came is a run cut short, not a proof. */
    if (k->saturated && stopped)
        return SM_E_INFEASIBLE; /* errmsg names the level */
    if (!sol->converged && kd_residuals_within(s, k, sol))
        sol->converged = 1;
    if (!sol->converged) {
        kd_noconverge_message(s, sol, k->saturated);
        return SM_E_NOCONVERGE;
    }
    st = kd_wrap_hold_check(s, &sol->state);
    if (st != SM_OK)
        return st;
    return kd_release_check(s, &k->rel, &sol->state, theta, 1.0);
}

/* The KD iteration from kd_start's point (kd_iteration, kd_finish);
 * released vertebrae found found_factor times beyond the posture bound
 * during the iteration end it (KD_RELEASE_ABORT_FOUND, or in a load step
 * short of the full load KD_STEP_ABORT_FOUND). */
static sm_status kd_run(kd_engine *s, const resolved_task *t,
                        const double theta[FRAME_NBODY], int from,
                        double found_factor, kd_solution *sol)
{
    kd_run_state k;
    memset(&k, 0, sizeof k);
    kd_accel_init(&k.accel);
    kd_start(s, theta, from, sol, k.omega);
    k.warm = from != KD_START_COLD;
    k.stepping = from == KD_START_STEP;
    k.found_factor = found_factor;
    int stop = 0;
    for (int it = 1; it <= s->def->max_iter && !stop; it++) {
        sm_status st = kd_iteration(s, t, theta, it, &k, sol, &stop);
        if (st != SM_OK)
            return st;
    }
    if (k.abandoned)
        return SM_E_INFEASIBLE; /* kd_solve starts again cold */
    return kd_finish(s, t, theta, &k, stop, sol);
}

/* The analysis of the stored start (kd_solve's warm-start cache) becomes
 * the one in sol: the next warm run starts from it. */
static void kd_store_start(kd_engine *s, const double theta[FRAME_NBODY],
                           const kd_solution *sol)
{
    s->warm_valid = 1;
    s->warm_def = *s->def;
    memcpy(s->warm_theta, theta, sizeof s->warm_theta);
    frame_state_rigid(s->model, theta, &s->warm_rigid);
    s->warm_state = sol->state;
    memcpy(s->warm_omega, s->run_omega, sizeof s->warm_omega);
    s->warm_released = sol->released;
    for (int i = 0; i < s->nmuscle; i++)
        s->ms[i].warm_force = s->ms[i].force;
}

/* The load steps of kd_solve_by_load_steps, as fractions of the hand
 * load.  Halving a failing step instead (down to 1/32, at most 12 runs)
 * answered 2 more of the 24,453-task grid of docs/model.md 8.5, the
 * refusals' CPU time going from 79 s to 245 s. */
static const double kd_load_steps[] = {0.5, 0.75, 0.9, 1.0};

/* Which vertebrae a run releases, and so whether it answers, depends on
 * its path (docs/model.md 8): a cold run may end on a level that only a
 * transient of its iteration drove to its capacity (a 100 kg man at 15 deg
 * holding 295 N 600 mm out is answered with T12 at 76 % of its capacity;
 * with 300 N the cold run released T12 at 100.2 % and it turned away).
 * Before refusing, the task is solved again in load steps, each run
 * starting from the answer of the step before: an answer so found is an
 * equilibrium of the task within every bound, which disproves the
 * refusal.  Any failing step ends it; one short of the full load fails
 * already where its released vertebrae pass the posture bound itself
 * (KD_STEP_ABORT_FOUND). */
static sm_status kd_solve_by_load_steps(kd_engine *s, const resolved_task *t,
                                        kd_solution *sol)
{
    resolved_task step = *t;
    size_t n = sizeof kd_load_steps / sizeof kd_load_steps[0];
    for (size_t k = 0; k < n; k++) {
        step.hand_load = kd_load_steps[k] * t->hand_load;
        double found = kd_load_steps[k] < 1.0 ? KD_STEP_ABORT_FOUND
                                              : KD_RELEASE_ABORT_FOUND;
        sm_status st = kd_run(s, &step, t->theta,
                              k == 0 ? KD_START_COLD : KD_START_STEP, found,
                              sol);
        if (st != SM_OK)
            return st;
    }
    return SM_OK;
}

/* A refusal of a task with a hand load is tried again in load steps
 * (kd_solve_by_load_steps); when they fail too, the first run's refusal
 * stands: its message, failure record and solution, and the warm start
 * stored before the task, which the steps do not touch (kd_start), is the
 * next task's as it was without them.  A run without convergence is
 * not: the iteration cap is the user's (sm_solver_set_tolerance), and
 * the steps' runs would take it several times over. */
static sm_status kd_retry_by_load_steps(kd_engine *s, const resolved_task *t,
                                        sm_status first, kd_solution *sol)
{
    if (first != SM_E_INFEASIBLE || !(t->hand_load > 0.0))
        return first;
    char msg[KD_MSG_LEN];
    memcpy(msg, s->msg, sizeof msg);
    solver_failure failure = *s->failure;
    kd_solution refused = *sol;
    sm_status st = kd_solve_by_load_steps(s, t, sol);
    if (st == SM_OK)
        return SM_OK;
    memcpy(s->msg, msg, sizeof msg);
    *s->failure = failure;
    *sol = refused;
    return first;
}

sm_status kd_solve(kd_engine *s, const resolved_task *t, kd_solution *sol)
{
    s->muscles = t->muscles; /* the fascicles the states belong to */
    const double *theta = t->theta;
    int warm = warm_usable(s, theta);
    sm_status st = kd_run(s, t, theta, warm ? KD_START_WARM : KD_START_COLD,
                          KD_RELEASE_ABORT_FOUND, sol);
    /* A failed warm start gives the cold answer, as if none.  So does one
     * that released a vertebra: which vertebrae saturate first depends on
     * the path, and a different set is a different answer. */
    if (warm && (st != SM_OK || sol->released))
        st = kd_run(s, t, theta, KD_START_COLD, KD_RELEASE_ABORT_FOUND, sol);
    if (st != SM_OK) /* the refusal's demands: the first run's state */
        failure_note_levels(s->failure, s);
    st = kd_retry_by_load_steps(s, t, st, sol);
    if (st == SM_OK && s->def->warm_start_max_angle_rad > 0.0)
        kd_store_start(s, theta, sol);
    return st;
}

void kd_fill_external(const kd_engine *s, const resolved_task *t,
                      const kd_solution *sol, sm_result *r)
{
    double hand[2], moment[SM_LEVEL_COUNT];
    frame_point(&sol->state, SM_BODY_T12, s->hand_offset, hand);
    double distance = external_l5s1_distance(s->model, &sol->state, hand);
    external_moments(t, s->model, &sol->state, hand, moment);
    result_set_external(r, distance, moment);
}

void kd_fill_result(const kd_engine *s, const kd_solution *sol, sm_result *r)
{
    result_set_convergence(r, sol->iterations, sol->converged,
                           sol->residual_moment, sol->residual_force);
    for (int b = 0; b < FRAME_NBODY; b++) {
        const double *rb = sol->report.reaction[b];
        result_set_body(r, b, sol->deviation[b], rb[2],
                        fmax(fabs(rb[0]), fabs(rb[1])));
    }
    for (int l = 0; l < SM_LEVEL_COUNT; l++) {
        double sgen[3];
        frame_segment_loads(s->model, &sol->state, l, NULL, sgen, NULL);
        result_set_disc(r, l, sgen[0], -sgen[1], sgen[2]);
    }
    for (int b = 0; b < FRAME_NBODY; b++) {
        sm_pose p;
        p.x_m = sol->state.q[b][0];
        p.z_m = sol->state.q[b][1];
        p.theta_rad = sol->state.q[b][2];
        p.dx_m = p.x_m - s->model->node[b][0];
        p.dz_m = p.z_m - s->model->node[b][1];
        result_set_pose(r, b, &p);
    }
    result_clear_contacts(r);
    for (int i = 0; i < s->nmuscle; i++) {
        const muscle_def *m = &s->muscles->m[i];
        const muscle_state *x = &s->ms[i];
        result_set_muscle_names(r, i, m->name,
                                m->insertion_body == SM_BODY_T12
                                    ? "thorax"
                                    : body_label(m->insertion_body));
        result_set_muscle_forces(r, i, x->force, x->passive, x->path.length,
                                 x->force
                                     <= x->lower + 1e-6 * (1.0 + x->lower));
        const double(*f)[2] = x->unit; /* made with the path (kd_engine.h) */
        for (int j = 0; j < x->path.npts; j++)
            if (x->path.wrap_level[j] >= 0)
                result_add_contact(r, m->name,
                                   body_label(x->path.wrap_level[j]),
                                   x->force * f[j][0], x->force * f[j][1]);
    }
}
