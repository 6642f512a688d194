/**
 * @file spinemech.h
 * @brief libspinemech: trunk muscle forces and spinal loads in static lifting
 *        by the kinematics-driven (KD) method, with single-level comparators.
 *
 * This header is the whole public API. Everything not declared here is
 * private to the library.
 *
 * Conventions used throughout:
 * - Sagittal plane: x anterior, z superior; rotations positive in flexion.
 * - SI units: newtons, metres, radians, N·m. Degrees and millimetres appear
 *   only in the `spinemech` command-line tool.
 * - Every function that can fail returns an ::sm_status. On failure the
 *   handle involved keeps a detailed message (e.g. sm_solver_errmsg()) and
 *   is left unchanged and reusable. A function taking a handle as `const`
 *   (a getter) never writes to it, not even its message: it reports by its
 *   status alone, so a handle shared read-only is never written. The
 *   library never prints, exits or aborts.
 * - Ownership: an object returned through a `**out` parameter belongs to
 *   the caller and is released with the matching `_free` function; every
 *   `_free` accepts NULL. Input arrays are copied unless a parameter says
 *   "Borrowed".
 * - Threads: distinct handles may be used from different threads at once;
 *   never share one handle between threads without your own lock. A spine
 *   and a muscle set are never modified by a solver, so one pair may be
 *   shared read-only by any number of solvers on any number of threads. The
 *   Ipopt backend is not re-entrant (sequential MUMPS keeps global state):
 *   the library serialises its calls internally with a mutex.
 */
#ifndef SPINEMECH_H
#define SPINEMECH_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#if defined(_WIN32) && defined(SPINEMECH_SHARED_BUILD)
#define SM_API __declspec(dllexport)
#elif defined(__GNUC__) || defined(__clang__)
#define SM_API __attribute__((visibility("default")))
#else
#define SM_API
#endif

/** @name Version
 *  @{ */
#define SM_VERSION_MAJOR 1 /**< incompatible API/ABI changes; the SONAME */
#define SM_VERSION_MINOR 0 /**< compatible additions */
#define SM_VERSION_PATCH 0 /**< fixes */
/** MAJOR*10000 + MINOR*100 + PATCH, comparable with sm_version_number(). */
#define SM_VERSION_NUMBER \
    (SM_VERSION_MAJOR * 10000 + SM_VERSION_MINOR * 100 + SM_VERSION_PATCH)
/** "MAJOR.MINOR.PATCH" of the library actually linked. Static storage. */
SM_API const char *sm_version(void);
/** SM_VERSION_NUMBER of the library actually linked. */
SM_API int sm_version_number(void);
/** @} */

/** Status codes. New codes are only ever added at the end. */
typedef enum sm_status {
    SM_OK = 0,           /**< success */
    SM_E_INVALID = 1,    /**< an argument is NULL, not finite or out of range */
    SM_E_NOMEM = 2,      /**< an allocation failed */
    SM_E_INFEASIBLE = 3, /**< a required moment exceeds the muscles' capacity */
    SM_E_NOCONVERGE = 4, /**< an iteration did not reach its tolerance */
    SM_E_IO = 5,         /**< a file could not be read or written */
    SM_E_PARSE = 6,      /**< a model file is malformed */
    SM_E_BACKEND = 7     /**< the optimisation backend failed */
} sm_status;

/** Generic text for a status code. Static storage; never NULL. */
SM_API const char *sm_strerror(sm_status status);

/** Disc levels, caudal-most last, in the order used by every array. */
typedef enum sm_level {
    SM_LEVEL_T12_L1 = 0, /**< the T12-L1 disc, under the thorax */
    SM_LEVEL_L1_L2 = 1,  /**< the L1-L2 disc */
    SM_LEVEL_L2_L3 = 2,  /**< the L2-L3 disc */
    SM_LEVEL_L3_L4 = 3,  /**< the L3-L4 disc */
    SM_LEVEL_L4_L5 = 4,  /**< the L4-L5 disc */
    SM_LEVEL_L5_S1 = 5   /**< the lumbosacral disc, on the sacrum */
} sm_level;
/** Number of deformable motion segments (discs). */
#define SM_LEVEL_COUNT 6

/** "T12-L1" … "L5-S1"; NULL for an invalid level. Static storage. */
SM_API const char *sm_level_name(sm_level level);
/** Parses "T12-L1" … "L5-S1" (case-insensitive). SM_E_INVALID if unknown. */
SM_API sm_status sm_level_from_name(const char *name, sm_level *level);

/** Vertebral bodies of the model, caudal first. */
typedef enum sm_body {
    SM_BODY_S1 = 0,  /**< sacrum and pelvis, rotation prescribed, fixed */
    SM_BODY_L5 = 1,  /**< the fifth lumbar vertebra */
    SM_BODY_L4 = 2,  /**< the fourth lumbar vertebra */
    SM_BODY_L3 = 3,  /**< the third lumbar vertebra */
    SM_BODY_L2 = 4,  /**< the second lumbar vertebra */
    SM_BODY_L1 = 5,  /**< the first lumbar vertebra */
    SM_BODY_T12 = 6  /**< T12 with the rigid T1-T12 thorax */
} sm_body;
#define SM_BODY_COUNT 7 /**< number of rigid bodies */
/** "S1", "L5", … "L1", "T12"; NULL for an invalid body. Static storage. */
SM_API const char *sm_body_name(sm_body body);

/* ------------------------------------------------------------------------ */
/** @name Opaque handles
 *  @{ */
typedef struct sm_spine sm_spine;       /**< vertebrae, segments, wrap points */
typedef struct sm_muscles sm_muscles;   /**< fascicles */
typedef struct sm_loadcase sm_loadcase; /**< posture, loads, EMG inputs */
typedef struct sm_solver sm_solver;     /**< method, options, workspace */
typedef struct sm_result sm_result;     /**< everything computed */
/** @} */

/* ------------------------------------------------------------------------ */
/** @name Spine
 *  @{ */

/** Creates the embedded default T1-S1 passive spine (docs/model.md).
 *  @param out receives the spine; free with sm_spine_free(). */
SM_API sm_status sm_spine_create_default(sm_spine **out);
/** Deep copy. @param spine the spine to copy (not modified).
 *  @param out receives the copy; free with sm_spine_free(). */
SM_API sm_status sm_spine_clone(const sm_spine *spine, sm_spine **out);
/** Releases a spine. NULL is a no-op. A spine must outlive every solver
 *  created with it. */
SM_API void sm_spine_free(sm_spine *spine);
/** Last detailed error message of this handle ("" if none). Valid until the
 *  next call on the handle. */
SM_API const char *sm_spine_errmsg(const sm_spine *spine);
/** Reference (upright) position of a body's node, metres. SM_E_INVALID for
 *  an invalid body or a NULL pointer; as a const getter it sets no
 *  message. */
SM_API sm_status sm_spine_body_position(const sm_spine *spine, sm_body body,
                                        double *x, double *z);
/** Scales the three stiffnesses of one segment (axial, shear, sagittal
 *  moment); each factor finite and within 1e-4 … 1e4. Used for sensitivity
 *  studies. Factors compound with earlier calls; SM_E_INVALID (and nothing
 *  changed) when a resulting law parameter would leave the limits of the
 *  model-file format (docs/model-format.md), so a scaled spine always
 *  analyses without overflow and reads back from the file sm_model_save()
 *  writes of it. */
SM_API sm_status sm_spine_scale_segment(sm_spine *spine, sm_level level,
                                        double axial, double shear,
                                        double moment);
/** @} */

/* ------------------------------------------------------------------------ */
/** @name Muscles
 *  @{ */

/** Creates the embedded default set of 64 fascicles (32 per side: the
 *  paper's Table 1 and MF-L1-L3, MF-L1-L4, MF-L1-L5 and QL-T12, docs/model.md
 *  §5). Each named fascicle stands for its left and right copy.
 *  @param out receives the set; free with sm_muscles_free(). */
SM_API sm_status sm_muscles_create_default(sm_muscles **out);
/** Deep copy. @param muscles the set to copy (not modified).
 *  @param out receives the copy; free with sm_muscles_free(). */
SM_API sm_status sm_muscles_clone(const sm_muscles *muscles,
                                  sm_muscles **out);
/** Releases a muscle set. NULL is a no-op. Must outlive its solvers. */
SM_API void sm_muscles_free(sm_muscles *muscles);
/** Last detailed error message of this handle ("" if none). */
SM_API const char *sm_muscles_errmsg(const sm_muscles *muscles);
/** Number of named fascicles (per side); 0 for NULL. */
SM_API int sm_muscles_count(const sm_muscles *muscles);
/** Name of fascicle @p index ("LGPT", "MF-L3", …); NULL if out of range.
 *  Owned by the set; valid while it lives. */
SM_API const char *sm_muscles_name(const sm_muscles *muscles, int index);
/** Index of the fascicle called @p name; SM_E_INVALID if there is none or
 *  a pointer is NULL. As a const getter it sets no message. */
SM_API sm_status sm_muscles_find(const sm_muscles *muscles, const char *name,
                                 int *index);
/** PCSA of one side (m²) and rest length (m) of a fascicle; either pointer
 *  may be NULL. SM_E_INVALID for an index out of range; as a const getter
 *  it sets no message. */
SM_API sm_status sm_muscles_get(const sm_muscles *muscles, int index,
                                double *pcsa_m2, double *rest_length_m);
/** Sets the PCSA of one side (m², finite, 1e-6 … 0.1: the model file's
 *  limits; below them the load sharing leaves double precision). */
SM_API sm_status sm_muscles_set_pcsa(sm_muscles *muscles, int index,
                                     double pcsa_m2);
/** @} */

/* ------------------------------------------------------------------------ */
/** @name Parameters: defaults and bounds
 *  Every scalar option of a solver and of a load case is held once in the
 *  library, with its default, its bounds and its unit (one table,
 *  lib/params.c). The setters, sm_solver_set_def(), sm_loadcase_set_def(),
 *  the `spinemech` tool and the Python package all check against it, so a
 *  caller asks for a range instead of copying it (as zstd's
 *  ZSTD_cParam_getBounds()). Values are in SI units, angles in radians.
 *  @{ */

/** A scalar parameter of a solver (sm_solver_def) or a load case
 *  (sm_loadcase_def). New parameters are only ever added at the end. */
typedef enum sm_param {
    SM_PARAM_WRAP_REDUCTION = 0,     /**< sm_solver_def::wrap_reduction */
    SM_PARAM_COST_EXPONENT = 1,      /**< sm_solver_def::cost_exponent */
    SM_PARAM_MAX_STRESS = 2,         /**< sm_solver_def::max_stress_pa */
    SM_PARAM_TOL_FORCE = 3,          /**< sm_solver_def::tol_force_n */
    SM_PARAM_TOL_MOMENT = 4,         /**< sm_solver_def::tol_moment_nm */
    SM_PARAM_MAX_ITER = 5,           /**< sm_solver_def::max_iter */
    SM_PARAM_WARM_START = 6,         /**< sm_solver_def::warm_start_max_angle_rad */
    SM_PARAM_ROTATION_TOLERANCE = 7, /**< sm_solver_def::rotation_tolerance_rad */
    SM_PARAM_PELVIS = 8,             /**< sm_loadcase_def::pelvis_rad */
    SM_PARAM_LUMBAR = 9,             /**< sm_loadcase_def::lumbar_rad */
    SM_PARAM_TRUNK = 10,             /**< sm_loadcase_def::trunk_rad, the sum
                                          pelvis + lumbar */
    SM_PARAM_TRUNK_ALONE = 11,       /**< sm_loadcase_def::trunk_rad given
                                          alone (the lumbopelvic rhythm) */
    SM_PARAM_HAND_LOAD = 12,         /**< sm_loadcase_def::hand_load_n */
    SM_PARAM_HAND_ANTERIOR = 13,     /**< sm_loadcase_def::hand_anterior_m */
    SM_PARAM_HAND_BELOW = 14,        /**< sm_loadcase_def::hand_below_m */
    SM_PARAM_HAND_DISTANCE = 15,     /**< sm_loadcase_def::hand_distance_m */
    SM_PARAM_BODY_MASS = 16,         /**< sm_loadcase_def::body_mass_kg */
    SM_PARAM_BODY_HEIGHT = 17,       /**< sm_loadcase_def::body_height_m */
    SM_PARAM_GRAVITY_SCALE = 18,     /**< sm_loadcase_def::gravity_scale */
    SM_PARAM_EMG = 19                /**< a value of sm_loadcase_set_emg() */
} sm_param;
/** Number of parameters. */
#define SM_PARAM_COUNT 20

