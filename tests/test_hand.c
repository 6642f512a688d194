/* Hand position as a task input (issue 11, item 1): the hand distance
 * anterior of the L5-S1 disc centre holds in the final configuration, the
 * result echoes where the hands were whichever rule placed them, and the
 * net external moment at every disc is the moment of gravity and hand load
 * above it, recomputed here from the result's poses and the model's load
 * points (not through the library's own routine). */
#include <CUnit/Basic.h>

#include "cunit_main.h"
#include "fixture.h"
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "solver.h"
#include "spinemech.h"

#define DEG (3.14159265358979323846 / 180.0)

/* A point fixed on a body, from the result's pose of that body: the
 * rotation maps the upright z axis onto (sin theta, cos theta). */
static void point_on(const sm_result *r, int body, const double a[2],
                     double out[2])
{
    sm_pose p;
    CU_ASSERT_EQUAL_FATAL(sm_result_pose(r, (sm_body)body, &p), SM_OK);
    double c = cos(p.theta_rad), s = sin(p.theta_rad);
    out[0] = p.x_m + a[0] * c + a[1] * s;
    out[1] = p.z_m - a[0] * s + a[1] * c;
}

/* Disc centre of `level` from the result's poses: mid-point of its points
 * on the body below and the body above. */
static void disc_centre(const sm_solver *s, const sm_result *r, int level,
                        double out[2])
{
    int lo = 5 - level, up = 6 - level;
    const double *dc = s->model.disc_centre[level];
    double a_lo[2] = {dc[0] - s->model.node[lo][0],
                      dc[1] - s->model.node[lo][1]};
    double a_up[2] = {dc[0] - s->model.node[up][0],
                      dc[1] - s->model.node[up][1]};
    double p_lo[2], p_up[2];
    point_on(r, lo, a_lo, p_lo);
    point_on(r, up, a_up, p_up);
    out[0] = 0.5 * (p_lo[0] + p_up[0]);
    out[1] = 0.5 * (p_lo[1] + p_up[1]);
}

/* Where the FE model's hand load acted: the load kd_build_loads put after
 * the gravity points (body T12, force (0, -W)), on the result's thorax. */
static void loaded_hand_point(const fixture *f, const sm_result *r,
                              double hand_n, double out[2])
{
    const frame_force *ld = &f->solver->loads[f->spine->ngravity];
    CU_ASSERT_EQUAL_FATAL(ld->body, SM_BODY_T12);
    CU_ASSERT_DOUBLE_EQUAL_FATAL(ld->f[0], 0.0, 0.0);
    CU_ASSERT_DOUBLE_EQUAL_FATAL(ld->f[1], -hand_n, 0.0);
    point_on(r, SM_BODY_T12, ld->offset, out);
}

static sm_result *solve_at(fixture *f, double trunk, double hand_n,
                           int with_distance, double distance)
{
    CU_ASSERT_EQUAL_FATAL(sm_loadcase_set_trunk_flexion(f->lc, trunk), SM_OK);
    CU_ASSERT_EQUAL_FATAL(sm_loadcase_set_hand_load(f->lc, hand_n), SM_OK);
    if (with_distance) {
        CU_ASSERT_EQUAL_FATAL(sm_loadcase_set_hand_distance(f->lc, distance),
                              SM_OK);
    } else {
        CU_ASSERT_EQUAL_FATAL(sm_loadcase_reset_hand_position(f->lc), SM_OK);
    }
    sm_result *r = NULL;
    sm_status st = sm_solve(f->solver, f->lc, &r);
    if (st != SM_OK)
        printf("\n    %.0f deg, %.0f N, %.3f m: %s", trunk / DEG, hand_n,
               distance, sm_solver_errmsg(f->solver));
    CU_ASSERT_EQUAL_FATAL(st, SM_OK);
    return r;
}

/* Postures and loads the default model solves with the hands anywhere in
 * 0.25 ... 0.55 m (heavier loads far in front are infeasible for it). */
static const struct {
    double trunk_deg, hand_n, distance_m;
} placed[] = {
    {0, 100, 0.25},  {30, 180, 0.25}, {30, 100, 0.55}, {46, 180, 0.40},
    {60, 180, 0.25}, {60, 100, 0.55}, {46, 0, 0.30},
};

