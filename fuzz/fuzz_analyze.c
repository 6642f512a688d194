/* libFuzzer harness: the analysis entry point with fuzzed options.
 *
 * The bytes are decoded into a posture, loads, EMG inputs, model edits and
 * solver options, and last a hand distance (raw doubles, so NaN, Inf and
 * values just outside every admissible range appear), each passed through
 * the public setters, then
 * sm_solve() runs with a small iteration cap.  Whatever the input: a
 * status, never a crash, a leak or undefined behaviour; on SM_OK finite
 * results; on failure a message and no result, and the solver reusable. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_common.h"
#include "spinemech.h"

/* A value in [lo, hi] widened by 10 % on each side (to reach just outside
 * the admissible range), or, one time in 16, a raw double (NaN, Inf, ...). */
static double next_value(bytes *b, double lo, double hi)
{
    uint8_t mode = next_byte(b);
    if ((mode & 15) == 15) {
        double v = 0.0;
        uint8_t raw[sizeof v];
        for (size_t i = 0; i < sizeof raw; i++)
            raw[i] = next_byte(b);
        memcpy(&v, raw, sizeof v);
        return v;
    }
    unsigned u = (unsigned)next_byte(b) << 8 | next_byte(b);
    double t = u / 65535.0 * 1.2 - 0.1;
    return lo + (hi - lo) * t;
}

static const char *const emg_names[] = {"RA",   "EO",    "IO", "MF",   "LGPT",
                                        "ICPT", "MF-L3", "QL", "NOPE", ""};

static void fuzz_loadcase(bytes *b, sm_loadcase *lc)
{
    const double rad = 3.14159265358979323846 / 180.0;
    if (next_byte(b) & 1)
        sm_loadcase_set_trunk_flexion(lc, next_value(b, -30, 90) * rad);
    else
        sm_loadcase_set_posture(lc, next_value(b, -90, 90) * rad,
                                next_value(b, -90, 90) * rad);
    if (next_byte(b) & 1) {
        double share[SM_LEVEL_COUNT], sum = 0.0;
        for (int l = 0; l < SM_LEVEL_COUNT; l++)
            sum += share[l] = next_value(b, 0, 1);
        if (next_byte(b) & 1 && sum > 0.0 && isfinite(sum))
            for (int l = 0; l < SM_LEVEL_COUNT; l++)
                share[l] /= sum;
        sm_loadcase_set_lumbar_partition(lc, share);
    }
    sm_loadcase_set_hand_load(lc, next_value(b, 0, 400));
    if (next_byte(b) & 1)
        sm_loadcase_set_hand_position(lc, next_value(b, -0.5, 0.8),
                                      next_value(b, -0.5, 0.8));
    sm_loadcase_scale_gravity(lc, next_value(b, 0, 1.5));
    int nemg = next_byte(b) & 3;
    for (int i = 0; i < nemg; i++) {
        const char *name = emg_names[next_byte(b) % 10];
        sm_loadcase_set_emg(lc, name, next_value(b, 0, 1));
    }
}

static int ipopt_enabled(void)
{
    const char *v = getenv("SPINEMECH_FUZZ_IPOPT");
    return v && strcmp(v, "1") == 0;
}

/* Returns the rotation tolerance set (rad), which bounds every released
 * vertebra's deviation in a result. */
static double fuzz_options(bytes *b, sm_solver *s)
{
    uint8_t m = next_byte(b);
    sm_solver_set_method(s, (sm_method)(m % 4), (sm_level)((m >> 2) % 7));
    uint8_t w = next_byte(b);
    sm_solver_set_wrap(s, (sm_wrap_mode)(w % 4), next_value(b, 0, 0.5));
    /* Ipopt only when SPINEMECH_FUZZ_IPOPT=1 (one input in 16, at most 2 KD
     * iterations): at ~15 ms a solve, an slfbd/emg input can make hundreds
     * of them (one took 7 s unsanitized, a libFuzzer timeout under ASan),
     * which would leave the fast path, the subject here, a few executions
     * a minute.  The Ipopt backend is checked against the fast path by
     * test_loadshare. */
    int ipopt = (next_byte(b) & 15) == 15 && ipopt_enabled();
    sm_solver_set_backend(s, ipopt ? SM_BACKEND_IPOPT : SM_BACKEND_FAST);
    sm_solver_set_rigid_translation(s, next_byte(b) & 1);
    sm_solver_set_cost_exponent(s, next_value(b, 2, 10));
    sm_solver_set_max_stress(s, next_value(b, 1e4, 5e6));
    /* a small iteration cap keeps every input fast */
    int max_iter = 1 + next_byte(b) % (ipopt ? 2 : 20);
    sm_solver_set_tolerance(s, next_value(b, 1e-6, 10), next_value(b, 1e-6, 10),
                            max_iter);
    /* 0 (strict), the library's default (read from its parameter table, so
     * that a change of the default cannot leave this harness checking an
     * old value: it was 1 deg until f19a0f3, 2 deg until 832df75), or a
     * value around 0 ... 0.1 rad; a rejected value leaves the default in
     * force */
    sm_bounds bounds;
    if (sm_param_bounds(SM_PARAM_ROTATION_TOLERANCE, &bounds) != SM_OK)
        __builtin_trap();
    const double default_tolerance = bounds.def;
    uint8_t t = next_byte(b);
    double tolerance = t % 3 == 0   ? 0.0
                       : t % 3 == 1 ? default_tolerance
                                    : next_value(b, 0, 0.1);
    if (sm_solver_set_rotation_tolerance(s, tolerance) != SM_OK)
        tolerance = default_tolerance;
    return tolerance;
}