/** Default and bounds of one parameter. The strings have static storage. */
typedef struct sm_bounds {
    const char *name;  /**< the definition struct's field, "max_stress_pa" */
    const char *label; /**< in words, for messages: "maximum active stress" */
    const char *unit;  /**< SI unit: "Pa", "rad", "N", "m", "kg"; "" if none */
    double def;        /**< default of a new solver or load case */
    double min;        /**< lowest value accepted (see min_open) */
    double max;        /**< highest value accepted (see max_open) */
    int min_open;      /**< 1: min itself is refused (value > min) */
    int max_open;      /**< 1: max itself is refused (value < max) */
    int integer;       /**< 1: only whole numbers (sm_solver_def::max_iter) */
} sm_bounds;

/** Default and bounds of @p param. SM_E_INVALID for an unknown parameter
 *  or a NULL @p out. */
SM_API sm_status sm_param_bounds(sm_param param, sm_bounds *out);
/** SM_OK if @p value is finite and within the bounds of @p param (and
 *  whole, for an integer parameter), else SM_E_INVALID (also for an
 *  unknown parameter). What every setter checks. */
SM_API sm_status sm_param_check(sm_param param, double value);
/** @} */


/* ------------------------------------------------------------------------ */
/** @name Load case
 *  @{ */

/** Creates the paper's reference load case: trunk flexion 46° (pelvis 16°,
 *  lumbar 30° partitioned 8/13/16/23/26/14 % from T12-L1 to L5-S1), 180 N
 *  in the hands directly below the shoulders (arms along gravity), 387 N of
 *  upper-body gravity, and the paper's measured upright EMG values (used
 *  only by the EMG-assisted comparator, under the default set's group names:
 *  a muscle set without one of those names simply does not use that value;
 *  only names given to sm_loadcase_set_emg() must be in the set).
 *  @param out receives the load case; free with sm_loadcase_free(). */
SM_API sm_status sm_loadcase_create(sm_loadcase **out);
/** Deep copy. @param lc the load case to copy (not modified).
 *  @param out receives the copy; free with sm_loadcase_free(). */
SM_API sm_status sm_loadcase_clone(const sm_loadcase *lc, sm_loadcase **out);
/** Releases a load case. NULL is a no-op. */
SM_API void sm_loadcase_free(sm_loadcase *lc);
/** Last detailed error message of this handle ("" if none). */
SM_API const char *sm_loadcase_errmsg(const sm_loadcase *lc);

/** Sets pelvis and total lumbar rotation (rad, each within ±π/2); the trunk
 *  (T12) rotation is their sum and must also lie within ±π/2
 *  (SM_PARAM_PELVIS, SM_PARAM_LUMBAR, SM_PARAM_TRUNK). Like every load-case
 *  setter, it changes its fields of the load case's definition and sets it
 *  with sm_loadcase_set_def(): same checks, same messages. */
SM_API sm_status sm_loadcase_set_posture(sm_loadcase *lc, double pelvis_rad,
                                         double lumbar_rad);
/** Sets the trunk rotation alone (rad, within [−π/6, π/2]:
 *  SM_PARAM_TRUNK_ALONE); pelvis and lumbar parts follow the lumbopelvic
 *  rhythm documented in docs/model.md (the posture rule of
 *  sm_posture_resolve() for a trunk given alone). */
SM_API sm_status sm_loadcase_set_trunk_flexion(sm_loadcase *lc,
                                               double trunk_rad);
/** Current pelvis, lumbar and trunk rotations (rad); any pointer may be NULL. */
SM_API sm_status sm_loadcase_get_posture(const sm_loadcase *lc,
                                         double *pelvis_rad,
                                         double *lumbar_rad,
                                         double *trunk_rad);
/** Sets the share of total lumbar rotation taken by each segment, ordered
 *  T12-L1 … L5-S1; each finite and ≥ 0, summing to 1 within 1e-9.
 *  Copied. */
SM_API sm_status sm_loadcase_set_lumbar_partition(sm_loadcase *lc,
                                                  const double share[6]);
/** Sets the weight held in the hands (N, finite, 0 … 5000:
 *  SM_PARAM_HAND_LOAD). */
SM_API sm_status sm_loadcase_set_hand_load(sm_loadcase *lc, double newtons);
/** The weight held in the hands (N), as set or by default 180. SM_E_INVALID
 *  for a NULL pointer; as a const getter it sets no message. */
SM_API sm_status sm_loadcase_get_hand_load(const sm_loadcase *lc,
                                           double *newtons);
/** Sets the hand position: horizontal distance anterior of the T3 centre and
 *  vertical distance below it, in metres, in the posture of the load case
 *  (the arms hang along gravity). Replaces a hand distance set with
 *  sm_loadcase_set_hand_distance(). Without either, the model's default
 *  rule places the hands (docs/model.md section 4). */
SM_API sm_status sm_loadcase_set_hand_position(sm_loadcase *lc,
                                               double anterior_m,
                                               double below_m);
/** Sets where the hands hold their load as a task input: the horizontal
 *  distance (m) of the hand load's line of action anterior of the L5-S1
 *  disc centre in the loaded posture, i.e. in the final, deformed
 *  configuration of the analysis (the solver places the hands so that this
 *  holds within 1e-7 m; sm_result_hand_distance() reports the distance
 *  reached). Negative is posterior. Finite and within −0.5 … 1.2 m (half a
 *  metre behind the disc to about an arm's length plus a trunk's in front).
 *  Replaces a position set with sm_loadcase_set_hand_position(); the hands
 *  stay at the height of the default rule, which a vertical load does not
 *  feel. */
SM_API sm_status sm_loadcase_set_hand_distance(sm_loadcase *lc,
                                               double metres);
/** Hand distance given with sm_loadcase_set_hand_distance().
 *  @param lc the load case (not modified; as a const getter it sets no
 *         message).
 *  @param given receives 1 if a hand distance is set, 0 if the hands are
 *         placed by the default rule or by sm_loadcase_set_hand_position();
 *         may be NULL.
 *  @param metres receives the distance if set, else 0; may be NULL. */
SM_API sm_status sm_loadcase_get_hand_distance(const sm_loadcase *lc,
                                               int *given, double *metres);
/** Returns the hands to the model's default placement: clears a hand
 *  distance and a hand position. */
SM_API sm_status sm_loadcase_reset_hand_position(sm_loadcase *lc);
/** Sex of the subject, for the segment-mass table of the scaling. */
typedef enum sm_sex {
    SM_SEX_MALE = 0,  /**< male (the reference subject) */
    SM_SEX_FEMALE = 1 /**< female */
} sm_sex;

/** Body mass of the reference subject the default model stands for, kg
 *  (the paper's subjects). */
#define SM_SUBJECT_REFERENCE_MASS_KG 74.0
/** Body height of the reference subject, m (the paper's subjects). */
#define SM_SUBJECT_REFERENCE_HEIGHT_M 1.77

/** Sets the subject: body mass (kg, 30 … 200), body height (m, 1.2 … 2.2)
 *  and sex. The solver scales the model it borrows to this subject,
 *  relative to the reference subject (74 kg, 1.77 m, male): every
 *  position and length by height, each gravity load by mass and by the
 *  sex's segment-mass fraction (de Leva 1996), each PCSA by mass
 *  (docs/guide.md, "The subject"). The reference subject (the default)
 *  analyses the model unscaled, bit for bit. */
SM_API sm_status sm_loadcase_set_subject(sm_loadcase *lc, double body_mass_kg,
                                         double body_height_m, sm_sex sex);
/** The subject of the load case; any pointer may be NULL. As a const
 *  getter it sets no message. */
SM_API sm_status sm_loadcase_get_subject(const sm_loadcase *lc,
                                         double *body_mass_kg,
                                         double *body_height_m, sm_sex *sex);
/** Scales the upper-body gravity (default 387 N) by @p factor (0 … 5:
 *  SM_PARAM_GRAVITY_SCALE). */
SM_API sm_status sm_loadcase_scale_gravity(sm_loadcase *lc, double factor);
/** Sets the normalised EMG (fraction of MVC, 0 … 1) of a fascicle by name,
 *  for the EMG-assisted comparator: "RA", "EO", "IO", "ICPT", "LGPT",
 *  "MF-L3", … or a group name ("MF", "ICPL", "LGPL", "QL", "IP") for all its
 *  fascicles. Any fascicle or group name of the muscle set the load case is
 *  solved with may be given (1 … 23 printable ASCII characters, no space;
 *  custom model files have their own names); sm_solve() with SM_METHOD_EMG
 *  returns SM_E_INVALID, naming it, for a name its set does not have. A
 *  fascicle takes whichever of its own value and its group's was set
 *  later: "MF-L3" then "MF" gives every MF fascicle the group's value. */
SM_API sm_status sm_loadcase_set_emg(sm_loadcase *lc, const char *muscle,
                                     double fraction);
/** Normalised EMG currently set for a fascicle or group by name (0 if
 *  none); a name "GROUP-…" also sees its group's value (the later set
 *  applies, as in the analysis). SM_E_INVALID for a name that is not a
 *  valid name or a NULL pointer; as a const getter it sets no message. */
SM_API sm_status sm_loadcase_get_emg(const sm_loadcase *lc,
                                     const char *muscle, double *fraction);

/** Which rotations of a posture are given (sm_loadcase_def::posture_given),
 *  for the posture rule of sm_posture_resolve(). */
#define SM_POSTURE_TRUNK 1u  /**< sm_loadcase_def::trunk_rad is given */
#define SM_POSTURE_PELVIS 2u /**< sm_loadcase_def::pelvis_rad is given */
#define SM_POSTURE_LUMBAR 4u /**< sm_loadcase_def::lumbar_rad is given */

/** How the hands are placed (sm_loadcase_def::hand_rule). */
typedef enum sm_hand_rule {
    SM_HAND_DEFAULT = 0,  /**< the model's default rule (docs/model.md §4) */
    SM_HAND_POSITION = 1, /**< hand_anterior_m and hand_below_m of T3, as
                               sm_loadcase_set_hand_position() */
    SM_HAND_DISTANCE = 2  /**< hand_distance_m anterior of the L5-S1 disc,
                               as sm_loadcase_set_hand_distance() */
} sm_hand_rule;

/** Version of sm_loadcase_def this header describes. The struct only ever
 *  grows at its end, one version per addition; a library accepts every
 *  version up to its own and reads no byte beyond the caller's version
 *  (docs/guide.md, "Definitions that grow"). Version 1: 1.0.0, the fields
 *  up to gravity_scale. */
#define SM_LOADCASE_DEF_VERSION 1

/** Everything of a load case but its EMG inputs (those stay set by name
 *  with sm_loadcase_set_emg()), as a plain struct: fill it with
 *  sm_loadcase_def_init(&def, SM_LOADCASE_DEF_VERSION), change what
 *  differs, pass it to sm_loadcase_create_def() or sm_loadcase_set_def(). Defaults and bounds
 *  of each number: sm_param_bounds(). */
