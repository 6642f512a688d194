/* Parameters: the one table of the solver's and the load case's scalar
 * options (default, bounds, unit, name), the bounds query of the public
 * API and the check every setter and sm_*_set_def() goes through.  A
 * default or a range changes here and nowhere else: the tool and the
 * Python package ask sm_param_bounds(). */
#include "params.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "error.h"
#include "model.h"

#define DEG (SM_PI / 180.0)

enum { OPEN_MIN = 1, OPEN_MAX = 2, INTEGER = 4 };

typedef struct param_spec {
    sm_param_holder_kind holder; /* the definition struct holding it */
    size_t offset;     /* of its field there (0 for SM_PARAM_IN_NONE) */
    const char *name;  /* field of sm_solver_def / sm_loadcase_def */
    const char *key;   /* short name: the field without its unit */
    const char *label; /* in words, for messages */
    const char *unit;
    double def, min, max;
    unsigned flags; /* INTEGER: the field is an int, else a double */
} param_spec;

/* Where a parameter lives: its definition, the offset of its field and
 * the field's name, from the field itself. */
#define SOLVER(field) SM_PARAM_IN_SOLVER, offsetof(sm_solver_def, field), #field
#define LOADCASE(field)                                                        \
    SM_PARAM_IN_LOADCASE, offsetof(sm_loadcase_def, field), #field
#define NO_FIELD(name) SM_PARAM_IN_NONE, 0, name

/* Indexed by sm_param; the order of the enum. A new parameter is one row
 * at the end (with its enum value and its definition field): the
 * definitions' defaults and checks (solver_def.c), sm_*_set_param(), the
 * tool's options and batch columns and the Python keywords follow it. */
