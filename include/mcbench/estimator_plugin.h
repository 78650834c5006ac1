/* mcbench estimator plugin ABI, version 2 (plain C99; any compiler, any language with a C FFI).
 *
 * A plugin is a shared library that exports one function, `mcbench_plugin_init` (declare it with
 * MCB_PLUGIN_ENTRY). The host (`mcbench run|trace|serve --plugin-dir DIR`) loads the library,
 * calls the entry point once with its function table and a registrar, and the plugin registers
 * one or more estimators with `host->register_estimator`. Each estimator has a type name (what
 * a job spec's "filter.type" names), a robot, a parameter table and create / step / destroy.
 *
 * Per trial the host calls create() once, step() once per step of the run (step 0 included, with
 * dt_s = 0), then destroy(). What the mcb_create_args point to (the scenario and its arrays,
 * the parameter values, the streams, rail->models, host) stays valid until destroy() of that
 * estimator, so a plugin may keep those pointers; the mcb_create_args struct itself may not. What step() is given is valid during the call. Trials run in parallel on several threads: create/step/destroy
 * must touch only the state create() returned (no globals), and draw randomness only from the
 * host's streams (mcb_create_args::rng, ::init_rng), so that results do not depend on the
 * thread count and every estimator sees common random numbers exactly like the built-ins.
 *
 * Errors: every fallible call returns MCB_OK or MCB_ERROR and, on error, writes a message into
 * the mcb_error it was given. Never let a C++ exception (or a longjmp) cross this ABI. A failed
 * create() or step() fails that trial (counted in the result's failures.errors), not the job;
 * so does a belief whose mean or covariance is not finite or whose covariance is not symmetric.
 *
 * Units and frames: SI (m, s, rad); angles wrapped into [-pi, pi). Planar map frame: the beacon
 * map's; base frame: x forward, y left; camera frame: x forward, y left, heading anticlockwise.
 *
 * Versioning: MCB_PLUGIN_ABI_VERSION changes whenever a struct below changes layout. The host
 * refuses a plugin built for another version, naming both; a plugin should refuse a host whose
 * host->abi_version differs from its own (the C++ helper, estimator_plugin.hpp, does).
 * Version 2 added the simulated laser (mcb_planar_scenario::laser_*, mcb_planar_step::laser_ranges).
 */
#ifndef MCBENCH_ESTIMATOR_PLUGIN_H_
#define MCBENCH_ESTIMATOR_PLUGIN_H_

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define MCB_PLUGIN_ABI_VERSION 2u

#if defined(_WIN32)
#define MCB_PLUGIN_EXPORT __declspec(dllexport)
#else
#define MCB_PLUGIN_EXPORT __attribute__((visibility("default")))
#endif

/* The entry point's name, as the host looks it up with dlsym. */
#define MCB_PLUGIN_ENTRY_NAME "mcbench_plugin_init"

typedef enum mcb_status { MCB_OK = 0, MCB_ERROR = 1 } mcb_status;

/* An error message, NUL-terminated; truncate to fit. */
#define MCB_ERROR_CAPACITY 512
typedef struct mcb_error {
  char message[MCB_ERROR_CAPACITY];
} mcb_error;

typedef enum mcb_robot { MCB_ROBOT_RAIL = 1, MCB_ROBOT_PLANAR = 2 } mcb_robot;

/* ---- Parameters --------------------------------------------------------------------------- */

typedef enum mcb_param_type {
  MCB_PARAM_DOUBLE = 0, /* a number in [min_value, max_value] */
  MCB_PARAM_INT = 1,    /* an integer in [min_value, max_value] */
  MCB_PARAM_BOOL = 2,   /* true / false; passed as 1.0 / 0.0 */
  MCB_PARAM_ENUM = 3    /* one of enum_values; passed as its index (0.0, 1.0, ...) */
} mcb_param_type;