typedef struct sm_loadcase_def {
    int version;            /**< SM_LOADCASE_DEF_VERSION */
    /** SM_POSTURE_* bits: which of the three rotations are given; the
     *  others follow from the posture rule (sm_posture_resolve()). Default
     *  SM_POSTURE_PELVIS | SM_POSTURE_LUMBAR. */
    unsigned posture_given;
    double trunk_rad;       /**< T12 rotation, flexion + (SM_PARAM_TRUNK) */
    double pelvis_rad;      /**< pelvis rotation (SM_PARAM_PELVIS) */
    double lumbar_rad;      /**< total lumbar rotation (SM_PARAM_LUMBAR) */
    /** Share of the lumbar rotation per segment, T12-L1 … L5-S1; each ≥ 0,
     *  summing to 1 within 1e-9 (sm_loadcase_set_lumbar_partition()). */
    double lumbar_partition[SM_LEVEL_COUNT];
    double hand_load_n;     /**< weight in the hands (SM_PARAM_HAND_LOAD) */
    sm_hand_rule hand_rule; /**< which of the hand fields below apply */
    double hand_anterior_m; /**< SM_HAND_POSITION: anterior of T3 */
    double hand_below_m;    /**< SM_HAND_POSITION: below T3 */
    double hand_distance_m; /**< SM_HAND_DISTANCE: anterior of the L5-S1
                                 disc centre in the loaded posture */
    double body_mass_kg;    /**< the subject (sm_loadcase_set_subject()) */
    double body_height_m;   /**< the subject's height */
    sm_sex sex;             /**< the subject's sex */
    double gravity_scale;   /**< factor on the upper-body gravity */
} sm_loadcase_def;

/** Fills @p def with the defaults of sm_loadcase_create() (exactly what a
 *  new load case holds), in the shape of definition version @p version:
 *  writes exactly the fields of that version (and not a byte beyond) and
 *  sets def->version to it. Pass SM_LOADCASE_DEF_VERSION, the version of
 *  the header you compile with:
 *  @code sm_loadcase_def d; sm_loadcase_def_init(&d, SM_LOADCASE_DEF_VERSION); @endcode
 *  SM_E_INVALID (nothing written) for a NULL @p def or a version that is
 *  not 1 … this library's SM_LOADCASE_DEF_VERSION. */
SM_API sm_status sm_loadcase_def_init(sm_loadcase_def *def, int version);
/** The 1.0 call: sm_loadcase_def_init(def, 1). Writes the version-1 shape
 *  of 1.0.0 whatever this library's version; kept for programs built
 *  against 1.0 (new code calls sm_loadcase_def_init()). */
SM_API sm_status sm_loadcase_def_default(sm_loadcase_def *def);
/** Creates a load case from @p def (NULL: the defaults), with the default
 *  EMG inputs of sm_loadcase_create(). On SM_E_INVALID no load case is
 *  made; @p errbuf (may be NULL) receives at most @p errlen bytes of the
 *  message naming the bad field, as sm_loadcase_set_def() writes it.
 *  @param def the load case; copied; may be NULL.
 *  @param out receives the load case; free with sm_loadcase_free().
 *  @param errbuf receives the message on failure; may be NULL.
 *  @param errlen size of @p errbuf in bytes. */
SM_API sm_status sm_loadcase_create_def(const sm_loadcase_def *def,
                                        sm_loadcase **out, char *errbuf,
                                        size_t errlen);
/** Sets every field of @p def at once, all or nothing: every field is
 *  checked first against its bounds (sm_param_bounds()), the posture
 *  through the posture rule; on SM_E_INVALID the load case is unchanged
 *  and its message names the field ("sm_loadcase_set_def: hand_load_n
 *  (hand load) = -5 N is not within [0, 5000] N"). Reads def->version
 *  first: a definition of an older version sets its own fields and the
 *  newer ones to their defaults, and no byte beyond its version's fields
 *  is read. SM_E_INVALID also for a version that is not 1 …
 *  SM_LOADCASE_DEF_VERSION. EMG inputs are kept. On success the load
 *  case's message is "" (as after every successful setter). */
SM_API sm_status sm_loadcase_set_def(sm_loadcase *lc,
                                     const sm_loadcase_def *def);
/** The load case as a definition of version @p version (writes exactly
 *  that version's fields, def->version = @p version): posture_given is
 *  SM_POSTURE_PELVIS | SM_POSTURE_LUMBAR, with trunk_rad their sum; the
 *  hand fields of the rules not in use are 0. SM_E_INVALID for an unknown
 *  version or a NULL pointer. As a const getter it sets no message. */
SM_API sm_status sm_loadcase_get_def_version(const sm_loadcase *lc,
                                             sm_loadcase_def *def,
                                             int version);
/** The 1.0 call: sm_loadcase_get_def_version(lc, def, 1), the shape of
 *  1.0.0 whatever this library's version. */
SM_API sm_status sm_loadcase_get_def(const sm_loadcase *lc,
                                     sm_loadcase_def *def);
/** The posture rule, which sm_loadcase_set_def() applies and the tool and
 *  the Python package use for their options: from the rotations @p given
 *  (SM_POSTURE_* bits), the pelvis and lumbar rotations analysed.
 *  - trunk alone: the lumbopelvic rhythm (as
 *    sm_loadcase_set_trunk_flexion()), trunk within SM_PARAM_TRUNK_ALONE;
 *  - trunk and one part: the other part is the difference;
 *  - pelvis and lumbar: those; with the trunk too, it must equal their
 *    sum within 1e-9 degrees;
 *  - one part alone: the other part keeps the default of a new load case;
 *  - nothing: the default posture.
 *  Every resulting rotation, and the trunk, must lie within its bounds.
 *  @param given SM_POSTURE_* bits: which of the next three are given.
 *  @param trunk_rad trunk rotation (read if given).
 *  @param pelvis_rad pelvis rotation (read if given).
 *  @param lumbar_rad total lumbar rotation (read if given).
 *  @param pelvis_out receives the pelvis rotation; may be NULL.
 *  @param lumbar_out receives the lumbar rotation; may be NULL.
 *  @param bad on SM_E_INVALID receives the parameter refused
 *         (SM_PARAM_TRUNK also when the three given do not add up); may be
 *         NULL.
 *  @param bad_value on SM_E_INVALID receives the value refused (a derived
 *         one, e.g. trunk − pelvis, where it was derived); may be NULL.
 *  @return SM_OK or SM_E_INVALID (a rotation not finite or out of bounds,
 *          the three not adding up, an unknown bit in @p given). */
SM_API sm_status sm_posture_resolve(unsigned given, double trunk_rad,
                                    double pelvis_rad, double lumbar_rad,
                                    double *pelvis_out, double *lumbar_out,
                                    sm_param *bad, double *bad_value);
/** @} */

/* ------------------------------------------------------------------------ */
/** @name Solver
 *  @{ */

/** Analysis method. */
typedef enum sm_method {
    SM_METHOD_KD = 0,    /**< kinematics-driven, equilibrium at every level */
    SM_METHOD_SLFBD = 1, /**< KD, then single-level FBD optimisation at a cut */
    SM_METHOD_EMG = 2    /**< KD, then EMG-assisted single-level FBD at a cut */
} sm_method;

/** Path of the global extensors (ICPT, LGPT). */
typedef enum sm_wrap_mode {
    SM_WRAP_STRAIGHT = 0, /**< straight lines, no contact */
    SM_WRAP_WRAP = 1,     /**< wrapping at the standing critical lever arms */
    SM_WRAP_REDUCED = 2   /**< wrapping at critical lever arms reduced by the
                               wrap reduction (default 10 %) */
} sm_wrap_mode;

/** Load-sharing optimiser. */
typedef enum sm_backend {
    SM_BACKEND_FAST = 0, /**< exact dual Newton for the separable problem */
    SM_BACKEND_IPOPT = 1 /**< Ipopt interior point (serialised internally) */
} sm_backend;

/** 1 if this build of the library has @p backend, else 0 (also for an
 *  unknown value). The fast backend is always there; the Ipopt backend is
 *  left out of a build configured with -DSPINEMECH_WITH_IPOPT=OFF, and is
 *  the plugin libspinemech-ipopt.so.1 otherwise, loaded (with Ipopt) by the
 *  first call that asks for it, this one included: 0 when it cannot be
 *  loaded. When 0, sm_solver_set_backend(s, SM_BACKEND_IPOPT) fails with
 *  SM_E_BACKEND and a message saying why. */
SM_API int sm_backend_available(sm_backend backend);

/** Version of sm_solver_def this header describes. The struct only ever
 *  grows at its end, one version per addition; a library accepts every
 *  version up to its own and reads no byte beyond the caller's version
 *  (docs/guide.md, "Definitions that grow"). Version 1: 1.0.0, the fields
 *  up to rotation_tolerance_rad. */
#define SM_SOLVER_DEF_VERSION 1

/** Every option of a solver as a plain struct: fill it with
 *  sm_solver_def_init(&def, SM_SOLVER_DEF_VERSION), change what differs,
 *  pass it to
 *  sm_solver_create_def() or sm_solver_set_def(). Each field has the
 *  meaning of its individual setter below; defaults and bounds of each
 *  number: sm_param_bounds(). */
typedef struct sm_solver_def {
    int version;              /**< SM_SOLVER_DEF_VERSION */
    sm_method method;         /**< analysis method (sm_solver_set_method()) */
    sm_level cut;             /**< disc of the single-level comparators;
                                   checked for every method */
    sm_wrap_mode wrap;        /**< path of the global extensors */
    double wrap_reduction;    /**< for SM_WRAP_REDUCED (SM_PARAM_WRAP_REDUCTION) */
    sm_backend backend;       /**< load-sharing optimiser */
    int rigid_translation;    /**< 0 or 1 (sm_solver_set_rigid_translation()) */
    double cost_exponent;     /**< SM_PARAM_COST_EXPONENT */
    double max_stress_pa;     /**< SM_PARAM_MAX_STRESS */
    double tol_force_n;       /**< SM_PARAM_TOL_FORCE */
    double tol_moment_nm;     /**< SM_PARAM_TOL_MOMENT */
    int max_iter;             /**< SM_PARAM_MAX_ITER */
    double warm_start_max_angle_rad; /**< SM_PARAM_WARM_START; 0: off */
    double rotation_tolerance_rad;   /**< SM_PARAM_ROTATION_TOLERANCE */
} sm_solver_def;

/** Fills @p def with the options of a new solver, in the shape of
 *  definition version @p version: writes exactly the fields of that
 *  version (and not a byte beyond) and sets def->version to it. Pass
 *  SM_SOLVER_DEF_VERSION, the version of the header you compile with:
 *  @code sm_solver_def d; sm_solver_def_init(&d, SM_SOLVER_DEF_VERSION); @endcode
 *  SM_E_INVALID (nothing written) for a NULL @p def or a version that is
 *  not 1 … this library's SM_SOLVER_DEF_VERSION. */
SM_API sm_status sm_solver_def_init(sm_solver_def *def, int version);
/** The 1.0 call: sm_solver_def_init(def, 1). Writes the version-1 shape of
 *  1.0.0 whatever this library's version; kept for programs built against
 *  1.0 (new code calls sm_solver_def_init()). */
SM_API sm_status sm_solver_def_default(sm_solver_def *def);
/** Creates a solver with the options of @p def (NULL: the defaults). On a
 *  bad definition (SM_E_INVALID, SM_E_BACKEND) no solver is made and
 *  @p errbuf (may be NULL) receives at most @p errlen bytes of the message
 *  naming the bad field, as sm_solver_set_def() writes it.
 *  @param spine Borrowed; must outlive the solver; not modified.
 *  @param muscles Borrowed; must outlive the solver; not modified.
 *  @param def the options; copied; may be NULL.
 *  @param out receives the solver; free with sm_solver_free().
 *  @param errbuf receives the message on failure; may be NULL.
 *  @param errlen size of @p errbuf in bytes. */
SM_API sm_status sm_solver_create_def(const sm_spine *spine,
                                      const sm_muscles *muscles,
                                      const sm_solver_def *def,
                                      sm_solver **out, char *errbuf,
                                      size_t errlen);
/** Sets every option of @p def at once, all or nothing: every field is
 *  checked first (numbers against sm_param_bounds(), enumerations against
 *  their values, the backend against sm_backend_available()); on failure
 *  the solver is unchanged and its message names the field
 *  ("sm_solver_set_def: max_stress_pa (maximum active stress) = 1e+09 Pa
 *  is not within [10000, 5e+06] Pa"). Reads def->version first: a
 *  definition of an older version sets its own fields and the newer ones
 *  to their defaults, and no byte beyond its version's fields is read.
 *  SM_E_INVALID also for a version that is not 1 … SM_SOLVER_DEF_VERSION;
 *  SM_E_BACKEND for a backend not in this build. On success the solver's
 *  message is "" (as after every successful setter). */