static void test_distance_holds_in_final_configuration(void)
{
    fixture f;
    fixture_open(&f);
    double worst = 0.0;
    for (size_t k = 0; k < sizeof placed / sizeof placed[0]; k++) {
        sm_result *r = solve_at(&f, placed[k].trunk_deg * DEG, placed[k].hand_n,
                                1, placed[k].distance_m);
        double disc[2];
        disc_centre(f.solver, r, SM_LEVEL_L5_S1, disc);
        double hand[2];
        if (placed[k].hand_n > 0.0) {
            loaded_hand_point(&f, r, placed[k].hand_n, hand);
        } else { /* no load: where the solver placed the hands */
            point_on(r, SM_BODY_T12, f.solver->kd.hand_offset, hand);
        }
        double miss = hand[0] - disc[0] - placed[k].distance_m;
        double echoed;
        CU_ASSERT_EQUAL(sm_result_hand_distance(r, &echoed), SM_OK);
        printf(
            "\n    %2.0f deg %3.0f N d %.3f m: x_hand - x_L5S1 - d = %+.2e m,"
            " echoed %.9f m",
            placed[k].trunk_deg, placed[k].hand_n, placed[k].distance_m, miss,
            echoed);
        CU_ASSERT_TRUE(fabs(miss) < 1e-4);  /* the 0.1 mm of the issue */
        CU_ASSERT_TRUE(fabs(miss) <= 1e-7); /* what the header promises */
        CU_ASSERT_DOUBLE_EQUAL(echoed, hand[0] - disc[0], 1e-12);
        worst = fmax(worst, fabs(miss));
        sm_result_free(r);
    }
    printf("\n    largest |x_hand - x_L5S1 - d|: %.2e m", worst);
    fixture_close(&f);
}

/* Gravity and hand load above each disc about its centre, flexion +. */
static void independent_moments(const fixture *f, const sm_result *r,
                                const double hand[2], double hand_n,
                                double gravity_scale, double out[6])
{
    const sm_spine *sp = f->spine;
    for (int l = 0; l < SM_LEVEL_COUNT; l++) {
        double c[2];
        disc_centre(f->solver, r, l, c);
        double m = hand_n * (hand[0] - c[0]);
        for (int g = 0; g < sp->ngravity; g++) {
            if (sp->gravity[g].body < 6 - l)
                continue; /* on a body below the disc */
            double p[2];
            point_on(r, sp->gravity[g].body, sp->gravity[g].offset, p);
            m += sp->gravity[g].weight * gravity_scale * (p[0] - c[0]);
        }
        out[l] = m;
    }
}

/* tol: N m; the KD loads give the moments to rounding, but after a
 * comparator the solver's buffer holds the hands re-placed from the final
 * state (within the 1e-7 m of the placement, W * 1e-7 N m). */
static void check_external_moments(fixture *f, const sm_result *r,
                                   double hand_n, double gravity_scale,
                                   double tol, const char *label)
{
    double hand[2], want[6];
    loaded_hand_point(f, r, hand_n, hand);
    independent_moments(f, r, hand, hand_n, gravity_scale, want);
    printf("\n    %-28s", label);
    for (int l = 0; l < SM_LEVEL_COUNT; l++) {
        double got = NAN;
        CU_ASSERT_EQUAL(sm_result_external_moment(r, (sm_level)l, &got), SM_OK);
        printf(" %7.2f", got);
        CU_ASSERT_DOUBLE_EQUAL(got, want[l], tol);
        CU_ASSERT_TRUE(got > 0.0); /* flexed with a load in front: flexion */
    }
}

static void test_external_moment_is_gravity_plus_hands(void)
{
    fixture f;
    fixture_open(&f);
    /* the default rule at the paper's lift */
    sm_result *r = NULL;
    CU_ASSERT_EQUAL_FATAL(sm_solve(f.solver, f.lc, &r), SM_OK);
    check_external_moments(&f, r, 180.0, 1.0, 1e-9, "46 deg, 180 N, default");
    sm_result_free(r);
    /* a given distance, scaled gravity */
    CU_ASSERT_EQUAL_FATAL(sm_loadcase_scale_gravity(f.lc, 0.8), SM_OK);
    r = solve_at(&f, 30 * DEG, 120.0, 1, 0.35);
    check_external_moments(&f, r, 120.0, 0.8, 1e-9,
                           "30 deg, 120 N, 0.35 m, g 0.8");
    sm_result_free(r);
    /* a comparator's result carries the same external moments */
    CU_ASSERT_EQUAL_FATAL(sm_loadcase_scale_gravity(f.lc, 1.0), SM_OK);
    CU_ASSERT_EQUAL_FATAL(
        sm_solver_set_method(f.solver, SM_METHOD_SLFBD, SM_LEVEL_L4_L5), SM_OK);
    r = solve_at(&f, 46 * DEG, 180.0, 1, 0.30);
    check_external_moments(&f, r, 180.0, 1.0, 1e-4, "SLFBD L4-L5, 0.30 m");
    sm_result_free(r);
    CU_ASSERT_EQUAL(
        sm_result_external_moment(NULL, SM_LEVEL_L5_S1, &(double){0}),
        SM_E_INVALID);
    fixture_close(&f);
}