/* given: 1 when the load case gives the hand distance `distance` (m),
 * which then holds in the result within the header's 1e-7 m. */
static void check_result(const sm_result *r, double rotation_tolerance,
                         int given, double distance)
{
    double reached = NAN;
    check(sm_result_hand_distance(r, &reached) == SM_OK && isfinite(reached));
    check(!given || fabs(reached - distance) <= 1e-7);
    for (int l = 0; l < SM_LEVEL_COUNT; l++) {
        double m = NAN;
        check(sm_result_external_moment(r, (sm_level)l, &m) == SM_OK
              && isfinite(m));
    }
    /* the posture bound (docs/model.md 8): each segment within the
     * tolerance, each vertebra relative to the pelvis within 11.2 / 7.2
     * of it */
    double below = 0.0;
    for (int b = 0; b < SM_BODY_COUNT; b++) {
        double dev = NAN;
        check(sm_result_rotation_deviation(r, (sm_body)b, &dev) == SM_OK);
        check(isfinite(dev)
              && fabs(dev - below) <= rotation_tolerance * (1.0 + 1e-12)
              && fabs(dev)
                     <= rotation_tolerance * (11.2 / 7.2) * (1.0 + 1e-12));
        below = dev;
    }
    for (int l = 0; l < SM_LEVEL_COUNT; l++) {
        sm_disc_load d;
        check(sm_result_disc(r, (sm_level)l, &d) == SM_OK);
        check(isfinite(d.compression_n) && isfinite(d.shear_n)
              && isfinite(d.moment_nm));
    }
    for (int i = 0; i < sm_result_muscle_count(r); i++) {
        sm_muscle_force f;
        check(sm_result_muscle(r, i, &f) == SM_OK);
        check(isfinite(f.force_n) && f.name != NULL);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static sm_spine *spine;
    static sm_muscles *muscles;
    if (!spine
        && (sm_spine_create_default(&spine) != SM_OK
            || sm_muscles_create_default(&muscles) != SM_OK))
        __builtin_trap();
    bytes b = {data, size};
    sm_spine *sp = NULL;
    sm_muscles *mu = NULL;
    check(sm_spine_clone(spine, &sp) == SM_OK);
    check(sm_muscles_clone(muscles, &mu) == SM_OK);
    if (next_byte(&b) & 1)
        sm_spine_scale_segment(sp, (sm_level)(next_byte(&b) % 7),
                               next_value(&b, 0, 3), next_value(&b, 0, 3),
                               next_value(&b, 0, 3));
    if (next_byte(&b) & 1)
        sm_muscles_set_pcsa(mu, next_byte(&b) % 30, next_value(&b, 0, 2e-3));
    sm_loadcase *lc = NULL;
    sm_solver *s = NULL;
    check(sm_loadcase_create(&lc) == SM_OK);
    check(sm_solver_create(sp, mu, &s) == SM_OK);
    fuzz_loadcase(&b, lc);
    double rotation_tolerance = fuzz_options(&b, s);
    /* read last, so that the older corpus entries keep their meaning: a
     * hand distance (m anterior of L5-S1), also just outside its range */
    int want_distance = next_byte(&b) & 1;
    double distance = next_value(&b, -0.5, 1.2);
    int given = want_distance
                && sm_loadcase_set_hand_distance(lc, distance) == SM_OK;
    sm_result *r = NULL;
    sm_status st = sm_solve(s, lc, &r);
    if (st == SM_OK) {
        check(r != NULL);
        check_result(r, rotation_tolerance, given, distance);
    } else {
        check(r == NULL && sm_solver_errmsg(s)[0] != '\0');
    }
    sm_result_free(r);
    sm_solver_free(s);
    sm_loadcase_free(lc);
    sm_muscles_free(mu);
    sm_spine_free(sp);
    return 0;
}