SM_API sm_status sm_solver_set_def(sm_solver *solver, const sm_solver_def *def);
/** The solver's options as a definition of version @p version (writes
 *  exactly that version's fields, def->version = @p version). SM_E_INVALID
 *  for an unknown version or a NULL pointer. As a const getter it sets no
 *  message. */
SM_API sm_status sm_solver_get_def_version(const sm_solver *solver,
                                           sm_solver_def *def, int version);
/** The 1.0 call: sm_solver_get_def_version(solver, def, 1), the shape of
 *  1.0.0 whatever this library's version. */
SM_API sm_status sm_solver_get_def(const sm_solver *solver, sm_solver_def *def);

/** Creates a solver for a spine and a muscle set with default options
 *  (KD, wrap, fast backend, cubic stress cost: sm_solver_def_default()).
 *  @param spine Borrowed; must outlive the solver; not modified.
 *  @param muscles Borrowed; must outlive the solver; not modified.
 *  @param out receives the solver; free with sm_solver_free(). */
SM_API sm_status sm_solver_create(const sm_spine *spine,
                                  const sm_muscles *muscles,
                                  sm_solver **out);
/** Releases a solver. NULL is a no-op. Results it produced stay valid. */
SM_API void sm_solver_free(sm_solver *solver);
/** Last detailed error message of this solver ("" if none), e.g.
 *  "L4-L5: required moment 212.4 N·m exceeds capacity 180.1 N·m". Valid
 *  until the next call on the solver. */
SM_API const char *sm_solver_errmsg(const sm_solver *solver);

/** Sets the method; @p cut is the disc of the single-level comparators
 *  (ignored for SM_METHOD_KD). Like every option setter, it changes its
 *  fields of the solver's definition and sets it with sm_solver_set_def():
 *  same checks, same messages. */
SM_API sm_status sm_solver_set_method(sm_solver *solver, sm_method method,
                                      sm_level cut);
/** Sets the wrapping mode and, for SM_WRAP_REDUCED, the fractional
 *  reduction of the critical lever arms (0 ≤ reduction < 0.5). */
SM_API sm_status sm_solver_set_wrap(sm_solver *solver, sm_wrap_mode mode,
                                    double reduction);
/** Chooses the load-sharing backend. SM_E_BACKEND (with a message) for
 *  SM_BACKEND_IPOPT in a build without it (sm_backend_available()). */
SM_API sm_status sm_solver_set_backend(sm_solver *solver, sm_backend backend);
/** With @p on non-zero, multiplies the axial and shear stiffness of every
 *  segment by 1000 (the paper's "no translational DOF" variant) and keeps
 *  65 % of the compression stiffening of its sagittal moment (a calibrated
 *  share, docs/model.md section 3.2). */
SM_API sm_status sm_solver_set_rigid_translation(sm_solver *solver, int on);
/** Exponent p of the cost Σ (F/PCSA)^p; finite, 2 ≤ p ≤ 10; default 3
 *  (SM_PARAM_COST_EXPONENT). */
SM_API sm_status sm_solver_set_cost_exponent(sm_solver *solver, double p);
/** Maximum active stress σmax (Pa, finite, 1e4 … 5e6); default 1.0 MPa
 *  (docs/model.md §6; the paper's 0.6 MPa is set with 0.6e6).
 *  Bounds and default: sm_param_bounds(SM_PARAM_MAX_STRESS). */
SM_API sm_status sm_solver_set_max_stress(sm_solver *solver, double pa);
/** KD convergence: change of muscle forces (N) and residual moment (N·m)
 *  between iterations, and the iteration cap (1 … 10000). Defaults 1e-3 N,
 *  1e-3 N·m, 200. A run that reaches the cap with every level's residual
 *  moment and every translational residual within these tolerances (and no
 *  level lacking moment) is converged (docs/model.md §8). */
SM_API sm_status sm_solver_set_tolerance(sm_solver *solver, double force_n,
                                         double moment_nm, int max_iter);
/** Warm start for sweeps (its heuristic is experimental: see the
 *  "Experimental" section at the end of this header): when every body
 *  rotation of the next load case
 *  lies within @p max_angle_rad of the solver's last converged analysis
 *  (same options), the KD iteration starts from that analysis's deformed
 *  state and forces instead of the passive spine; a warm start that fails,
 *  or that releases a vertebra (sm_solver_set_rotation_tolerance()), is
 *  retried cold. Results agree with a cold start to the KD tolerance,
 *  not bit for bit, except next to a level whose fascicles sit at their
 *  capacity, where the two can differ by a few tenths of a newton
 *  (docs/performance.md). 0 (the default) disables it; finite,
 *  0 ... pi/2. */
SM_API sm_status sm_solver_set_warm_start(sm_solver *solver,
                                          double max_angle_rad);

/** Where the muscles inserted on a vertebra cannot supply the moment its
 *  prescribed rotation needs, the KD iteration releases that rotation:
 *  those muscles stay at their capacity and the passive spine carries the
 *  rest, which takes the vertebra slightly away from the prescription
 *  (sm_result_rotation_deviation() reports by how much). The analysis fails
 *  with SM_E_INFEASIBLE (error code posture_bound) if the posture reached
 *  passes the posture bound: a segment (the angle between a vertebra and
 *  the body below it) more than @p max_rad from its prescribed angle, or
 *  a vertebra more than @p max_rad × 11.2 / 7.2 from its prescribed
 *  rotation relative to the pelvis (finite, 0 … 11.2° = 0.19548 rad;
 *  default 7.2° = 0.12566 rad, so 11.2° relative to the pelvis;
 *  docs/model.md §8). 0 never releases: every shortfall is then
 *  SM_E_INFEASIBLE. */
SM_API sm_status sm_solver_set_rotation_tolerance(sm_solver *solver,
                                                  double max_rad);

/** Runs the analysis of @p lc.
 *  @param solver the solver; its workspace is reused, its options read.
 *  @param lc Borrowed for the call only.
 *  @param out receives the result on SM_OK (NULL otherwise); free with
 *         sm_result_free(). On SM_E_INFEASIBLE or SM_E_NOCONVERGE the
 *         message names the level and the numbers, and the solver stays
 *         reusable. */
SM_API sm_status sm_solve(sm_solver *solver, const sm_loadcase *lc,
                          sm_result **out);
/** @} */

/* ------------------------------------------------------------------------ */
/** @name Parameters by id (1.1)
 *  A parameter read and set by its sm_param id, so that a program (the
 *  `spinemech` tool, the Python package) can offer every parameter of the
 *  table without a line of its own per parameter: a parameter added to the
 *  library reaches them as one row of lib/params.c. Added in 1.1.
 *  @{ */

/** Which definition struct holds a parameter (sm_param_holder()). */
typedef enum sm_param_holder_kind {
    SM_PARAM_IN_NONE = 0,    /**< no definition field (SM_PARAM_EMG) */
    SM_PARAM_IN_SOLVER = 1,  /**< a field of sm_solver_def */
    SM_PARAM_IN_LOADCASE = 2 /**< a field of sm_loadcase_def */
} sm_param_holder_kind;

/** The short name of @p param, its field without the unit ("max_stress",
 *  "hand_distance"; "trunk_alone" for SM_PARAM_TRUNK_ALONE), the name the
 *  tool and the Python package derive their option names from. Static
 *  storage; NULL for an unknown parameter. */
SM_API const char *sm_param_key(sm_param param);
/** The parameter whose sm_param_key() is @p key (exact, case-sensitive).
 *  SM_E_INVALID (nothing written) for NULL or a key no parameter has.
 *  @param key the short name. @param out receives the parameter. */
SM_API sm_status sm_param_from_key(const char *key, sm_param *out);
/** Which definition holds @p param: SM_PARAM_IN_SOLVER,
 *  SM_PARAM_IN_LOADCASE, or SM_PARAM_IN_NONE (also for an unknown one). */
SM_API sm_param_holder_kind sm_param_holder(sm_param param);
/** The first definition version (SM_SOLVER_DEF_VERSION or
 *  SM_LOADCASE_DEF_VERSION numbering) that has @p param's field; 0 for a
 *  parameter without a field or an unknown one. */
SM_API int sm_param_since_version(sm_param param);

/** Sets the field of @p param in @p def to @p value (SI units; a whole
 *  number for an integer parameter), checked against its bounds first.
 *  SM_E_INVALID (nothing written) for a NULL @p def, a parameter the
 *  solver definition does not hold, a field beyond def->version, or a
 *  value sm_param_check() refuses. The other fields are not checked: that
 *  is sm_solver_set_def()'s, all at once.
 *  @param def the definition (sm_solver_def_init()).
 *  @param param a parameter with sm_param_holder() SM_PARAM_IN_SOLVER.
 *  @param value the value, SI units. */
SM_API sm_status sm_solver_def_set_param(sm_solver_def *def, sm_param param,
                                         double value);
/** Reads the field of @p param of @p def (an integer field as a double).
 *  SM_E_INVALID as sm_solver_def_set_param() (nothing written).
 *  @param def the definition (not modified).
 *  @param param a parameter held by the solver definition.
 *  @param value receives the value, SI units. */
SM_API sm_status sm_solver_def_get_param(const sm_solver_def *def,
                                         sm_param param, double *value);
/** Sets the field of @p param in @p def, as sm_solver_def_set_param().
 *  What the field means follows from the other fields, which are left as
 *  they are except for one rule: a hand distance selects SM_HAND_DISTANCE,
 *  a hand position's coordinate SM_HAND_POSITION (def->hand_rule). A
 *  rotation sets its field only: which rotations are given is
 *  def->posture_given, the caller's (sm_posture_resolve()).
 *  @param def the definition (sm_loadcase_def_init()).
 *  @param param a parameter with sm_param_holder() SM_PARAM_IN_LOADCASE.
 *  @param value the value, SI units. */
SM_API sm_status sm_loadcase_def_set_param(sm_loadcase_def *def,
                                           sm_param param, double value);
/** Reads the field of @p param of @p def, as sm_solver_def_get_param().
 *  @param def the definition (not modified).
 *  @param param a parameter held by the load-case definition.
 *  @param value receives the value, SI units. */
SM_API sm_status sm_loadcase_def_get_param(const sm_loadcase_def *def,
                                           sm_param param, double *value);
/** Sets one parameter of a solver, all or nothing: its definition at the
 *  library's version with that field changed, through sm_solver_set_def()
 *  (whose message the solver keeps on failure). For a binding that cannot
 *  lay out a newer sm_solver_def than it was written for.
 *  @param solver the solver.
 *  @param param a parameter held by the solver definition.
 *  @param value the value, SI units. */
SM_API sm_status sm_solver_set_param(sm_solver *solver, sm_param param,
                                     double value);
/** One parameter of a solver's options. SM_E_INVALID for a NULL pointer
 *  or a parameter the solver definition does not hold; as a const getter
 *  it sets no message.
 *  @param solver the solver (not modified).
 *  @param param a parameter held by the solver definition.
 *  @param value receives the value, SI units. */
SM_API sm_status sm_solver_get_param(const sm_solver *solver, sm_param param,
                                     double *value);
/** Sets one parameter of a load case, as sm_solver_set_param() through
 *  sm_loadcase_set_def(). A rotation keeps the other two as the load case
 *  holds them: SM_PARAM_PELVIS and SM_PARAM_LUMBAR change one part and keep
 *  the other, SM_PARAM_TRUNK and SM_PARAM_TRUNK_ALONE set the trunk alone
 *  (the lumbopelvic rhythm, as sm_loadcase_set_trunk_flexion()).
 *  @param lc the load case.
 *  @param param a parameter held by the load-case definition.
 *  @param value the value, SI units. */
SM_API sm_status sm_loadcase_set_param(sm_loadcase *lc, sm_param param,
                                       double value);
/** One parameter of a load case (the posture as pelvis and lumbar, their
 *  sum as the trunk). SM_E_INVALID as sm_solver_get_param().
 *  @param lc the load case (not modified).
 *  @param param a parameter held by the load-case definition.
 *  @param value receives the value, SI units. */
SM_API sm_status sm_loadcase_get_param(const sm_loadcase *lc, sm_param param,
                                       double *value);
/** @} */