static void test_l5s1_moment_rises_with_distance(void)
{
    fixture f;
    fixture_open(&f);
    const double trunk[2] = {0.0, 46.0};
    const double farthest[2] = {0.501, 0.401}; /* 46 deg, 180 N, 0.5 m: L4
                                                  beyond its capacity */
    for (int t = 0; t < 2; t++) {
        double last = -INFINITY, first = 0.0, first_d = 0.0;
        double hand_n = t == 0 ? 60.0 : 180.0; /* upright: feasible far out */
        for (double d = 0.10; d <= farthest[t]; d += 0.10) {
            sm_result *r = solve_at(&f, trunk[t] * DEG, hand_n, 1, d);
            double m;
            CU_ASSERT_EQUAL(sm_result_external_moment(r, SM_LEVEL_L5_S1, &m),
                            SM_OK);
            printf("\n    %2.0f deg %3.0f N d %.2f m: L5-S1 external %.2f N m",
                   trunk[t], hand_n, d, m);
            CU_ASSERT_TRUE(m > last);
            if (last == -INFINITY) {
                first = m;
                first_d = d;
            } else {
                /* the hands add W per metre; gravity barely moves */
                double slope = (m - first) / (d - first_d);
                CU_ASSERT_TRUE(fabs(slope - hand_n) < 0.05 * hand_n);
            }
            last = m;
            sm_result_free(r);
        }
    }
    fixture_close(&f);
}

/* With no distance given, the echo is where the default rule put the
 * hands, and clearing a distance gives back the default analysis bit for
 * bit. */
static void test_default_rule_echo_and_reset(void)
{
    fixture f;
    fixture_open(&f);
    int given = -1;
    double d = -1.0;
    CU_ASSERT_EQUAL(sm_loadcase_get_hand_distance(f.lc, &given, &d), SM_OK);
    CU_ASSERT_EQUAL(given, 0);
    CU_ASSERT_EQUAL(d, 0.0);
    sm_result *base = NULL;
    CU_ASSERT_EQUAL_FATAL(sm_solve(f.solver, f.lc, &base), SM_OK);
    double hand[2], disc[2], echoed;
    loaded_hand_point(&f, base, 180.0, hand);
    disc_centre(f.solver, base, SM_LEVEL_L5_S1, disc);
    CU_ASSERT_EQUAL(sm_result_hand_distance(base, &echoed), SM_OK);
    printf("\n    default rule, 46 deg: hands %.4f m anterior of L5-S1",
           echoed);
    CU_ASSERT_DOUBLE_EQUAL(echoed, hand[0] - disc[0], 1e-12);

    CU_ASSERT_EQUAL(sm_loadcase_set_hand_distance(f.lc, 0.4), SM_OK);
    CU_ASSERT_EQUAL(sm_loadcase_get_hand_distance(f.lc, &given, &d), SM_OK);
    CU_ASSERT_EQUAL(given, 1);
    CU_ASSERT_EQUAL(d, 0.4);
    sm_result *moved = NULL;
    CU_ASSERT_EQUAL_FATAL(sm_solve(f.solver, f.lc, &moved), SM_OK);
    sm_disc_load a, b;
    sm_result_disc(base, SM_LEVEL_L5_S1, &a);
    sm_result_disc(moved, SM_LEVEL_L5_S1, &b);
    CU_ASSERT_TRUE(b.compression_n > a.compression_n + 100.0);
    sm_result_free(moved);

    /* a T3 position replaces the distance, and the reverse */
    CU_ASSERT_EQUAL(sm_loadcase_set_hand_position(f.lc, 0.1, 0.5), SM_OK);
    CU_ASSERT_EQUAL(sm_loadcase_get_hand_distance(f.lc, &given, NULL), SM_OK);
    CU_ASSERT_EQUAL(given, 0);
    CU_ASSERT_EQUAL(sm_loadcase_set_hand_distance(f.lc, 0.2), SM_OK);
    CU_ASSERT_EQUAL(sm_loadcase_get_hand_distance(f.lc, &given, NULL), SM_OK);
    CU_ASSERT_EQUAL(given, 1);

    CU_ASSERT_EQUAL(sm_loadcase_reset_hand_position(f.lc), SM_OK);
    CU_ASSERT_EQUAL(sm_loadcase_get_hand_distance(f.lc, &given, &d), SM_OK);
    CU_ASSERT_EQUAL(given, 0);
    sm_result *again = NULL;
    CU_ASSERT_EQUAL_FATAL(sm_solve(f.solver, f.lc, &again), SM_OK);
    for (int l = 0; l < SM_LEVEL_COUNT; l++) {
        sm_result_disc(base, (sm_level)l, &a);
        sm_result_disc(again, (sm_level)l, &b);
        CU_ASSERT_TRUE(memcmp(&a, &b, sizeof a) == 0);
    }
    sm_result_free(again);
    sm_result_free(base);
    fixture_close(&f);
}