/* One row of an estimator's parameter table. The host validates a spec's filter fields against
 * it (type, range, enum value, unknown names with a "did you mean"), lists it (`mcbench filters`,
 * GET /v1/filters) and sweeps it by dotted path ("filter.<name>") exactly as a built-in's. */
typedef struct mcb_param_def {
  const char* name;          /* [a-z][a-z0-9_]*, unique in the table; "type" is reserved */
  mcb_param_type type;
  double default_value;      /* ENUM: the index of the default; BOOL: 0 or 1 */
  double min_value;          /* DOUBLE, INT: inclusive bounds (finite, min <= default <= max) */
  double max_value;
  const char* unit;          /* e.g. "m", "rad", "m/s"; "" when none */
  const char* doc;           /* one line */
  const char* const* enum_values; /* ENUM: names, NULL-terminated (at least one); else NULL */
} mcb_param_def;

/* ---- Random streams (host side) ------------------------------------------------------------ */

/* A counter-based random stream owned by the host, keyed by (job seed, trial, purpose). Valid
 * from create() until destroy() of the estimator it was given to; use it from that estimator's
 * calls only. */
typedef struct mcb_rng mcb_rng;

/* ---- Rail robot (1-D) ------------------------------------------------------------------------ */

/* Sensors in reading order: sonar1 sonar2 ir1 ir2 ir3 ir4. */
#define MCB_RAIL_SENSOR_COUNT 6

/* What a rail estimator is given per step. */
typedef struct mcb_rail_step {
  uint64_t index;          /* step number from 0 */
  double time_s;           /* since the run's first step */
  double dt_s;             /* since the previous step; 0 at step 0 */
  double v_cmd_mps;        /* commanded speed */
  double model_speed_mps;  /* the fitted motion model's speed for this step: gain * v_cmd(t - lag) */
  double readings[MCB_RAIL_SENSOR_COUNT]; /* raw: sonar in m, IR in volts; NaN when absent */
} mcb_rail_step;

/* A fitted rail sensor model, summarised; evaluate h(x) with host->rail_sensor_eval. */
typedef struct mcb_rail_sensor_info {
  int32_t usable;          /* 0 when calibration found no usable range for this sensor */
  double x_lo_m, x_hi_m;   /* usable range of positions */
  double delay_s;          /* the reading reports the position this long ago */
  double outlier_rate;     /* fraction of calibration readings that were outliers */
} mcb_rail_sensor_info;

/* The rail scenario an estimator may use at creation. */
typedef struct mcb_rail_scenario {
  mcb_rail_sensor_info sensors[MCB_RAIL_SENSOR_COUNT];
  const void* models;      /* opaque: pass to host->rail_sensor_eval */
  double motion_gain;      /* fitted speed = gain * v_cmd(t - lag) */
  double motion_lag_s;
  double motion_q_m2_per_s;    /* fitted position random walk of that speed model */
  double init_x_m;         /* the prior of the first position (the built-in EKF's start) ... */
  double init_sigma_m;     /* ... and its standard deviation */
  double wall_x_m;         /* the wall stop (x >= this) and the far end of the rail */
  double end_x_m;
} mcb_rail_scenario;

/* ---- Planar robot (2-D) ---------------------------------------------------------------------- */

typedef enum mcb_sighting_kind {
  MCB_SIGHTING_POSE = 0,          /* the beacon's full pose in the camera frame (ENMT482) */
  MCB_SIGHTING_RANGE_BEARING = 1  /* range and bearing only (MRCLAM); x/y/heading are NaN */
} mcb_sighting_kind;

typedef struct mcb_planar_sighting {
  int32_t beacon_id;
  int32_t kind;              /* mcb_sighting_kind */
  double x_m, y_m, heading_rad;  /* beacon pose in the camera frame (kind POSE) */
  double range_m, bearing_rad;   /* always set: from the camera origin, bearing anticlockwise */
} mcb_planar_sighting;