static const param_spec params[SM_PARAM_COUNT] = {
    /* ---- solver ---- */
    /* The paper's reduced case: critical lever arms 10 % shorter. Beyond
     * one half the wrap points leave the vertebrae. */
    [SM_PARAM_WRAP_REDUCTION] = {SOLVER(wrap_reduction), "wrap_reduction",
                                 "wrap reduction", "", 0.10, 0.0, 0.5,
                                 OPEN_MAX},
    /* The paper's cubic stress cost; 2 ... 10 spans the exponents of the
     * load-sharing literature and keeps (F/PCSA)^p within doubles. */
    [SM_PARAM_COST_EXPONENT] = {SOLVER(cost_exponent), "cost_exponent",
                                "cost exponent", "", 3.0, 2.0, 10.0, 0},
    /* Maximum active muscle stress (Pa) [L]: Burkhart KA et al. (2017)
     * J Orthop Res 36:498-505 (abstract read) found apparent maximum
     * trunk-extensor stresses of 0.40-1.30 MPa (mean 0.755 MPa, 49 adults
     * over 65) against a model that starts from 1.0 MPa; the paper uses
     * 0.6 MPa, which makes lifts of 200-300 N in deep flexion and at
     * 5-10 deg infeasible (docs/model.md 6 and 8). */
    [SM_PARAM_MAX_STRESS] = {SOLVER(max_stress_pa), "max_stress",
                             "maximum active stress", "Pa", 1.0e6, 1e4, 5e6, 0},
    /* KD convergence: change of muscle forces and residual moment between
     * iterations, and the iteration cap (docs/model.md section 8). */
    [SM_PARAM_TOL_FORCE] = {SOLVER(tol_force_n), "tol_force", "force tolerance",
                            "N", 1e-3, 0.0, 1e3, OPEN_MIN},
    [SM_PARAM_TOL_MOMENT] = {SOLVER(tol_moment_nm), "tol_moment",
                             "moment tolerance", "N m", 1e-3, 0.0, 1e3,
                             OPEN_MIN},
    [SM_PARAM_MAX_ITER] = {SOLVER(max_iter), "max_iter", "iteration cap", "",
                           200.0, 1.0, 10000.0, INTEGER},
    /* Warm start off by default (results then do not depend on the order
     * of a sweep); at most a right angle between neighbouring tasks. */
    [SM_PARAM_WARM_START] = {SOLVER(warm_start_max_angle_rad), "warm_start",
                             "warm-start max_angle", "rad", 0.0, 0.0,
                             SM_PI / 2.0, 0},
    /* The posture bound of a release (docs/model.md section 8,
     * kd_posture_excess) [L]: each segment within it, each vertebra within
     * 11.2 / 7.2 of it relative to the pelvis.  7.2 deg, two between-
     * subject standard deviations (the normal range) of the least variable
     * lumbar segment's standing angle (L1-L2 1.2 +- 3.6 deg, n = 324, Sci
     * Rep 2022, doi 10.1038/s41598-022-21840-x, Table 2); 11.2 deg relative
     * to the pelvis, one standard deviation of the whole lordosis T12-S1
     * (49.8 +- 11.2 deg standing, Yukawa et al. 2019).  At most 11.2 deg,
     * whose relative bound is 17.4 deg, within two of the T12-S1 SDs. */
    [SM_PARAM_ROTATION_TOLERANCE] = {SOLVER(rotation_tolerance_rad),
                                     "rotation_tolerance", "rotation tolerance",
                                     "rad", 7.2 * DEG, 0.0, 11.2 * DEG, 0},
    /* ---- load case ---- */
    /* [P] the paper's reference posture: trunk 46 deg = pelvis 16 deg +
     * lumbar 30 deg; rotations beyond a right angle leave the model. */
    [SM_PARAM_PELVIS] = {LOADCASE(pelvis_rad), "pelvis", "pelvis rotation",
                         "rad", PAPER_PELVIS_DEG *DEG, -SM_PI / 2.0,
                         SM_PI / 2.0, 0},
    [SM_PARAM_LUMBAR] = {LOADCASE(lumbar_rad), "lumbar", "lumbar rotation",
                         "rad", PAPER_LUMBAR_DEG *DEG, -SM_PI / 2.0,
                         SM_PI / 2.0, 0},
    [SM_PARAM_TRUNK] = {LOADCASE(trunk_rad), "trunk",
                        "trunk rotation (pelvis + lumbar)", "rad",
                        (PAPER_PELVIS_DEG + PAPER_LUMBAR_DEG) * DEG,
                        -SM_PI / 2.0, SM_PI / 2.0, 0},
    /* The lumbopelvic rhythm takes extension as all lumbar: no deeper than
     * 30 deg of extension (docs/model.md section 7). */
    [SM_PARAM_TRUNK_ALONE] = {LOADCASE(trunk_rad), "trunk_alone",
                              "trunk rotation", "rad",
                              (PAPER_PELVIS_DEG + PAPER_LUMBAR_DEG) * DEG,
                              -SM_PI / 6.0, SM_PI / 2.0, 0},
    /* [P] the paper's lift; 5000 N is far beyond any lift the muscles can
     * carry, a bound against typing errors only. */
    [SM_PARAM_HAND_LOAD] = {LOADCASE(hand_load_n), "hand_load", "hand load",
                            "N", PAPER_HAND_LOAD_N, 0.0, 5000.0, 0},
    /* A hand position within 1.5 m of T3 in either direction. */
    [SM_PARAM_HAND_ANTERIOR] = {LOADCASE(hand_anterior_m), "hand_anterior",
                                "anterior distance", "m", 0.0, -1.5, 1.5, 0},
    [SM_PARAM_HAND_BELOW] = {LOADCASE(hand_below_m), "hand_below",
                             "vertical distance", "m", 0.0, -1.5, 1.5, 0},
    /* About an arm's length plus the trunk's in front of the L5-S1 disc,
     * half a metre behind it (docs/model.md section 4). */
    [SM_PARAM_HAND_DISTANCE] = {LOADCASE(hand_distance_m), "hand_distance",
                                "hand distance", "m", 0.0, -0.5, 1.2, 0},
    /* The subject: the reference subject by default (the paper's); the
     * ranges span adults of de Leva's (1996) segment-mass tables. */
    [SM_PARAM_BODY_MASS] = {LOADCASE(body_mass_kg), "body_mass", "body mass",
                            "kg", SM_SUBJECT_REFERENCE_MASS_KG, 30.0, 200.0, 0},
    [SM_PARAM_BODY_HEIGHT] = {LOADCASE(body_height_m), "body_height",
                              "body height", "m", SM_SUBJECT_REFERENCE_HEIGHT_M,
                              1.2, 2.2, 0},
    [SM_PARAM_GRAVITY_SCALE] = {LOADCASE(gravity_scale), "gravity_scale",
                                "gravity factor", "", 1.0, 0.0, 5.0, 0},
    /* Normalised EMG, a fraction of the maximum voluntary contraction. */
    [SM_PARAM_EMG] = {NO_FIELD("emg"), "emg", "EMG", "", 0.0, 0.0, 1.0, 0},
};

static const param_spec *spec_of(sm_param param)
{
    if ((int)param < 0 || (int)param >= SM_PARAM_COUNT)
        return NULL;
    return &params[param];
}