/* ------------------------------------------------------------------------ */
/** @name Model files
 *  A spine and a muscle set together, as a JSON document in the format of
 *  docs/model-format.md (SI units, named in every key: "x_m", "pcsa_m2").
 *  Written then read back, a model gives bit-identical analyses. No handle
 *  exists before a model is read, so these functions report their detailed
 *  message into a caller's buffer: @p errbuf (may be NULL) receives at most
 *  @p errlen bytes, always NUL-terminated, naming the field path and, for a
 *  syntax error, the line and column ("muscles.fascicles[3].pcsa_m2: must be
 *  > 0, got -1"). On failure every out-parameter is set to NULL.
 *  @{ */

/** Reads a model from JSON text (at most 4 MiB).
 *  @param text NUL-terminated JSON; borrowed for the call only.
 *  @param spine receives the spine; free with sm_spine_free().
 *  @param muscles receives the muscle set; free with sm_muscles_free().
 *  @param errbuf receives the message on failure; may be NULL.
 *  @param errlen size of @p errbuf in bytes.
 *  @return SM_OK, SM_E_INVALID (NULL argument), SM_E_PARSE (not JSON, a
 *          field missing, of the wrong type or out of range, an array too
 *          long) or SM_E_NOMEM. */
SM_API sm_status sm_model_from_json(const char *text, sm_spine **spine,
                                    sm_muscles **muscles, char *errbuf,
                                    size_t errlen);
/** Reads a model file (at most 4 MiB) written by sm_model_save() or by
 *  hand. Parameters and results as sm_model_from_json(); in addition
 *  SM_E_IO when the file cannot be opened or read. The message starts with
 *  the path. */
SM_API sm_status sm_model_load(const char *path, sm_spine **spine,
                               sm_muscles **muscles, char *errbuf,
                               size_t errlen);
/** Writes a spine and a muscle set as JSON text.
 *  @param spine not modified. @param muscles not modified.
 *  @param out receives the NUL-terminated text; free with
 *         sm_model_json_free().
 *  @param errbuf receives the message on failure; may be NULL.
 *  @param errlen size of @p errbuf in bytes.
 *  @return SM_OK, SM_E_INVALID (NULL argument, a value not finite) or
 *          SM_E_NOMEM. */
SM_API sm_status sm_model_to_json(const sm_spine *spine,
                                  const sm_muscles *muscles, char **out,
                                  char *errbuf, size_t errlen);
/** Releases text returned by sm_model_to_json(). NULL is a no-op. */
SM_API void sm_model_json_free(char *text);
/** Writes a model file, atomically: the text goes to a temporary file in
 *  the same directory ("PATH.PID.N.tmp"), flushed to the disk (fsync),
 *  then renamed over @p path and the directory flushed, so a failed save
 *  (disk full, file size limit) leaves an existing file unchanged and no
 *  temporary behind, and a crash after success keeps the new text. A save
 *  never destroys: a symbolic link is written through (the file it names
 *  gets the text, in that file's directory; the link stays a link); a path
 *  that is neither a regular file nor new (a FIFO, a device, a directory,
 *  a link to one of those, a dangling link) is refused with SM_E_IO and
 *  left as it was; an existing file keeps its permission bits (a new one
 *  gets 0666 less the umask). Parameters as sm_model_to_json(); in
 *  addition SM_E_IO when the file cannot be written, the message naming
 *  the path that failed (the temporary file when that cannot be made or
 *  written) and the system's reason. */
SM_API sm_status sm_model_save(const char *path, const sm_spine *spine,
                               const sm_muscles *muscles, char *errbuf,
                               size_t errlen);
/** @} */

/* ------------------------------------------------------------------------ */
/** @name Result
 *  @{ */

/** Loads in one disc, in its local frame at mid-height. */
typedef struct sm_disc_load {
    double compression_n; /**< axial compression, N (positive compressive) */
    double shear_n;       /**< anterior-posterior shear, N (anterior +) */
    double moment_nm;     /**< sagittal moment the motion segment carries
                               passively, N·m (flexion +); the net external
                               moment is sm_result_external_moment() */
} sm_disc_load;

/** Force of one fascicle (one side). */
typedef struct sm_muscle_force {
    const char *name;      /**< "LGPT", "MF-L3", …; owned by the result */
    const char *insertion; /**< "thorax", "L1" … "L5"; owned by the result */
    double force_n;        /**< total = active + passive, N */
    double active_n;       /**< active part, N */
    double passive_n;      /**< passive part from the force-length law, N */
    double length_m;       /**< deformed path length, m */
    int at_lower_bound;    /**< 1 when the force equals its passive bound */
} sm_muscle_force;

/** @name Result records that grow
 *  sm_disc_load and sm_muscle_force keep their 1.0 shape for ever (a
 *  library never writes a larger struct into an older program's). A
 *  quantity added later comes as a new code at the end of these
 *  enumerations, read one number at a time.
 *  @{ */
/** A number of a disc's loads (sm_result_disc_value()). New codes are only
 *  ever added at the end. */
typedef enum sm_disc_quantity {
    SM_DISC_COMPRESSION = 0, /**< sm_disc_load::compression_n, N */
    SM_DISC_SHEAR = 1,       /**< sm_disc_load::shear_n, N */
    SM_DISC_MOMENT = 2       /**< sm_disc_load::moment_nm, N·m */
} sm_disc_quantity;
/** A number of a fascicle's force (sm_result_muscle_value()). New codes are
 *  only ever added at the end. */
typedef enum sm_muscle_quantity {
    SM_MUSCLE_FORCE = 0,         /**< sm_muscle_force::force_n, N */
    SM_MUSCLE_ACTIVE = 1,        /**< sm_muscle_force::active_n, N */
    SM_MUSCLE_PASSIVE = 2,       /**< sm_muscle_force::passive_n, N */
    SM_MUSCLE_LENGTH = 3,        /**< sm_muscle_force::length_m, m */
    SM_MUSCLE_AT_LOWER_BOUND = 4 /**< sm_muscle_force::at_lower_bound, 0 or 1 */
} sm_muscle_quantity;
/** One number of the loads at @p level (what sm_result_disc() gives, by
 *  code). SM_E_INVALID for an invalid level, an unknown code (one this
 *  library is older than) or a NULL pointer. */
SM_API sm_status sm_result_disc_value(const sm_result *result, sm_level level,
                                      sm_disc_quantity quantity,
                                      double *value);
/** One number of the force of fascicle @p index (what sm_result_muscle()
 *  gives, by code). SM_E_INVALID for an index out of range, an unknown code
 *  or a NULL pointer. */
SM_API sm_status sm_result_muscle_value(const sm_result *result, int index,
                                        sm_muscle_quantity quantity,
                                        double *value);
/** @} */

/** Contact force of a wrapping global muscle on a vertebra (one side). */
typedef struct sm_wrap_contact {
    const char *muscle; /**< "ICPT" or "LGPT"; owned by the result */
    const char *level;  /**< "T12", "L1" … "L5"; owned by the result */
    double fx_n;        /**< global anterior component, N */
    double fz_n;        /**< global superior component, N */
} sm_wrap_contact;

/** Pose of one body in the deformed configuration. */
typedef struct sm_pose {
    double x_m;       /**< node position, anterior, m */
    double z_m;       /**< node position, superior, m */
    double theta_rad; /**< rotation from the upright reference, flexion + */
    double dx_m;      /**< translation from the reference, anterior, m */
    double dz_m;      /**< translation from the reference, superior, m */
} sm_pose;

/** Releases a result. NULL is a no-op. */
SM_API void sm_result_free(sm_result *result);
/** Method that produced the result. */
SM_API sm_method sm_result_method(const sm_result *result);
/** Cut level of a single-level result; SM_E_INVALID for a KD result. */
SM_API sm_status sm_result_cut(const sm_result *result, sm_level *cut);
/** Number of KD iterations taken: of the run that answered, which for a
 *  task answered in load steps after a refusal (docs/model.md §8) is the
 *  last step's. */
SM_API int sm_result_iterations(const sm_result *result);
/** 1 when the KD iteration met its tolerances. */
SM_API int sm_result_converged(const sm_result *result);
/** Largest residual moment (N·m) and force (N) over all levels of the KD
 *  equilibrium; either pointer may be NULL. */
SM_API sm_status sm_result_residual(const sm_result *result,
                                    double *moment_nm, double *force_n);
/** Disc loads at @p level. For a single-level result these are the KD loads
 *  except at the cut, where they are the comparator's. */
SM_API sm_status sm_result_disc(const sm_result *result, sm_level level,
                                sm_disc_load *out);
/** Number of fascicle entries (per side) in the result. */
SM_API int sm_result_muscle_count(const sm_result *result);
/** Force of fascicle @p index (same order as sm_muscles_name()). For a
 *  single-level result, fascicles not crossing the cut have force 0. */
SM_API sm_status sm_result_muscle(const sm_result *result, int index,
                                  sm_muscle_force *out);
/** Number of active wrap contacts. */
SM_API int sm_result_wrap_count(const sm_result *result);
/** Wrap contact @p index. */
SM_API sm_status sm_result_wrap_contact(const sm_result *result, int index,
                                        sm_wrap_contact *out);
/** Deformed pose of @p body. */
SM_API sm_status sm_result_pose(const sm_result *result, sm_body body,
                                sm_pose *out);
/** Index of equilibrium violation (%) at @p level for a single-level result
 *  (0 at the cut): the moment error relative to the level's external
 *  moment. SM_E_INVALID for a KD result, and at a level whose external
 *  moment is zero (no gravity and no hand load above it), where the index
 *  is undefined: no getter ever returns SM_OK with a value that is not
 *  finite. */
SM_API sm_status sm_result_iev(const sm_result *result, sm_level level,
                               double *percent);
/** Relative compression error (%) at @p level between the cut's forces and
 *  a single-level analysis cut at @p level itself (SLFBD results only).
 *  SM_E_INVALID where that level's own compression is zero (the error is
 *  undefined there). */
SM_API sm_status sm_result_compression_error(const sm_result *result,
                                             sm_level level, double *percent);
/** EMG gain (Pa) of an EMG-assisted result; SM_E_INVALID otherwise. */
SM_API sm_status sm_result_gain(const sm_result *result, double *pa);
/** Wall time of the analysis in the library, seconds. */
SM_API double sm_result_time(const sm_result *result);
/** Residual of the KD equilibrium at one body: the moment still acting at
 *  its prescribed rotation (N·m) and the larger of its two translational
 *  residuals (N), after the final FE solve; S1 is the fixed support and
 *  reports its reaction. Either pointer may be NULL. */
SM_API sm_status sm_result_level_residual(const sm_result *result,
                                          sm_body body, double *moment_nm,
                                          double *force_n);
/** Rotation of @p body minus its prescribed rotation (rad): non-zero only
 *  for a vertebra the KD iteration released (see
 *  sm_solver_set_rotation_tolerance()); 0 for every other body. */
SM_API sm_status sm_result_rotation_deviation(const sm_result *result,
                                              sm_body body, double *rad);
/** Horizontal distance (m) of the hand load's line of action anterior of
 *  the L5-S1 disc centre (the mid-point of its two disc points) in the
 *  final configuration, whichever rule placed the hands: the distance
 *  given with sm_loadcase_set_hand_distance() (reached within 1e-7 m), or
 *  where the default rule or sm_loadcase_set_hand_position() put them.
 *  Reported also when the hand load is 0 (where the hands are). */
SM_API sm_status sm_result_hand_distance(const sm_result *result,
                                         double *metres);
/** Net external moment at @p level (N·m, flexion positive): the moment
 *  about the disc centre, in the final configuration, of every external
 *  load above the disc, i.e. the upper-body gravity on the bodies above it
 *  and the hand load (what 3DSSPP and NIOSH users call the L5/S1 moment at
 *  SM_LEVEL_L5_S1). Muscles, wrap contacts and the passive disc moment are
 *  not part of it; sm_disc_load::moment_nm is the passive segment moment
 *  (the paper's Table 2), the share of this moment the disc itself
 *  carries. The same for every method. */
SM_API sm_status sm_result_external_moment(const sm_result *result,
                                           sm_level level,
                                           double *moment_nm);
/** @} */