typedef enum mcb_odometry_kind {
  MCB_ODOMETRY_POSE = 0,     /* odom_x/y/heading: the odometry's pose (map frame, drifting) */
  MCB_ODOMETRY_VELOCITY = 1  /* odom_v/w: measured forward and angular speed over the last dt */
} mcb_odometry_kind;

/* What a planar estimator is given per step. */
typedef struct mcb_planar_step {
  uint64_t index;
  double time_s;
  double dt_s;
  double v_cmd_mps, w_cmd_radps;  /* commands */
  int32_t odometry_kind;          /* mcb_odometry_kind */
  double odom_x_m, odom_y_m, odom_heading_rad;  /* kind POSE (NaN otherwise) */
  double odom_v_mps, odom_w_radps;              /* kind VELOCITY (NaN otherwise) */
  const mcb_planar_sighting* sightings;         /* this step's sightings */
  uint32_t sighting_count;
  /* A laser scan taken at this step: mcb_planar_scenario::laser_beam_count ranges (m), beam k
   * along laser_angles_rad[k]; a reading of laser_max_range_m is no return. NULL when this step
   * has no scan (scans come at step 0 and at every step whose floor(time_s * laser_rate_hz)
   * differs from the previous step's) or the scenario has no laser. */
  const double* laser_ranges;
} mcb_planar_step;

typedef struct mcb_beacon {
  int32_t id;
  double x_m, y_m, heading_rad;  /* map frame */
  double covariance[9];          /* of (x, y, heading), row-major */
} mcb_beacon;

/* The planar scenario an estimator may use at creation. */
typedef struct mcb_planar_scenario {
  const mcb_beacon* beacons;
  uint32_t beacon_count;
  double camera_x_m, camera_y_m, camera_heading_rad;  /* camera pose in the base frame */
  /* Free space for global initialisation: cells row-major from (origin_x, origin_y), row 0 at
   * the lowest y; 1 = free. free_cells is NULL when the scenario has no map. */
  const uint8_t* free_cells;
  uint32_t grid_width, grid_height;
  double grid_resolution_m, grid_origin_x_m, grid_origin_y_m;
  /* The prior of the first pose: the reference pose of the first step (as the built-in filters'
   * "pose" init) and its standard deviations (x m, y m, heading rad). */
  double init_pose[3];
  double init_sigma[3];
  /* The simulated 2-D laser (a simulated source with "laser", e.g. lab-laser, lab-mapping), at
   * the base origin: laser_beam_count beams at these angles (base frame, anticlockwise from x),
   * their max range and the scan rate. laser_beam_count is 0 (and the pointer NULL) without one. */
  const double* laser_angles_rad;
  uint32_t laser_beam_count;
  double laser_max_range_m;
  double laser_rate_hz;
} mcb_planar_scenario;

/* ---- Belief (what every step returns) -------------------------------------------------------- */

typedef struct mcb_belief {
  /* Rail: [x_m, v_mps or 0, 0]; metrics use the position (NEES over x only).
   * Planar: [x_m, y_m, heading_rad] in the map frame. */
  double mean[3];
  double covariance[9];      /* row-major, symmetric; rail: [0] = Var[x] */
  /* Optional diagnostics (the host pre-fills them as "not reported"): */
  int32_t measurements_used;     /* -1: not reported */
  int32_t measurements_rejected; /* -1: not reported */
  double nis;                    /* sum of v' S^-1 v of the accepted measurements; NaN: none */
  int32_t nis_dof;               /* their total dimension */
  double ess;                    /* effective sample size (particle filters); NaN: none */
  int64_t particles;             /* particles this step; 0 for a Gaussian filter */
  int32_t resampled, recovered;  /* 0 / 1 */
} mcb_belief;

/* ---- Estimators ------------------------------------------------------------------------------ */

struct mcb_host_api;