sm_status sm_param_bounds(sm_param param, sm_bounds *out)
{
    const param_spec *p = spec_of(param);
    if (!p || !out)
        return SM_E_INVALID;
    out->name = p->name;
    out->label = p->label;
    out->unit = p->unit;
    out->def = p->def;
    out->min = p->min;
    out->max = p->max;
    out->min_open = (p->flags & OPEN_MIN) != 0;
    out->max_open = (p->flags & OPEN_MAX) != 0;
    out->integer = (p->flags & INTEGER) != 0;
    return SM_OK;
}

double param_default(sm_param param) { return params[param].def; }

const char *sm_param_key(sm_param param)
{
    const param_spec *p = spec_of(param);
    return p ? p->key : NULL;
}

sm_status sm_param_from_key(const char *key, sm_param *out)
{
    for (int k = 0; key && out && k < SM_PARAM_COUNT; k++)
        if (strcmp(params[k].key, key) == 0) {
            *out = (sm_param)k;
            return SM_OK;
        }
    return SM_E_INVALID;
}

sm_param_holder_kind sm_param_holder(sm_param param)
{
    const param_spec *p = spec_of(param);
    return p ? p->holder : SM_PARAM_IN_NONE;
}

size_t param_field_end(sm_param param)
{
    const param_spec *p = &params[param];
    return p->offset + ((p->flags & INTEGER) ? sizeof(int) : sizeof(double));
}

double param_field_get(const void *def, sm_param param)
{
    const param_spec *p = &params[param];
    const char *field = (const char *)def + p->offset;
    if (p->flags & INTEGER) {
        int v;
        memcpy(&v, field, sizeof v);
        return (double)v;
    }
    double v;
    memcpy(&v, field, sizeof v);
    return v;
}

void param_field_set(void *def, sm_param param, double value)
{
    const param_spec *p = &params[param];
    char *field = (char *)def + p->offset;
    if (p->flags & INTEGER) {
        int v = (int)value; /* checked whole and within bounds first */
        memcpy(field, &v, sizeof v);
    } else {
        memcpy(field, &value, sizeof value);
    }
}

void param_defaults_of(sm_param_holder_kind holder, void *def)
{
    for (int k = 0; k < SM_PARAM_COUNT; k++)
        if (params[k].holder == holder)
            param_field_set(def, (sm_param)k, params[k].def);
}

sm_status param_check_fields(sm_param_holder_kind holder, const void *def,
                             const char *fn, char *buf, size_t len)
{
    sm_status st = SM_OK;
    for (int k = 0; st == SM_OK && k < SM_PARAM_COUNT; k++)
        if (params[k].holder == holder)
            st = param_require((sm_param)k, param_field_get(def, (sm_param)k),
                               fn, buf, len);
    return st;
}

static int spec_ok(const param_spec *p, double v)
{
    if (!isfinite(v))
        return 0;
    if ((p->flags & OPEN_MIN) ? v <= p->min : v < p->min)
        return 0;
    if ((p->flags & OPEN_MAX) ? v >= p->max : v > p->max)
        return 0;
    return !(p->flags & INTEGER) || v == floor(v);
}

int param_ok(sm_param param, double value)
{
    const param_spec *p = spec_of(param);
    return p && spec_ok(p, value);
}

sm_status sm_param_check(sm_param param, double value)
{
    return param_ok(param, value) ? SM_OK : SM_E_INVALID;
}

sm_status param_require(sm_param param, double value, const char *fn, char *buf,
                        size_t len)
{
    const param_spec *p = spec_of(param);
    if (p && spec_ok(p, value))
        return SM_OK;
    if (!p)
        return sm_fail(buf, len, SM_E_INVALID, "%s: parameter %d unknown", fn,
                       (int)param);
    const char *sp = p->unit[0] ? " " : "";
    return sm_fail(buf, len, SM_E_INVALID,
                   "%s: %s (%s) = %g%s%s is not within %s%g, %g%s%s%s%s", fn,
                   p->name, p->label, value, sp, p->unit,
                   (p->flags & OPEN_MIN) ? "(" : "[", p->min, p->max,
                   (p->flags & OPEN_MAX) ? ")" : "]", sp, p->unit,
                   (p->flags & INTEGER) ? ", a whole number" : "");
}

void param_copy_message(char *dst, size_t len, const char *msg)
{
    if (dst && len > 0)
        snprintf(dst, len, "%s", msg);
}
