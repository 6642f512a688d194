/* Benchmark of refusals against answers (a program, not a test): the
 * median wall and thread CPU time of sm_solve on three refused tasks of
 * the 24,453-task grid (docs/model.md 8.5) and on two answered ones near
 * them, with each task's status and error code, so that a change to the
 * release, settling or load-step logic (lib/kd.c, lib/kd_release.c) can be
 * timed where it acts.  Each task is solved cold (no warm start: every
 * sm_solve starts from the passive spine), `rounds` times.
 *
 * Usage: bench_refusal [rounds=3]
 * docs/performance.md, "Refusals". */
#define _POSIX_C_SOURCE 200809L

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_clock.h"
#include "spinemech.h"

#define DEG (3.14159265358979323846 / 180.0)

typedef struct refusal_task {
    const char *name;
    double trunk_deg, hand_n, distance_mm;
    double mass_kg, height_m;
    sm_sex sex;
} refusal_task;

static const refusal_task tasks[] = {
    {"refused: 15 deg, 600 N at 500 mm, reference man", 15.0, 600.0, 500.0,
     74.0, 1.77, SM_SEX_MALE},
    {"refused: 0 deg, 250 N at 600 mm, 50 kg woman", 0.0, 250.0, 600.0, 50.0,
     1.60, SM_SEX_FEMALE},
    {"refused: 10 deg, 250 N at 550 mm, 50 kg woman", 10.0, 250.0, 550.0, 50.0,
     1.60, SM_SEX_FEMALE},
    {"answered: 15 deg, 150 N at 500 mm, reference man", 15.0, 150.0, 500.0,
     74.0, 1.77, SM_SEX_MALE},
    {"answered: 10 deg, 100 N at 550 mm, 50 kg woman", 10.0, 100.0, 550.0, 50.0,
     1.60, SM_SEX_FEMALE},
};

static double now_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static sm_loadcase *make_task(const refusal_task *t)
{
    sm_loadcase *lc = NULL;
    if (sm_loadcase_create(&lc) != SM_OK)
        return NULL;
    if (sm_loadcase_set_trunk_flexion(lc, t->trunk_deg * DEG) != SM_OK
        || sm_loadcase_set_hand_load(lc, t->hand_n) != SM_OK
        || sm_loadcase_set_hand_distance(lc, 1e-3 * t->distance_mm) != SM_OK
        || sm_loadcase_set_subject(lc, t->mass_kg, t->height_m, t->sex)
               != SM_OK) {
        sm_loadcase_free(lc);
        return NULL;
    }
    return lc;
}

/* One task: rounds cold solves, their median wall and thread CPU, the
 * status of the last and its error code (or its KD iterations). */
static int time_task(sm_solver *solver, const refusal_task *t, int rounds)
{
    sm_loadcase *lc = make_task(t);
    if (!lc) {
        fprintf(stderr, "bench_refusal: %s: load case refused\n", t->name);
        return 1;
    }
    double *wall = malloc((size_t)rounds * sizeof *wall);
    double *cpu = malloc((size_t)rounds * sizeof *cpu);
    sm_status st = SM_OK;
    int iterations = 0;
    for (int r = 0; wall && cpu && r < rounds; r++) {
        sm_result *res = NULL;
        double w0 = now_seconds(), c0 = bench_cpu_seconds();
        st = sm_solve(solver, lc, &res);
        cpu[r] = bench_cpu_seconds() - c0;
        wall[r] = now_seconds() - w0;
        iterations = res ? sm_result_iterations(res) : 0;
        sm_result_free(res);
    }
    if (wall && cpu) {
        const char *code = st == SM_OK ? "answered"
                                       : sm_failure_code_name(
                                           sm_solver_failure_code(solver));
        printf("%-52s %9.3f ms wall %9.3f ms CPU  %s", t->name,
               1e3 * bench_median(wall, rounds),
               1e3 * bench_median(cpu, rounds), code);
        if (st == SM_OK)
            printf(" (%d KD iterations)", iterations);
        printf("\n");
    }
    free(wall);
    free(cpu);
    sm_loadcase_free(lc);
    return 0;
}

int main(int argc, char **argv)
{
    int rounds = 3;
    for (int i = 1; i < argc; i++) {
        if (strncmp(argv[i], "rounds=", 7) == 0)
            rounds = atoi(argv[i] + 7);
        else {
            fprintf(stderr, "usage: bench_refusal [rounds=N]\n");
            return 2;
        }
    }
    if (rounds < 1)
        rounds = 1;
    sm_spine *sp = NULL;
    sm_muscles *mu = NULL;
    sm_solver *solver = NULL;
    if (sm_spine_create_default(&sp) != SM_OK
        || sm_muscles_create_default(&mu) != SM_OK
        || sm_solver_create(sp, mu, &solver) != SM_OK) {
        fprintf(stderr, "bench_refusal: cannot create the default model\n");
        return 1;
    }
    printf("bench_refusal: library %s, %d cold solves each (median)\n",
           sm_version(), rounds);
    int failed = 0;
    size_t n = sizeof tasks / sizeof tasks[0];
    for (size_t k = 0; k < n; k++)
        failed |= time_task(solver, &tasks[k], rounds);
    sm_solver_free(solver);
    sm_muscles_free(mu);
    sm_spine_free(sp);
    return failed;
}