typedef struct mcb_create_args {
  const struct mcb_host_api* host;
  mcb_rng* rng;              /* the trial's filter stream (seed, trial, "filter") */
  mcb_rng* init_rng;         /* the trial's initial-belief stream (seed, trial, "init") */
  const double* params;      /* values in parameter-table order (see mcb_param_type) */
  uint32_t param_count;
  const mcb_rail_scenario* rail;      /* set for a rail estimator, else NULL */
  const mcb_planar_scenario* planar;  /* set for a planar estimator, else NULL */
  uint64_t trial;            /* the trial index (for messages; never seed from it) */
} mcb_create_args;

typedef struct mcb_estimator_def {
  const char* type_name;     /* [a-z][a-z0-9_-]*, e.g. "planar-ukf"; unique per robot */
  int32_t robot;             /* mcb_robot */
  const char* doc;           /* one line */
  const mcb_param_def* params;
  uint32_t param_count;
  /* Creates the state of one trial's estimator in *state. */
  mcb_status (*create)(const mcb_create_args* args, void** state, mcb_error* err);
  /* One step: `step` is an mcb_rail_step* or an mcb_planar_step* (by robot). Writes *belief. */
  mcb_status (*step)(void* state, const void* step, mcb_belief* belief, mcb_error* err);
  void (*destroy)(void* state);
} mcb_estimator_def;

/* ---- Host function table --------------------------------------------------------------------- */

typedef struct mcb_registrar mcb_registrar;  /* opaque: the host's registration context */

typedef struct mcb_host_api {
  uint32_t abi_version;      /* MCB_PLUGIN_ABI_VERSION of the host */
  uint32_t struct_size;      /* sizeof(mcb_host_api) of the host */
  /* Registers an estimator; the host copies everything in `def` (strings and tables included),
   * so `def` may be a temporary. MCB_ERROR (with a message) for a bad definition: the host then
   * refuses the whole plugin. */
  mcb_status (*register_estimator)(mcb_registrar* registrar, const mcb_estimator_def* def,
                                   mcb_error* err);
  /* Random streams: 64 random bits; uniform on [0, 1); standard normal. */
  uint64_t (*next_u64)(mcb_rng* rng);
  double (*uniform)(mcb_rng* rng);
  double (*normal)(mcb_rng* rng);
  void (*fill_normal)(mcb_rng* rng, double* out, size_t n);
  /* Rail: evaluates sensor `sensor` (0..5) of the fitted models at position x_m: the expected
   * reading h(x), its slope dh/dx and the reading's noise standard deviation sigma(x). MCB_ERROR
   * for a bad sensor index or an unusable sensor. */
  mcb_status (*rail_sensor_eval)(const void* models, int32_t sensor, double x_m, double* h,
                                 double* dh_dx, double* sigma);
} mcb_host_api;

/* The one entry point a plugin exports:
 *   MCB_PLUGIN_ENTRY(host, registrar, plugin_abi_version, err) { ... }
 * It sets *plugin_abi_version = MCB_PLUGIN_ABI_VERSION (first, before anything else), checks
 * host->abi_version, registers its estimators and returns MCB_OK. */
typedef mcb_status (*mcb_plugin_init_fn)(const mcb_host_api* host, mcb_registrar* registrar,
                                         uint32_t* plugin_abi_version, mcb_error* err);

#ifdef __cplusplus
#define MCB_PLUGIN_EXTERN_C extern "C"
#else
#define MCB_PLUGIN_EXTERN_C
#endif
#define MCB_PLUGIN_ENTRY(host, registrar, abi, err)                                      \
  MCB_PLUGIN_EXTERN_C MCB_PLUGIN_EXPORT mcb_status mcbench_plugin_init(const mcb_host_api* host,               \
                                                   mcb_registrar* registrar, uint32_t* abi, \
                                                   mcb_error* err)

#ifdef __cplusplus
}
#endif

#endif /* MCBENCH_ESTIMATOR_PLUGIN_H_ */
