/* Released vertebrae of the KD iteration (kd_release.h): when a level is
 * released, holding it at the capacity its fascicles lacked, undoing a
 * release that turned out passing, and the messages that name the level. */
#include "kd_release.h"

#include <math.h>
#include <stdio.h>

#include "demand.h"
#include "names.h"

static double deg(double rad) { return rad * 180.0 / SM_PI; }

void kd_shortfall_text(char *buf, size_t size, int body, double required,
                       double capacity)
{
    if (fabs(capacity) < KD_CAPACITY_NONE_NM)
        snprintf(buf, size,
                 "%s: required moment %.1f N m exceeds the capacity %.1f N m "
                 "of the fascicles inserted there (no fascicle inserted "
                 "there gives that direction)",
                 body_label(body), required, capacity);
    else {
        /* demand_percent_shown: beyond the capacity never reads 100 % */
        int decimals = 0;
        double shown = demand_percent_shown(100.0 * required / capacity,
                                            &decimals);
        snprintf(buf, size,
                 "%s: required moment %.1f N m exceeds the capacity %.1f N m "
                 "of the fascicles inserted there (%.*f %% of it)",
                 body_label(body), required, capacity, decimals, shown);
    }
}

/* kd_shortfall_text ", and <tail>" in the solver's message. */
static void shortfall_message(kd_engine *s, const kd_release *r, int body,
                              const char *tail)
{
    char head[200];
    kd_shortfall_text(head, sizeof head, body,
                      r->capacity[body] + r->lack[body], r->capacity[body]);
    failure_note_shortfall(s->failure, body, r->capacity[body] + r->lack[body],
                           r->capacity[body]);
    snprintf(s->msg, KD_MSG_LEN, "%s, and %s", head, tail);
}

/* A level about to be released: it lacks moment now, is not released yet
 * (a released level's lack is frozen) and was never undone. */
static int release_candidate(const kd_release *r, int body, int min_persist)
{
    return r->lack[body] != 0.0 && !kd_released(r, body)
           && !(r->final >> body & 1u) && r->persist[body] >= min_persist;
}

int kd_release_track(kd_release *r, int body)
{
    double lack = r->lack[body];
    if (lack == 0.0) /* an iteration in between does not reset the count */
        return 0;
    int same = r->persist[body] > 0
               && (lack > 0.0) == (r->persist_high[body] != 0);
    r->persist[body] = same ? r->persist[body] + 1 : 1;
    r->persist_high[body] = lack > 0.0;
    return release_candidate(r, body, KD_RELEASE_PERSIST);
}

/* The first-order deviation of a level that lacks moment is its shortfall
 * over the diagonal of the FE tangent in its rotation.  That diagonal
 * ignores the coupling with the free translations, which makes the spine
 * softer: in the bench_kd sweep the final deviation was a median 1.4 times
 * this estimate (260 of 270 releases above it), so the KD_RELEASE_ABORT
 * estimate stands for about four tolerances of real deviation. */
int kd_release_levels(kd_engine *s, kd_release *r,
                      const double k_rot[FRAME_NBODY], int it, int min_persist)
{
    int any = 0;
    for (int b = 1; b < FRAME_NBODY; b++) {
        if (!release_candidate(r, b, min_persist))
            continue;
        any = 1;
        double k = k_rot[b];
        double estimate = k > 0.0 ? fabs(r->lack[b]) / k : INFINITY;
        if (estimate <= KD_RELEASE_ABORT * s->def->rotation_tolerance_rad)
            continue;
        char tail[160];
        if (!isfinite(estimate)) /* a tangent without rotational stiffness */
            snprintf(tail, sizeof tail,
                     "the passive spine has no rotational stiffness there to "
                     "carry the rest");
        else
            snprintf(tail, sizeof tail,
                     "the passive spine would carry the rest about %.1f deg "
                     "from the prescribed rotation, beyond the tolerance of "
                     "%.2f deg",
                     deg(estimate), deg(s->def->rotation_tolerance_rad));
        shortfall_message(s, r, b, tail);
        /* it would turn the way its muscles pull: away from the moment it
         * lacked (a level short of extension turns into flexion, +), between
         * held neighbours, bending the segment below it (and the one above)
         * by as much: the segment's bound */
        failure_note_posture(s->failure, b, b,
                             copysign(estimate, -(r->capacity[b] + r->lack[b])),
                             s->def->rotation_tolerance_rad);
        return 0;
    }
    if (!any) {
        /* what lacks moment now is a level whose release was undone: it
         * saturates held and slips back released */
        for (int b = 1; b < FRAME_NBODY; b++)
            if (r->lack[b] != 0.0 && !kd_released(r, b)) {
                shortfall_message(s, r, b,
                                  "releasing its rotation does not "
                                  "hold (it turns back the way its "
                                  "muscles pull)");
                break;
            }
        return 0;
    }
    for (int b = 1; b < FRAME_NBODY; b++)
        if (release_candidate(r, b, min_persist)) {
            /* an undone level that saturates again sits on its capacity
             * (D4: shortfalls of a few hundredths of a N m): released once
             * more and for good, it ends a hair's breadth the way its
             * muscles pull, which the tolerance check then judges */
            r->final |= r->undone & (1u << b);
            r->mask |= 1u << b;
            r->high[b] = r->lack[b] > 0.0;
        }
    r->at = it;
    return 1;
}