/* ------------------------------------------------------------------------ */
/** @name Risk limits
 *  Published tolerance limits of the lumbar spine, held once in the library
 *  as data with their sources (lib/limits.c), so that every output compares
 *  a disc's load with the same numbers. The compression limits were set for
 *  the L5-S1 disc and the shear limits for the lower lumbar discs; the
 *  fraction of a limit is reported at every disc for comparison, and is a
 *  screening figure, not a prediction of injury.
 *  @{ */

/** The published limits, in the order of every list of them. */
typedef enum sm_limit {
    SM_LIMIT_COMPRESSION_ACTION = 0,  /**< NIOSH action limit, 3400 N */
    SM_LIMIT_COMPRESSION_MAXIMUM = 1, /**< NIOSH maximum permissible limit,
                                           6400 N */
    SM_LIMIT_SHEAR_FREQUENT = 2,      /**< shear, frequent loading
                                           (100 ... 1000 times a day), 700 N */
    SM_LIMIT_SHEAR_OCCASIONAL = 3     /**< shear, occasional loading (under
                                           100 times a day), 1000 N */
} sm_limit;
/** Number of published limits. */
#define SM_LIMIT_COUNT 4

/** The disc load a limit applies to. */
typedef enum sm_limit_load {
    SM_LIMIT_LOAD_COMPRESSION = 0, /**< sm_disc_load::compression_n */
    SM_LIMIT_LOAD_SHEAR = 1        /**< absolute value of sm_disc_load::shear_n */
} sm_limit_load;

/** One published limit. The strings have static storage. */
typedef struct sm_risk_limit {
    const char *name;    /**< key used in outputs, e.g.
                              "compression_action_limit" */
    sm_limit_load load;  /**< compression or shear */
    double limit_n;      /**< the limit, N */
    const char *source;  /**< the publication it comes from */
} sm_risk_limit;

/** Reads one published limit. SM_E_INVALID for an unknown @p limit or a
 *  NULL @p out. */
SM_API sm_status sm_risk_limit_get(sm_limit limit, sm_risk_limit *out);
/** A disc load as a fraction of a limit: compression_n / limit for the
 *  compression limits (negative under tension), |shear_n| / limit for the
 *  shear limits; 1 means the load equals the limit. SM_E_INVALID for an
 *  unknown @p limit or a NULL pointer. */
SM_API sm_status sm_risk_fraction(const sm_disc_load *load, sm_limit limit,
                                  double *fraction);
/** @} */

/* ------------------------------------------------------------------------ */
/** @name NIOSH lifting equation
 *  The Revised NIOSH Lifting Equation (Waters, Putz-Anderson, Garg, Fine
 *  1993, Ergonomics 36:749-776; NIOSH Applications Manual for the Revised
 *  NIOSH Lifting Equation, DHHS (NIOSH) Publication No. 94-110, 1994,
 *  revised 9/2021): the recommended weight limit
 *  RWL = LC x HM x VM x DM x AM x FM x CM of a two-handed lift and the
 *  lifting index LI = load / RWL, in metric (cm, kg) or US customary (in,
 *  lb) units, with the manual's frequency (Table 5) and coupling (Table 7)
 *  multipliers and its rules outside the equation's domain (a multiplier
 *  set to 0 or a variable set to its limit), each reported by a flag.
 *  Independent of the spine model: no handle, no allocation; the detailed
 *  message goes to a caller's buffer as for sm_model_from_json(). The
 *  tables, rules and their pages are in docs/guide.md ("NIOSH lifting
 *  equation") and lib/niosh.c.
 *  @{ */

/** Version of ::sm_niosh_input this header describes. */
#define SM_NIOSH_INPUT_VERSION 1

/** Unit system of the inputs and of the RWL. */
typedef enum sm_niosh_units {
    SM_NIOSH_METRIC = 0, /**< cm and kg; load constant 23 kg */
    SM_NIOSH_US = 1      /**< inches and pounds; load constant 51 lb */
} sm_niosh_units;

/** Lifting duration category of the frequency multiplier (manual section
 *  1.3.5.2): continuous lifting of at most 1 h followed by a recovery
 *  time of at least 1.0 times the work time; more than 1 h and at most 2 h
 *  followed by a recovery of at least 0.3 times the work time; more than
 *  2 h and at most 8 h. The equation gives no limit beyond 8 hours. */
typedef enum sm_niosh_duration {
    SM_NIOSH_DURATION_1H = 0, /**< short: at most 1 hour */
    SM_NIOSH_DURATION_2H = 1, /**< moderate: over 1 and at most 2 hours */
    SM_NIOSH_DURATION_8H = 2  /**< long: over 2 and at most 8 hours */
} sm_niosh_duration;

/** Hand-to-object coupling (manual Table 6). */
typedef enum sm_niosh_coupling {
    SM_NIOSH_COUPLING_GOOD = 0, /**< optimal handles or cut-outs */
    SM_NIOSH_COUPLING_FAIR = 1, /**< less than optimal, fingers at 90 deg */
    SM_NIOSH_COUPLING_POOR = 2  /**< less than optimal, or bulky */
} sm_niosh_coupling;

/** How the four continuous multipliers are evaluated. */
typedef enum sm_niosh_rounding {
    /** HM, VM, DM, AM from their formulas at full precision, FM by linear
     *  interpolation in Table 5: what the manual asks for ("Each
     *  multiplier should be computed from the appropriate formula", p. 7).
     *  The default. */
    SM_NIOSH_FORMULA = 0,
    /** As the manual's worked examples do (p. 29): each multiplier rounded
     *  to two decimals (half away from zero), taken from Tables 1 to 4
     *  where they print another value (H = 22 and 23 in, D = 130 cm), and
     *  the RWL the product of the rounded multipliers. Reproduces the
     *  printed worksheets; differs from SM_NIOSH_FORMULA by up to ~2 %. */
    SM_NIOSH_WORKSHEET = 1
} sm_niosh_rounding;

/** One lift. Fill with sm_niosh_input_init() first (it sets the version
 *  and the defaults), then set the task's values. Lengths in cm or
 *  inches, the load in kg or lb, by @ref units. */
typedef struct sm_niosh_input {
    int version;                /**< SM_NIOSH_INPUT_VERSION */
    sm_niosh_units units;       /**< default SM_NIOSH_METRIC */
    sm_niosh_rounding rounding; /**< default SM_NIOSH_FORMULA */
    double load;                /**< object weight (kg or lb), >= 0 */
    double h;       /**< horizontal location at the origin (cm or in), >= 0:
                         mid-point between the inner ankle bones to the
                         point below the mid-point of the hand grasps */
    double v;       /**< vertical location of the hands at the origin, above
                         the floor (cm or in), >= 0 */
    double d;       /**< vertical travel distance (cm or in), >= 0 */
    double a_deg;   /**< asymmetry angle at the origin (deg), 0 ... 360 */
    double frequency; /**< lifts per minute, averaged over 15 min, >= 0 */
    sm_niosh_duration duration; /**< default SM_NIOSH_DURATION_1H */
    sm_niosh_coupling coupling; /**< default SM_NIOSH_COUPLING_GOOD */
    /** 1: significant control at the destination (manual p. 21): the RWL
     *  is computed there too, from @p h_dest, @p v_dest, @p a_dest,
     *  and the lower RWL governs the LI. Default 0. */
    int destination;
    double h_dest;     /**< horizontal location at the destination */
    double v_dest;     /**< vertical location at the destination */
    double a_dest_deg; /**< asymmetry angle at the destination (deg) */
} sm_niosh_input;

/** Why a multiplier was set by a rule rather than by its formula (bits of
 *  sm_niosh_point::flags; manual sections 1.3.1-1.3.5). */
typedef enum sm_niosh_flag {
    SM_NIOSH_H_BELOW_MIN = 1 << 0, /**< H < 25 cm (10 in): H set to it, HM 1 */
    SM_NIOSH_H_ABOVE_MAX = 1 << 1, /**< H > 63 cm (25 in): HM 0 */
    SM_NIOSH_V_ABOVE_MAX = 1 << 2, /**< V > 175 cm (70 in): VM 0 */
    SM_NIOSH_D_BELOW_MIN = 1 << 3, /**< D < 25 cm (10 in): D set to it */
    SM_NIOSH_D_ABOVE_MAX = 1 << 4, /**< D > 175 cm (70 in): DM 0 */
    SM_NIOSH_A_ABOVE_MAX = 1 << 5, /**< A > 135 deg: AM 0 */
    SM_NIOSH_F_BELOW_MIN = 1 << 6, /**< F < 0.2 lifts/min: F set to 0.2 */
    SM_NIOSH_F_ABOVE_MAX = 1 << 7  /**< F beyond Table 5 for this duration
                                        and V: FM 0 */
} sm_niosh_flag;
/** Number of sm_niosh_flag bits. */
#define SM_NIOSH_FLAG_COUNT 8

/** The equation at one end of the lift. */
typedef struct sm_niosh_point {
    double hm; /**< horizontal multiplier HM */
    double vm; /**< vertical multiplier VM */
    double dm; /**< distance multiplier DM */
    double am; /**< asymmetric multiplier AM */
    double fm; /**< frequency multiplier FM (Table 5) */
    double cm; /**< coupling multiplier CM (Table 7) */
    double rwl;      /**< recommended weight limit, kg or lb (LC x ...) */
    int li_defined;  /**< 0 when the RWL is 0 (a multiplier 0): no LI */
    double li;       /**< load / rwl when li_defined, else 0 */
    unsigned flags;  /**< sm_niosh_flag bits that applied */
} sm_niosh_point;

/** The result of sm_niosh_compute(). */
typedef struct sm_niosh_result {
    sm_niosh_point origin;      /**< at the origin */
    int has_destination;        /**< sm_niosh_input::destination */
    sm_niosh_point destination; /**< at the destination (zeroed if not) */
    int governed_by_destination; /**< 1 when the destination's RWL is the
                                      lower one (ties: the origin) */
    double rwl;      /**< the governing (lower) RWL */
    int li_defined;  /**< as sm_niosh_point::li_defined, governing end */
    double li;       /**< load / rwl when li_defined, else 0 */
    unsigned flags;  /**< the flags of both ends together */
} sm_niosh_result;

/** Sets @p in to version SM_NIOSH_INPUT_VERSION and the defaults: metric,
 *  formula, duration 1 h, good coupling, every number 0, no destination.
 *  NULL is a no-op. */
SM_API void sm_niosh_input_init(sm_niosh_input *in);
/** Computes the RWL and LI of @p in into @p out.
 *  @return SM_OK; SM_E_INVALID for a NULL pointer, an unknown version,
 *          unit, rounding, duration or coupling, or a number not finite or
 *          out of range (the message names the field and the range; @p out
 *          is then untouched). A value outside the equation's domain is
 *          not an error: its rule applies and its flag is set.
 *  @param in the task, set up by sm_niosh_input_init() (not modified).
 *  @param out receives the multipliers, RWL and LI of both ends.
 *  @param errbuf receives the message on failure; may be NULL.
 *  @param errlen size of @p errbuf in bytes. */
SM_API sm_status sm_niosh_compute(const sm_niosh_input *in,
                                  sm_niosh_result *out, char *errbuf,
                                  size_t errlen);
/** Name of one flag ("h_above_max", ...) for outputs; NULL if @p flag is
 *  not exactly one sm_niosh_flag bit. Static storage. */
SM_API const char *sm_niosh_flag_name(sm_niosh_flag flag);
/** The rule of one flag in words, with the manual's page, e.g. "H above
 *  63 cm (25 in): HM = 0 (Applications Manual p. 8)"; NULL if @p flag is
 *  not exactly one bit. Static storage. */
SM_API const char *sm_niosh_flag_text(sm_niosh_flag flag);
/** Frequency multiplier of Table 5 for @p frequency lifts/min (0.2 used
 *  below 0.2; linear interpolation between rows; 0 beyond the column's
 *  last non-zero row), the duration and whether the origin's V is at or
 *  above 75 cm (30 in). SM_E_INVALID for a NULL @p fm, an unknown duration
 *  or a frequency not finite or negative. */
SM_API sm_status sm_niosh_frequency_multiplier(double frequency,
                                               sm_niosh_duration duration,
                                               int v_at_or_above_75cm,
                                               double *fm);