/* Upright with the load 550 mm in front of L5-S1 (issue 11's reach):
 * with the default options every load up to 200 N converges, L1-L3 and
 * L5 released within the rotation tolerance, and the lower discs'
 * compression rises with the load.  Before the 4 deg tolerance 140 N and
 * above failed, and before wrap contacts that flicker were held
 * (docs/model.md section 5.1) 180 N ran into the iteration caps and 200 N
 * ended infeasible at L4.  250 N held 700 mm in front (182 N m at L5-S1,
 * within the reference man's 200 N m) was beyond Table 1's thoracic
 * extensors (T12, 105 %); the default's QL-T12 and the multifidus spans to
 * L1 (docs/model.md section 5.2) answer it. */
static void test_heavy_upright_reach(void)
{
    fixture f;
    fixture_open(&f);
    sm_solver_def def;
    CU_ASSERT_EQUAL_FATAL(sm_solver_get_def(f.solver, &def), SM_OK);
    double tol = def.rotation_tolerance_rad;
    double before[2] = {0.0, 0.0};
    for (double hand = 0.0; hand <= 200.0; hand += 20.0) {
        sm_result *r = solve_at(&f, 0.0, hand, 1, 0.55);
        CU_ASSERT_TRUE(posture_within_bound(r, tol));
        for (int k = 0; k < 2; k++) {
            sm_disc_load d;
            CU_ASSERT_EQUAL(
                sm_result_disc(r, (sm_level)(SM_LEVEL_L4_L5 + k), &d), SM_OK);
            CU_ASSERT_TRUE(d.compression_n > before[k] - 1.0);
            before[k] = d.compression_n;
        }
        sm_result_free(r);
    }
    /* a heavier subject's run converged slowly after its release (184
     * iterations, where a fixed allowance of 150 after the release had
     * ended it "does not settle"); with the released configuration
     * settled on its own geometry (kd.c, kd_settle_released) it converges
     * well within that allowance */
    CU_ASSERT_EQUAL_FATAL(
        sm_loadcase_set_subject(f.lc, 100.0, 1.85, SM_SEX_MALE), SM_OK);
    sm_result *heavy = solve_at(&f, 0.0, 180.0, 1, 0.55);
    CU_ASSERT_TRUE(sm_result_iterations(heavy) < 150);
    sm_result_free(heavy);
    CU_ASSERT_EQUAL_FATAL(
        sm_loadcase_set_subject(f.lc, 74.0, 1.77, SM_SEX_MALE), SM_OK);
    CU_ASSERT_EQUAL_FATAL(sm_loadcase_set_hand_load(f.lc, 250.0), SM_OK);
    CU_ASSERT_EQUAL_FATAL(sm_loadcase_set_hand_distance(f.lc, 0.70), SM_OK);
    sm_result *r = NULL;
    CU_ASSERT_EQUAL(sm_solve(f.solver, f.lc, &r), SM_OK);
    CU_ASSERT_TRUE(r != NULL && sm_result_converged(r));
    sm_result_free(r);
    fixture_close(&f);
}