int kd_release_undo_passing(kd_release *r, frame_state *st,
                            const double theta[FRAME_NBODY], int it)
{
    int undone = 0;
    for (int b = 1; b < FRAME_NBODY; b++) {
        double dev = st->q[b][2] - theta[b];
        int wrong_way = r->high[b] ? dev > 0.0 : dev < 0.0;
        if (!kd_released(r, b) || !wrong_way || (r->final >> b & 1u))
            continue;
        r->mask &= ~(1u << b);
        r->undone |= 1u << b;
        st->q[b][2] = theta[b]; /* held at its prescription again */
        undone = 1;
    }
    if (undone)
        r->at = it; /* the levels still released get a fresh allowance */
    return undone;
}

/* The bounds move with the geometry, and the freed rotation with the
 * forces, so the step is relaxed like any level's. */
void kd_release_hold(kd_engine *s, const kd_release *r, int body, double omega,
                     double *max_change, double *moment_step)
{
    *moment_step = 0.0;
    for (int i = 0; i < s->nmuscle; i++) {
        if (s->muscles->m[i].insertion_body != body)
            continue;
        muscle_state *x = &s->ms[i];
        double bound = (x->coeff > 0) == r->high[body] ? x->upper : x->lower;
        double full = bound - x->force;
        if (fabs(full) > *max_change)
            *max_change = fabs(full);
        x->force += omega * full;
        *moment_step += x->coeff * omega * full;
    }
}

double kd_posture_excess(const double dev[FRAME_NBODY], double tol,
                         kd_posture_worst *worst)
{
    double excess = 0.0;
    *worst = (kd_posture_worst){
        .body = -1, .segment = 0, .departure = 0.0, .bound = tol};
    for (int b = 1; b < FRAME_NBODY; b++) {
        double segment = dev[b] - dev[b - 1];
        double span_bound = tol * KD_PELVIS_BOUND_PER_TOLERANCE;
        if (fabs(segment) > excess * tol) {
            excess = fabs(segment) / tol;
            *worst = (kd_posture_worst){b, 1, segment, tol};
        }
        if (fabs(dev[b]) > excess * span_bound) {
            excess = fabs(dev[b]) / span_bound;
            *worst = (kd_posture_worst){b, 0, dev[b], span_bound};
        }
    }
    return excess;
}

/* The released vertebra a departure beyond the bound belongs to: the body
 * itself, or of a segment's two vertebrae the released one that departs
 * more (a held neighbour departs 0). */
static int departing_body(const kd_release *r, const kd_posture_worst *w,
                          const double dev[FRAME_NBODY])
{
    int below = w->body - 1;
    if (w->segment && kd_released(r, below)
        && (!kd_released(r, w->body) || fabs(dev[below]) > fabs(dev[w->body])))
        return below;
    return w->body;
}

sm_status kd_release_check(kd_engine *s, const kd_release *r,
                           const frame_state *st,
                           const double theta[FRAME_NBODY], double factor)
{
    double dev[FRAME_NBODY] = {0.0};
    for (int b = 1; b < FRAME_NBODY; b++)
        if (kd_released(r, b))
            dev[b] = st->q[b][2] - theta[b];
    double tol = s->def->rotation_tolerance_rad;
    kd_posture_worst w;
    if (kd_posture_excess(dev, tol, &w) <= factor)
        return SM_OK;
    char tail[200];
    if (w.segment)
        snprintf(tail, sizeof tail,
                 "the passive spine carries the rest with the %s-%s segment "
                 "%.2f deg from its prescribed angle, beyond the tolerance of "
                 "%.2f deg",
                 body_label(w.body), body_label(w.body - 1), deg(w.departure),
                 deg(w.bound));
    else
        snprintf(tail, sizeof tail,
                 "the passive spine carries the rest %.2f deg from the "
                 "prescribed rotation relative to the pelvis, beyond the "
                 "bound of %.2f deg",
                 deg(w.departure), deg(w.bound));
    int body = departing_body(r, &w, dev);
    shortfall_message(s, r, body, tail);
    failure_note_posture(s->failure, body, w.segment ? w.body : -1, w.departure,
                         w.bound);
    return SM_E_INFEASIBLE;
}

sm_status kd_release_failed(kd_engine *s, const kd_release *r, const char *why)
{
    int b = 1;
    while (b < FRAME_NBODY - 1 && !kd_released(r, b))
        b++;
    char tail[160];
    snprintf(tail, sizeof tail, "with that rotation released %s", why);
    shortfall_message(s, r, b, tail);
    return SM_E_INFEASIBLE;
}

sm_status kd_release_unsettled(kd_engine *s, const kd_release *r)
{
    kd_release_failed(s, r, "the iteration does not settle");
    return SM_E_NOCONVERGE;
}