/** @} */

/* ------------------------------------------------------------------------ */
/** @name Answers an ergonomist reads: posture departure, strength demand,
 *  failure codes
 *  What a result says beyond the loads (how far the posture had to adapt,
 *  how much of the muscles' capacity the task used), and what a failed
 *  sm_solve() says in a form a program can act on (docs/model.md,
 *  "Strength demand"; docs/cli.md, "Errors a program can act on").
 *  @{ */

/** The largest departure of a vertebra from its prescribed rotation: of
 *  the deviations sm_result_rotation_deviation() reports (non-zero only for
 *  a vertebra the KD iteration released), the one of largest magnitude.
 *  @param result the result (not modified).
 *  @param rad receives that deviation (rad, signed, flexion +; 0 when no
 *         vertebra departs); may be NULL.
 *  @param body receives the body it belongs to, or SM_BODY_S1 (the fixed
 *         sacrum, whose rotation is always the prescribed one) when no
 *         vertebra departs; may be NULL.
 *  @return SM_OK, or SM_E_INVALID for a NULL @p result. */
SM_API sm_status sm_result_posture_departure(const sm_result *result,
                                             double *rad, sm_body *body);

/** Strength demand at one level: the moment the fascicles inserted on
 *  @p body give about its node in the KD solution, over the largest moment
 *  they could give in that direction within their bounds (passive force to
 *  passive force plus the maximum active stress times the PCSA), the same
 *  measure as the percentage of a "required moment exceeds the capacity"
 *  refusal. 0 … 1 for an answered task; 1 where the fascicles sit at their
 *  capacity (a vertebra released for lack of a moment its fascicles give;
 *  one released for a way none of them gives reads their passive share);
 *  0 at a body without fascicles and at
 *  S1. From the KD solution for every method (docs/model.md, "Strength
 *  demand").
 *  @return SM_OK, or SM_E_INVALID for a NULL pointer or an invalid body. */
SM_API sm_status sm_result_level_strength_demand(const sm_result *result,
                                                 sm_body body,
                                                 double *fraction);

/** The largest strength demand over the levels L5 … T12
 *  (sm_result_level_strength_demand()) and where.
 *  @param result a result of sm_solve().
 *  @param fraction receives it (0 … 1); may be NULL.
 *  @param body receives its body (the lowest of equal ones), or SM_BODY_S1
 *         when every level's demand is 0; may be NULL.
 *  @return SM_OK, or SM_E_INVALID for a NULL @p result. */
SM_API sm_status sm_result_strength_demand(const sm_result *result,
                                           double *fraction, sm_body *body);

/** Stable machine-readable kinds of failure (the `error_code` of the tool's
 *  and the Python package's outputs, sm_failure_code_name()). A finer cut
 *  of ::sm_status: SM_E_INFEASIBLE is SM_FAILURE_BEYOND_STRENGTH or
 *  SM_FAILURE_POSTURE_BOUND. New codes are only ever added at the end. */
typedef enum sm_failure_code {
    SM_FAILURE_NONE = 0,            /**< "none": no failure */
    SM_FAILURE_INVALID_INPUT = 1,   /**< "invalid_input": SM_E_INVALID */
    SM_FAILURE_OUT_OF_MEMORY = 2,   /**< "out_of_memory": SM_E_NOMEM */
    SM_FAILURE_BEYOND_STRENGTH = 3, /**< "beyond_strength": a level needs
                                         more moment than its muscles can
                                         give, and the posture cannot adapt
                                         to make up for it */
    SM_FAILURE_POSTURE_BOUND = 4,   /**< "posture_bound": the muscles of a
                                         level reach their capacity and the
                                         spine would have to depart from the
                                         prescribed posture beyond the
                                         posture bound to carry the rest (a
                                         segment beyond the rotation
                                         tolerance, or a vertebra beyond
                                         11.2 / 7.2 of it relative to the
                                         pelvis;
                                         sm_solver_set_rotation_tolerance) */
    SM_FAILURE_NO_CONVERGENCE = 5,  /**< "no_convergence": SM_E_NOCONVERGE */
    SM_FAILURE_IO = 6,              /**< "io_error": SM_E_IO */
    SM_FAILURE_PARSE = 7,           /**< "parse_error": SM_E_PARSE */
    SM_FAILURE_BACKEND = 8          /**< "backend_failure": SM_E_BACKEND */
} sm_failure_code;
/** Number of failure codes. */
#define SM_FAILURE_CODE_COUNT 9

/** "none", "invalid_input", "out_of_memory", "beyond_strength",
 *  "posture_bound", "no_convergence", "io_error", "parse_error",
 *  "backend_failure"; NULL for an unknown code. Static storage. */
SM_API const char *sm_failure_code_name(sm_failure_code code);
/** The failure code a status stands for where nothing finer is known:
 *  SM_E_INFEASIBLE gives SM_FAILURE_BEYOND_STRENGTH, SM_OK gives
 *  SM_FAILURE_NONE, an unknown status SM_FAILURE_INVALID_INPUT. */
SM_API sm_failure_code sm_failure_code_of_status(sm_status status);

/** The kind of the latest failure of @p solver: set by every call on it
 *  that fails (sm_solve() and the option setters), SM_FAILURE_NONE after a
 *  call that succeeded. SM_FAILURE_INVALID_INPUT for a NULL @p solver. */
SM_API sm_failure_code sm_solver_failure_code(const sm_solver *solver);
/** The plain reason of the latest refusal of sm_solve() (beyond_strength,
 *  posture_bound, no_convergence), for an ergonomist: "the load needs
 *  126 % of the back muscles' capacity at L5; the lift is beyond this
 *  subject's strength in this posture". sm_solver_errmsg() begins with it,
 *  then gives the net external moment and the technical detail. "" when
 *  there is none. Valid until the next call on the solver. */
SM_API const char *sm_solver_failure_reason(const sm_solver *solver);
/** Where the latest refusal of sm_solve() happened (beyond_strength,
 *  posture_bound): the body whose fascicles lacked moment and the demand
 *  there, the moment required over the capacity in that direction (> 1,
 *  e.g. 1.26; +infinity when no fascicle inserted there gives that
 *  direction). Either pointer may be NULL.
 *  @return SM_OK, or SM_E_INVALID when the latest failure names no level
 *          (or @p solver is NULL). */
SM_API sm_status sm_solver_failure_level(const sm_solver *solver,
                                         sm_body *body, double *demand);
/** The net external moment at L5-S1 (N m, flexion +; as
 *  sm_result_external_moment()) of the task the latest sm_solve() failed
 *  on, in the task's prescribed posture (every body at its prescribed
 *  rotation, the passive spine undeformed: a refusal may have turned the
 *  thorax, and the load with it, before it gave up); when a comparator
 *  (SM_METHOD_SLFBD, SM_METHOD_EMG) failed after the KD answered, in the
 *  KD's answer.
 *  @return SM_OK, or SM_E_INVALID when the latest failure was not of an
 *          analysis that started (or @p solver is NULL). */
SM_API sm_status sm_solver_failure_external_moment(const sm_solver *solver,
                                                   double *moment_nm);
/** The strength demand of the latest refusal of sm_solve()
 *  (beyond_strength, posture_bound), always finite: the refused level's
 *  required moment over its capacity that way (> 1, as
 *  sm_solver_failure_level()) where its fascicles give that direction;
 *  where none does (+infinity there), the largest demand of a level in the
 *  state the iteration ended in, the share of their capacity the muscles
 *  that carry the task use (0 … 1; docs/model.md section 9).
 *  @param solver the solver sm_solve() failed on.
 *  @param fraction receives it (1.26 for 126 %); may be NULL.
 *  @param body receives the level it is read at; may be NULL.
 *  @return SM_OK, or SM_E_INVALID when the latest failure names no level
 *          (or @p solver is NULL). */
SM_API sm_status sm_solver_failure_strength_demand(const sm_solver *solver,
                                                   double *fraction,
                                                   sm_body *body);
/** The posture departure a posture_bound refusal of sm_solve() would have
 *  needed: how far the refused level would have had to turn from its
 *  prescribed rotation relative to the pelvis, or the segment below a
 *  vertebra bend from its prescribed angle (rad, flexion +, signed as the
 *  iteration found it, or, where the refusal came before releasing, the
 *  way the level's muscles pull: a level short of flexion turns into
 *  extension, < 0), and the bound it passes (the posture bound of
 *  sm_solver_set_rotation_tolerance(): the tolerance for a segment, also
 *  for a level refused before it was released, whose turn between held
 *  neighbours would bend the segment below it, named, by as much; 11.2 /
 *  7.2 of it for a vertebra relative to the pelvis). The refusal's reason
 *  names which: "turn T12 …" or "bend the T12-L1 segment …"; for a
 *  segment, @p body is the released vertebra of the two that departs
 *  more (the level itself before releasing).
 *  @param solver the solver sm_solve() failed on.
 *  @param departure receives the departure (rad); may be NULL.
 *  @param bound receives the bound (rad, > 0); may be NULL.
 *  @param body receives the level; may be NULL.
 *  @return SM_OK, or SM_E_INVALID when the latest failure was not a
 *          posture_bound refusal with a finite departure (the spine had
 *          no stiffness there), or @p solver is NULL. */
SM_API sm_status sm_solver_failure_posture(const sm_solver *solver,
                                           double *departure, double *bound,
                                           sm_body *body);
/** @} */

/* ------------------------------------------------------------------------ */
/* Batch of analyses (issue 24; lib/batch.c) ------------------------------ */
/** @name Batch of analyses
 *  Many load cases solved by one call into flat arrays the caller
 *  allocates: no result handle per task and no allocation per task on the
 *  KD path. The answers are those of sm_solve() on each task in turn
 *  with the same solver (tests/test_batch.c checks it), warm starts
 *  (sm_solver_set_warm_start()) included: they follow the order given.
 *  sm_solve_batch() writes the fixed sm_batch_out; sm_solve_table() writes
 *  any of the columns of sm_table_column (every number `spinemech batch`
 *  prints, failures' codes and messages), takes per-task options and grows
 *  by new column ids: `spinemech batch` and Python `sweep` solve through it.
 *  @{ */

/** Where sm_solve_batch() writes: row i for task i. Each array is
 *  allocated by the caller with the size given; any array but @p status
 *  may be NULL (not written). Where a task failed (status != SM_OK) its
 *  numbers are NaN and its iterations 0. This struct keeps its shape in
 *  every 1.x release (an older program's is read whole): a new output
 *  comes as a column of sm_solve_table(), not as a field here. */
typedef struct sm_batch_out {
    /** [count]: the status sm_solve() gives the task (SM_E_INVALID for a
     *  definition sm_loadcase_set_def() refuses). */
    sm_status *status;
    /** [count]: KD iterations (sm_result_iterations()). */
    int *iterations;
    /** [count × SM_LEVEL_COUNT], row-major: the disc shear of task i at
     *  level l (sm_level, T12-L1 … L5-S1) at [i * SM_LEVEL_COUNT + l], N
     *  (sm_disc_load::shear_n). */
    double *shear_n;
    /** As shear_n: disc compression, N (sm_disc_load::compression_n). */
    double *compression_n;
    /** As shear_n: disc moment, N m (sm_disc_load::moment_nm). */
    double *moment_nm;
    /** [count × sm_muscles_count()], row-major: fascicle k's force (per
     *  side, N, sm_muscle_force::force_n) of task i at [i * nmuscles + k],
     *  in the muscle set's order. */
    double *muscle_force_n;
} sm_batch_out;

