/* The failure record of a solver (failure.h) and the public getters of
 * spinemech.h's failure codes: which kind of failure the latest call was
 * and, for a refused analysis, a plain reason first, the level, the demand
 * and the net external moment of the task. */
#include "failure.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "demand.h"
#include "error.h"
#include "kd_release.h"
#include "names.h"
#include "solver.h"

static double deg(double rad) { return rad * 180.0 / SM_PI; }

/* snprintf through the library's one formatter (error.c): a reason or a
 * message cut at its buffer's end is still a whole C string. */
static void put(char *buf, size_t size, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static void put(char *buf, size_t size, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    sm_vformat(buf, size, fmt, ap);
    va_end(ap);
}

void failure_clear(solver_failure *f)
{
    memset(f, 0, sizeof *f);
    f->code = SM_FAILURE_NONE;
    f->body = -1;
    f->segment_body = -1;
    f->strength_body = -1;
}

void failure_set_status(solver_failure *f, sm_status status)
{
    failure_clear(f);
    f->code = sm_failure_code_of_status(status);
}

void failure_note_shortfall(solver_failure *f, int body, double required,
                            double capacity)
{
    f->body = body;
    f->required = required;
    /* the threshold of kd_shortfall_text's "no fascicle gives that
     * direction", so the demand and the message agree */
    f->demand = fabs(capacity) < KD_CAPACITY_NONE_NM || required * capacity <= 0
                    ? INFINITY
                    : required / capacity;
    f->posture = 0;
    f->segment_body = -1;
}

void failure_note_posture(solver_failure *f, int body, int segment_body,
                          double deviation, double tolerance)
{
    f->body = body;
    f->posture = 1;
    f->segment_body = segment_body;
    f->deviation = deviation;
    f->tolerance = tolerance;
}

void failure_note_levels(solver_failure *f, const kd_engine *s)
{
    for (int b = SM_BODY_L5; b < FRAME_NBODY; b++)
        f->level_demand[b] = demand_level(s, b);
}

void failure_note_external(solver_failure *f, double external_nm)
{
    f->external_nm = external_nm;
    f->has_external = isfinite(f->external_nm);
}

/* The refusal's strength demand: the refused level's required moment over
 * its capacity where its fascicles give that way (> 1, the largest), else
 * the largest demand of a level in the state the first KD run ended in
 * (failure_note_levels), the lowest of equal ones: where no fascicle gives the way a level lacked,
 * the muscles that do carry the task (the thorax's global extensors, L5's
 * locals) say how far from their capacity it lies (docs/model.md 9). */
static void refusal_strength_demand(solver_failure *f)
{
    f->strength_body = -1;
    f->strength_demand = NAN;
    if (isfinite(f->demand)) {
        f->strength_body = f->body;
        f->strength_demand = f->demand;
        return;
    }
    if (!f->has_external)
        return;
    for (int b = SM_BODY_L5; b < FRAME_NBODY; b++)
        if (f->strength_body < 0 || f->level_demand[b] > f->strength_demand) {
            f->strength_body = b;
            f->strength_demand = f->level_demand[b];
        }
}

/* "the task needs 126 % of the back muscles' capacity at L5" (a level
 * whose fascicles give the way it lacked). */
static void demand_clause(const solver_failure *f, char *buf, size_t size)
{
    int decimals = 0;
    double shown = demand_percent_shown(100.0 * f->demand, &decimals);
    put(buf, size, "the task needs %.*f %% of the %s capacity at %s", decimals,
        shown, f->required < 0.0 ? "back muscles'" : "trunk flexors'",
        body_label(f->body));
}

/* Where no fascicle inserted on the level gives the way it lacked: that,
 * and the refusal's strength demand (the muscles that carry the task). */
static void no_direction_clause(const solver_failure *f, char *buf, size_t size)
{
    char share[112] = "";
    int decimals = 0;
    double shown = demand_percent_shown(100.0 * f->strength_demand, &decimals);
    /* a level at its capacity (relaxed steps leave it within 0.5 %) may
     * have been short of more when the iteration stopped: say so */
    if (f->strength_body >= 0)
        put(share, sizeof share,
            " (the muscles work at %.*f %% of their capacity at most, at "
            "%s%s)",
            decimals, shown, body_label(f->strength_body),
            f->strength_demand >= 0.995 ? ", all they can give there" : "");
    put(buf, size,
        "no muscle inserted on %s gives the %s the task needs there%s",
        body_label(f->body), f->required < 0.0 ? "extension" : "flexion",
        share);
}

/* "turn T12 8.7 deg" or "bend the T12-L1 segment 8.7 deg" */
static void departure_clause(const solver_failure *f, char *buf, size_t size)
{
    if (f->segment_body >= 0)
        put(buf, size, "bend the %s-%s segment %.1f deg",
            body_label(f->segment_body), body_label(f->segment_body - 1),
            deg(fabs(f->deviation)));
    else
        put(buf, size, "turn %s %.1f deg", body_label(f->body),
            deg(fabs(f->deviation)));
}

/* The plain reason of a refusal on a level: the posture bound first when
 * the level's fascicles give none of the way it lacked (the posture, not
 * their strength, is what the task is beyond), the demand first
 * otherwise. */
static void refusal_reason(const solver_failure *f, char *r, size_t n)
{
    int strength = isfinite(f->demand);
    int bound = f->code == SM_FAILURE_POSTURE_BOUND;
    char head[200];
    if (strength)
        demand_clause(f, head, sizeof head);
    else
        no_direction_clause(f, head, sizeof head);
    const char *verdict = strength ? "the lift is beyond this subject's "
                                     "strength in this posture"
                                   : "the lift cannot be held in this "
                                     "posture";
    char turn[64] = "";
    if (bound && isfinite(f->deviation))
        departure_clause(f, turn, sizeof turn);
    if (bound && isfinite(f->deviation) && !strength)
        put(r, n,
            "the spine would have to %s from the posture, beyond the %.1f "
            "deg bound: %s; %s",
            turn, deg(f->tolerance), head, verdict);
    else if (bound && isfinite(f->deviation))
        put(r, n,
            "%s, and the spine would have to %s from the posture, beyond "
            "the %.1f deg bound: %s",
            head, turn, deg(f->tolerance), verdict);
    else if (bound)
        put(r, n,
            "%s, and the spine has no stiffness there to carry the rest: %s",
            head, verdict);
    else
        put(r, n, "%s: %s", head, verdict);
}

static void compose_reason(solver_failure *f)
{
    f->reason[0] = '\0';
    if (f->code == SM_FAILURE_NO_CONVERGENCE)
        put(f->reason, sizeof f->reason,
            "the analysis found no answer for this task (no "
            "convergence)");
    else if ((f->code == SM_FAILURE_BEYOND_STRENGTH
              || f->code == SM_FAILURE_POSTURE_BOUND)
             && f->body >= 0)
        refusal_reason(f, f->reason, sizeof f->reason);
}

void failure_finish(sm_solver *s, sm_status status)
{
    solver_failure *f = &s->failure;
    f->code = sm_failure_code_of_status(status);
    if (status == SM_E_INFEASIBLE && f->posture)
        f->code = SM_FAILURE_POSTURE_BOUND;
    if (f->code != SM_FAILURE_BEYOND_STRENGTH
        && f->code != SM_FAILURE_POSTURE_BOUND)
        f->body = -1; /* a note of a saturation recovered from */
    else if (f->body >= 0)
        refusal_strength_demand(f);
    compose_reason(f);
    if (f->reason[0] == '\0')
        return;
    char detail[sizeof s->errmsg];
    put(detail, sizeof detail, "%s", s->errmsg);
    char external[80] = "";
    if (f->has_external)
        put(external, sizeof external,
            " (net external moment %.1f N m at L5-S1)", f->external_nm);
    put(s->errmsg, sizeof s->errmsg, "%s%s; detail: %s", f->reason, external,
        detail);
}

/* ---- public getters (spinemech.h) -------------------------------------- */

/* A refusal on a level (beyond_strength, posture_bound). */
static int names_level(const sm_solver *s)
{
    return s && s->failure.body >= 0
           && (s->failure.code == SM_FAILURE_BEYOND_STRENGTH
               || s->failure.code == SM_FAILURE_POSTURE_BOUND);
}

sm_failure_code sm_solver_failure_code(const sm_solver *s)
{
    return s ? s->failure.code : SM_FAILURE_INVALID_INPUT;
}

const char *sm_solver_failure_reason(const sm_solver *s)
{
    return s ? s->failure.reason : "";
}

sm_status sm_solver_failure_level(const sm_solver *s, sm_body *body,
                                  double *demand)
{
    if (!names_level(s))
        return SM_E_INVALID;
    if (body)
        *body = (sm_body)s->failure.body;
    if (demand)
        *demand = s->failure.demand;
    return SM_OK;
}

sm_status sm_solver_failure_external_moment(const sm_solver *s,
                                            double *moment_nm)
{
    if (!s || !moment_nm || !s->failure.has_external)
        return SM_E_INVALID;
    *moment_nm = s->failure.external_nm;
    return SM_OK;
}

sm_status sm_solver_failure_strength_demand(const sm_solver *s,
                                            double *fraction, sm_body *body)
{
    if (!names_level(s) || s->failure.strength_body < 0)
        return SM_E_INVALID;
    if (fraction)
        *fraction = s->failure.strength_demand;
    if (body)
        *body = (sm_body)s->failure.strength_body;
    return SM_OK;
}

sm_status sm_solver_failure_posture(const sm_solver *s, double *departure,
                                    double *bound, sm_body *body)
{
    if (!names_level(s) || s->failure.code != SM_FAILURE_POSTURE_BOUND
        || !isfinite(s->failure.deviation))
        return SM_E_INVALID;
    /* signed as noted: the departure the iteration found, or the one the
     * FE tangent predicted the way the level's muscles pull */
    if (departure)
        *departure = s->failure.deviation;
    if (bound)
        *bound = s->failure.tolerance;
    if (body)
        *body = (sm_body)s->failure.body;
    return SM_OK;
}
