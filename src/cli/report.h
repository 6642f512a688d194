/* The results of one analysis, read out of an sm_result into plain arrays
 * before anything is printed (so an accessor failure can still be reported
 * with nothing on stdout), then printed as a text table or as the JSON
 * object of the command-line contract. */
#ifndef SPINEMECH_REPORT_H
#define SPINEMECH_REPORT_H

#include <cjson/cJSON.h>

#include "cli.h"
#include "run.h"
#include "spinemech.h"

typedef struct analysis_report {
    const run_config *config; /* borrowed: what was asked for */
    sm_method method;
    int has_cut;
    sm_level cut;
    int converged;
    int iterations;
    double residual_moment_nm;
    double residual_force_n;
    double body_residual_moment_nm[SM_BODY_COUNT]; /* at each rotation */
    double body_residual_force_n[SM_BODY_COUNT];
    double rotation_deviation_rad[SM_BODY_COUNT]; /* released vertebrae */
    double posture_departure_rad;                 /* the largest deviation ... */
    sm_body posture_departure_body;               /* ... and where (S1: none) */
    double strength_demand[SM_BODY_COUNT];        /* of each level's capacity, 0 ... 1 */
    double strength_demand_max;                   /* the largest ... */
    sm_body strength_demand_body;                 /* ... and where (S1: none) */
    int max_iter;                                 /* the KD iteration cap used */
    double pelvis_rad, lumbar_rad, trunk_rad;     /* of the load case */
    double hand_load_applied_n;                   /* of the load case */
    double body_mass_kg, body_height_m;           /* the subject of the load case */
    sm_sex sex;
    sm_disc_load discs[SM_LEVEL_COUNT];
    sm_risk_limit limits[SM_LIMIT_COUNT];                 /* the published limits */
    double risk_fraction[SM_LEVEL_COUNT][SM_LIMIT_COUNT]; /* of each limit */
    double external_moment_nm[SM_LEVEL_COUNT];            /* gravity + hands, flexion + */
    double hand_distance_m; /* reached, anterior of the L5-S1 disc centre */
    int muscle_count;
    sm_muscle_force *muscles; /* names owned by the sm_result */
    int contact_count;
    sm_wrap_contact *contacts; /* names owned by the sm_result */
    sm_pose poses[SM_BODY_COUNT];
    int has_iev; /* SLFBD and EMG */
    double iev_percent[SM_LEVEL_COUNT];
    int has_compression_error; /* SLFBD */
    double compression_error_percent[SM_LEVEL_COUNT];
    int has_gain; /* EMG */
    double gain_pa;
    double abdominal_emg[3]; /* EMG: RA, EO, IO as in the load case */
    double library_time_s;
    int has_timing; /* --repeat */
    int repeat;
    double time_per_analysis_us;
} analysis_report;

/* Reads everything out of @p result (which must outlive the report: the
 * names point into it). @p lc gives the posture actually analysed.
 * On failure returns the status and formats the message. */
sm_status report_collect(const sm_result *result, const sm_loadcase *lc, const run_config *config,
                         analysis_report *report, char message[CLI_MESSAGE_SIZE]);

/* A failed analysis, as the JSON error object of `analyze --json` and the
 * failure of a `batch` row give it (docs/cli.md, "Errors a program can act
 * on"). */
typedef struct analysis_failure {
    sm_failure_code code;
    const char *message;           /* borrowed: as printed after "spinemech: " */
    char reason[CLI_MESSAGE_SIZE]; /* the plain reason, "" if none */
    int has_level;                 /* beyond_strength, posture_bound */
    sm_body body;                  /* where the muscles lacked moment */
    double demand;                 /* required over capacity there (> 1; inf: none) */
    int has_external;              /* the analysis started */
    double external_moment_nm;     /* net external moment at L5-S1 */
    int has_strength;              /* with has_level: the refusal's demand */
    double strength_demand;        /* finite (sm_solver_failure_strength_demand) */
    sm_body strength_body;         /* the level it is read at */
    int has_posture;               /* posture_bound: the departure it needed */
    double posture_departure_rad;  /* signed, flexion + */
    double posture_bound_rad;      /* the bound it passes: the rotation
                                    * tolerance for a segment or a turn
                                    * before release, 11.2 / 7.2 of it
                                    * relative to the pelvis */
} analysis_failure;

/* The failure of @p status with @p message; with @p solver (may be NULL:
 * a failure before any solver existed) its code, reason, level, demand and
 * external moment (sm_solver_failure_*). */
void report_failure_collect(const sm_solver *solver, sm_status status, const char *message,
                            analysis_failure *failure);
/* A command-line refusal (exit 2): invalid_input with @p message. */
void report_failure_usage(const char *message, analysis_failure *failure);

/* Adds the failure's keys to @p object: error_code, reason, level,
 * strength_demand_percent, strength_demand_level, external_moment_Nm,
 * posture_departure_deg, posture_bound_deg (null where unknown). */
void report_failure_put_json(cJSON *object, const analysis_failure *failure, int *failed);

/* The JSON error object `analyze --json` prints on failure. NULL if an
 * allocation failed. */
cJSON *report_failure_to_json(const analysis_failure *failure);

/* Releases the arrays of a collected report. Safe on a zeroed report. */
void report_release(analysis_report *report);

/* Prints the readable tables on stdout. */
void report_print_text(const analysis_report *report);

/* Builds the JSON object of the command-line contract. Returns NULL if an
 * allocation failed. */
cJSON *report_to_json(const analysis_report *report);

#endif /* SPINEMECH_REPORT_H */