/** Solves @p count tasks with @p solver's options and writes their
 *  answers into @p out.
 *  @param solver the solver; with warm starts on, each task starts from
 *         the one before it (as consecutive sm_solve() calls), and the
 *         solver keeps the warm state of the last one it solved.
 *  @param tasks [count] load-case definitions (sm_loadcase_def_init()
 *         then the fields that differ), all of the version tasks[0].version
 *         says (any of 1 … SM_LOADCASE_DEF_VERSION: an array built against
 *         an older header is read with its own, smaller stride; an unknown
 *         version is SM_E_INVALID); EMG inputs are those of
 *         sm_loadcase_create(), so an SM_METHOD_EMG solver uses its
 *         defaults.
 *  @param count the number of tasks (0: nothing to do).
 *  @param threads 0 or 1: every task on the calling thread, in order (the
 *         default; no thread is made). N > 1: up to N threads, each with
 *         its own solver of the same options (the first one @p solver),
 *         over consecutive slices of the tasks; each slice starts cold, so
 *         with warm starts on the answers agree with the serial ones
 *         within the KD tolerances (bit-identical with warm starts off).
 *  @param out the arrays (sm_batch_out).
 *  @return SM_OK when every task was attempted (each one's status in
 *         out->status); SM_E_INVALID for a NULL solver or out->status,
 *         NULL tasks with count > 0, or threads < 0; SM_E_NOMEM when the
 *         load case or a thread's solver could not be made. A task's
 *         message is not kept: sm_solve() it again to read it. */
SM_API sm_status sm_solve_batch(sm_solver *solver, const sm_loadcase_def *tasks,
                                size_t count, int threads, sm_batch_out *out);

/** What sm_solve_table() can write for each task: one column of doubles
 *  per id, of the width sm_table_column_width() gives (1 unless said).
 *  Codes (status, body, sex …) are written as the double of their enum
 *  value. New ids come at the end, so the call grows without a new one. */
typedef enum sm_table_column {
    /** sm_status of the task (SM_OK: answered). */
    SM_TABLE_STATUS = 0,
    /** sm_table_step: which step refused the task (SM_TABLE_STEP_NONE when
     *  answered). */
    SM_TABLE_FAILED_STEP,
    /** sm_failure_code (sm_solver_failure_code(), else
     *  sm_failure_code_of_status()); SM_FAILURE_NONE when answered. */
    SM_TABLE_FAILURE_CODE,
    /** sm_body of a refusal's level (sm_solver_failure_level()); NaN where
     *  the failure names none, or the task was answered. */
    SM_TABLE_FAILURE_BODY,
    /** The refusal's demand over capacity there (> 1; inf: none); NaN as
     *  SM_TABLE_FAILURE_BODY. */
    SM_TABLE_FAILURE_DEMAND,
    /** N m: sm_solver_failure_external_moment(); NaN where unknown. */
    SM_TABLE_FAILURE_EXTERNAL_MOMENT,
    /** sm_method of the result (sm_result_method()). */
    SM_TABLE_METHOD,
    /** sm_level of a comparator's cut (sm_result_cut()); NaN for KD. */
    SM_TABLE_CUT,
    /** 1 or 0 (sm_result_converged()). */
    SM_TABLE_CONVERGED,
    /** KD iterations (sm_result_iterations()). */
    SM_TABLE_ITERATIONS,
    /** N m and N: sm_result_residual()'s two numbers. */
    SM_TABLE_RESIDUAL_MOMENT,
    SM_TABLE_RESIDUAL_FORCE, /**< see SM_TABLE_RESIDUAL_MOMENT */
    /** rad and sm_body: sm_result_posture_departure(). */
    SM_TABLE_POSTURE_DEPARTURE,
    SM_TABLE_POSTURE_DEPARTURE_BODY, /**< see SM_TABLE_POSTURE_DEPARTURE */
    /** 0 … 1 and sm_body: sm_result_strength_demand(). */
    SM_TABLE_STRENGTH_DEMAND,
    SM_TABLE_STRENGTH_DEMAND_BODY, /**< see SM_TABLE_STRENGTH_DEMAND */
    /** rad: the posture analysed (sm_loadcase_get_posture() after the
     *  posture rule), pelvis, lumbar, trunk. */
    SM_TABLE_PELVIS,
    SM_TABLE_LUMBAR, /**< see SM_TABLE_PELVIS */
    SM_TABLE_TRUNK,  /**< see SM_TABLE_PELVIS */
    /** N: the hand load applied (sm_loadcase_get_hand_load()). */
    SM_TABLE_HAND_LOAD,
    /** m: where the hands were (sm_result_hand_distance()). */
    SM_TABLE_HAND_DISTANCE,
    /** kg, m and sm_sex: the subject analysed (sm_loadcase_get_subject()). */
    SM_TABLE_BODY_MASS,
    SM_TABLE_BODY_HEIGHT, /**< see SM_TABLE_BODY_MASS */
    SM_TABLE_SEX,         /**< see SM_TABLE_BODY_MASS */
    /** Width SM_LEVEL_COUNT (T12-L1 … L5-S1): sm_disc_load::compression_n. */
    SM_TABLE_COMPRESSION,
    /** Width SM_LEVEL_COUNT: sm_disc_load::shear_n. */
    SM_TABLE_SHEAR,
    /** Width SM_LEVEL_COUNT: sm_disc_load::moment_nm. */
    SM_TABLE_DISC_MOMENT,
    /** Width SM_LEVEL_COUNT: sm_result_external_moment(). */
    SM_TABLE_EXTERNAL_MOMENT,
    /** Width SM_LEVEL_COUNT × SM_LIMIT_COUNT: sm_risk_fraction() of level
     *  l and limit k at l * SM_LIMIT_COUNT + k. */
    SM_TABLE_RISK_FRACTION,
    /** Width sm_muscles_count() of the solver's set: each fascicle's force
     *  (sm_muscle_force::force_n), in the set's order. */
    SM_TABLE_MUSCLE_FORCE,
    /** The refusal's strength demand and the sm_body it is read at
     *  (sm_solver_failure_strength_demand(): finite); NaN as
     *  SM_TABLE_FAILURE_BODY. */
    SM_TABLE_FAILURE_STRENGTH_DEMAND,
    SM_TABLE_FAILURE_STRENGTH_DEMAND_BODY, /**< see
                                                SM_TABLE_FAILURE_STRENGTH_DEMAND */
    /** rad: a posture_bound refusal's departure and the bound it passes
     *  (sm_solver_failure_posture()); NaN otherwise. */
    SM_TABLE_FAILURE_POSTURE_DEPARTURE,
    SM_TABLE_FAILURE_POSTURE_BOUND, /**< see SM_TABLE_FAILURE_POSTURE_DEPARTURE */
    SM_TABLE_COLUMN_COUNT /**< the number of ids (not a column) */
} sm_table_column;

/** Which step refused a task (SM_TABLE_FAILED_STEP). */
typedef enum sm_table_step {
    SM_TABLE_STEP_NONE = 0,     /**< answered */
    SM_TABLE_STEP_LOADCASE = 1, /**< sm_loadcase_set_def() refused its task */
    SM_TABLE_STEP_SOLVER = 2,   /**< sm_solver_set_def() refused its options */
    SM_TABLE_STEP_SOLVE = 3     /**< sm_solve() failed (or a result getter) */
} sm_table_step;

/** One column sm_solve_table() writes: @p data holds count × width doubles
 *  (sm_table_column_width()), task i's at [i * width, (i + 1) * width). */
typedef struct sm_table_output {
    sm_table_column column; /**< which column */
    double *data;           /**< [count × width], the caller's */
} sm_table_output;

/** The version of sm_table_def this header declares, what
 *  sm_table_def_init() is given. Version 1: 1.1, the fields up to the
 *  outputs. */
#define SM_TABLE_DEF_VERSION 1

/** The tasks and what to write of them (sm_table_def_init(), then the
 *  fields). A later version adds fields at the end only. */
typedef struct sm_table_def {
    int version; /**< SM_TABLE_DEF_VERSION */
    /** [count] load-case definitions, all of tasks[0].version (as
     *  sm_solve_batch() reads them). */
    const sm_loadcase_def *tasks;
    size_t count; /**< the number of tasks */
    /** NULL: every task with the solver's options as they are; else
     *  [count] solver definitions, all of solver_defs[0].version, task i
     *  solved after sm_solver_set_def(solver, &solver_defs[i]). */
    const sm_solver_def *solver_defs;
    const sm_table_output *outputs; /**< [noutputs] the columns wanted */
    size_t noutputs;                /**< may be 0 */
    /** NULL, or [count × message_size] chars: task i's message at
     *  i * message_size, NUL-terminated and truncated to fit; "" when
     *  answered. */
    char *messages;
    size_t message_size; /**< bytes per message (0: none written) */
    /** 0 or 1: every task on the calling thread in order (the default);
     *  N > 1: as sm_solve_batch()'s threads. */
    int threads;
} sm_table_def;

/** Fills @p def for @p version (1 … SM_TABLE_DEF_VERSION): no tasks, no
 *  outputs, no messages, no threads.
 *  @param def the definition to fill.
 *  @param version the shape the caller was built with.
 *  @return SM_OK, or SM_E_INVALID for NULL or an unknown version. */
SM_API sm_status sm_table_def_init(sm_table_def *def, int version);

/** The doubles per task of @p column with @p solver's muscle set.
 *  @param solver the solver the table will be solved with.
 *  @param column the column id.
 *  @return the width (≥ 1), or 0 for a NULL solver or an unknown id. */
SM_API size_t sm_table_column_width(const sm_solver *solver,
                                    sm_table_column column);

/** The doubles per task of @p column for the muscle set @p muscles, with no
 *  solver: for a caller that lays out its columns before it makes one (the
 *  tool's batch, Python's sweep). The one rule of the widths:
 *  sm_table_column_width() is this of its solver's set, so both always
 *  agree. Since 1.1.
 *  @param muscles the muscle set the table will be solved with (the one
 *         given to sm_solver_create()).
 *  @param column the column id.
 *  @return the width (≥ 1), or 0 for a NULL set or an unknown id. */
SM_API size_t sm_table_column_width_of(const sm_muscles *muscles,
                                       sm_table_column column);

/** Solves @p def's tasks with @p solver and writes the columns it asks
 *  for: the answers of sm_loadcase_set_def(), sm_solver_set_def() (when
 *  solver_defs is given) and sm_solve() on each task in turn with the same
 *  solver and one load case, read with the result's getters, so every
 *  number is that of the one-by-one calls bit for bit (tests/test_batch.c);
 *  with warm starts on (sm_solver_set_warm_start()) each task starts from
 *  the one before it, in the order given. A failed task's numbers are
 *  NaN, its status, step, failure columns and message say why.
 *  @param solver the solver (its options and warm state change as the
 *         one-by-one calls would change them).
 *  @param def the tasks, the columns and messages to write, the threads.
 *  @return SM_OK when every task was attempted (each one's status in its
 *          column); SM_E_INVALID for a NULL argument, an unknown version
 *          or column id, a NULL column array, NULL tasks with count > 0 or
 *          threads < 0 (sm_solver_errmsg() says which); SM_E_NOMEM when a
 *          load case or a thread's solver could not be made. */
SM_API sm_status sm_solve_table(sm_solver *solver, const sm_table_def *def);
/** @} */

/* ------------------------------------------------------------------------ */
/** @name Experimental
 *  What may still change in a 1.x release. The stable API above keeps its
 *  calls, their meaning and the 1.0 ABI for every 1.x release (new fields
 *  and codes only at the end, new functions at a new symbol version).
 *  Two kinds of thing are not held to that:
 *  - calls declared below, only when the program defines
 *    SPINEMECH_EXPERIMENTAL before including this header (as zstd's
 *    ZSTD_STATIC_LINKING_ONLY): they may change or go in any release, so a
 *    program that uses them is built against the exact version it runs on;
 *  - the heuristics behind some stable calls, whose numbers (not whose
 *    calls) may change: the warm start (sm_solver_set_warm_start(): which
 *    analyses start warm and how close they land to a cold start), the
 *    hold of wrap contacts that flicker and the release of a vertebra whose
 *    muscles lack moment (docs/model.md section 8: iteration allowances),
 *    and the lumbopelvic rhythm's points beyond the paper's posture
 *    (sm_loadcase_set_trunk_flexion(), docs/model.md section 7). Each
 *    change of their numbers is in CHANGELOG.md.
 *  @{ */
#ifdef SPINEMECH_EXPERIMENTAL
/* Nothing yet: a call whose shape may still change is declared here
 * (CONTRIBUTING.md, "Adding a public function"). */
#endif
/** @} */

#ifdef __cplusplus
}
#endif

#endif /* SPINEMECH_H */