/* Loads held out in front that the released iteration did not settle
 * (issue 21): its FE solves took the global extensors' wrap contacts from
 * the configuration before, and the soft released chain cycled between two
 * contact sets.  Upright, 200 N at 600 mm ended "would have to turn L2
 * 6.1 deg" beyond the 4 deg bound (it settles at -3.6 deg); 10 deg, 200 N
 * at 300 mm "ICPT: its wrap contacts came and went every iteration"; 5 deg,
 * 150 N at 500 mm and 30 deg, 200 N at 600 mm at the iteration cap.  Each
 * now converges with every vertebra within the rotation tolerance. */
static void test_released_runs_settle(void)
{
    static const struct {
        double trunk_deg, hand_n, distance_m;
    } cases[] = {
        {0, 200, 0.60}, {10, 200, 0.30}, {5, 150, 0.50}, {30, 200, 0.60}};
    fixture f;
    fixture_open(&f);
    sm_solver_def def;
    CU_ASSERT_EQUAL_FATAL(sm_solver_get_def(f.solver, &def), SM_OK);
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        CU_ASSERT_EQUAL_FATAL(
            sm_loadcase_set_trunk_flexion(f.lc, cases[k].trunk_deg * DEG),
            SM_OK);
        CU_ASSERT_EQUAL_FATAL(sm_loadcase_set_hand_load(f.lc, cases[k].hand_n),
                              SM_OK);
        CU_ASSERT_EQUAL_FATAL(
            sm_loadcase_set_hand_distance(f.lc, cases[k].distance_m), SM_OK);
        sm_result *r = NULL;
        sm_status st = sm_solve(f.solver, f.lc, &r);
        CU_ASSERT_EQUAL(st, SM_OK);
        if (st != SM_OK) {
            printf("\n    %.0f deg, %.0f N, %.2f m: %s", cases[k].trunk_deg,
                   cases[k].hand_n, cases[k].distance_m,
                   sm_solver_errmsg(f.solver));
            continue;
        }
        CU_ASSERT_TRUE(sm_result_converged(r));
        CU_ASSERT_TRUE(posture_within_bound(r, def.rotation_tolerance_rad));
        sm_result_free(r);
    }
    fixture_close(&f);
}

/* The posture bound of docs/model.md section 8: 7.2 deg by default, two
 * between-subject SDs of the least variable lumbar segment's standing
 * angle.  Upright with 250 N held 600 mm in front, L2 lacks a flexion no
 * fascicle inserted on it gives and settles 4.5 deg from its prescribed
 * rotation: refused on the former 4 deg bound, answered on this one. */
static void test_posture_bound_default(void)
{
    sm_bounds bounds;
    CU_ASSERT_EQUAL_FATAL(sm_param_bounds(SM_PARAM_ROTATION_TOLERANCE, &bounds),
                          SM_OK);
    CU_ASSERT_DOUBLE_EQUAL(bounds.def, 7.2 * DEG, 1e-12);
    fixture f;
    fixture_open(&f);
    sm_result *r = solve_at(&f, 0.0, 250.0, 1, 0.60);
    double dev = 0.0;
    CU_ASSERT_EQUAL(sm_result_rotation_deviation(r, SM_BODY_L2, &dev), SM_OK);
    CU_ASSERT_TRUE(dev < -4.0 * DEG && dev > -7.2 * DEG);
    sm_result_free(r);
    fixture_close(&f);
}

static const cunit_test tests[] = {
    {"posture bound 7.2 deg: upright 250 N at 600 mm answered",
     test_posture_bound_default},
    {"released runs with loads held out settle (issue 21)",
     test_released_runs_settle},
    {"hand distance holds in the final configuration",
     test_distance_holds_in_final_configuration},
    {"external moment = gravity + hands above each disc",
     test_external_moment_is_gravity_plus_hands},
    {"L5-S1 external moment rises with hand distance",
     test_l5s1_moment_rises_with_distance},
    {"default rule: echo, replace and reset", test_default_rule_echo_and_reset},
    {"upright, 550 mm in front: 0-200 N converge; 250 N at 700 mm too",
     test_heavy_upright_reach},
};

int main(void) { return CUNIT_RUN("hand", NULL, NULL, tests); }
