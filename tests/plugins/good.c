/* The well-behaved test plugin (plain C99): three estimators the plugin tests drive.
 *   odom-echo (planar): returns the odometry pose with covariance sigma^2 I; reports the
 *     sightings' count (measurements_used), the sum of their ids (nis), the beacon count (ess)
 *     and the free cells' count (particles).
 *   rng-echo (planar): mean = [uniform(rng), normal(rng), uniform(init_rng)], covariance I;
 *     nis = the first of two fill_normal(rng) draws.
 *   rail-echo (rail): x = init_x + sum of model_speed * dt; mean [x, h_sonar1(x), 0],
 *     covariance[0] = init_sigma^2; nis = sigma_sonar1(x); ess = the wall stop.
 *   scan-echo (planar): the odometry pose with covariance 0.01 I; on a step with a laser scan,
 *     the sum of its ranges (nis), its readings below the max range (measurements_used) and the
 *     sum of the beam angles times the max range plus the rate (ess); -1 used and no nis on a
 *     step without a scan.
 */
#include <stdlib.h>
#include <string.h>

#include "mcbench/estimator_plugin.h"

static const char* const kModes[] = {"pose", "zero", NULL};
static const mcb_param_def kOdomParams[] = {
    {"sigma", MCB_PARAM_DOUBLE, 0.1, 0.001, 10.0, "m", "belief standard deviation", NULL},
    {"mode", MCB_PARAM_ENUM, 0.0, 0.0, 0.0, "", "pose: the odometry; zero: the origin", kModes},
    {"verbose", MCB_PARAM_BOOL, 0.0, 0.0, 0.0, "", "unused", NULL},
    {"count", MCB_PARAM_INT, 3.0, 1.0, 100.0, "", "unused", NULL}};

typedef struct odom_state {
  double sigma;
  int zero;
  uint32_t beacon_count;
  int64_t free_cells;
} odom_state;

static mcb_status odom_create(const mcb_create_args* args, void** state, mcb_error* err) {
  odom_state* s;
  uint32_t i;
  if (args->param_count != 4 || args->planar == NULL) {
    strcpy(err->message, "odom-echo needs 4 parameters and a planar scenario");
    return MCB_ERROR;
  }
  s = (odom_state*)calloc(1, sizeof(odom_state));
  s->sigma = args->params[0];
  s->zero = args->params[1] == 1.0;
  s->beacon_count = args->planar->beacon_count;
  if (args->planar->free_cells != NULL)
    for (i = 0; i < args->planar->grid_width * args->planar->grid_height; ++i)
      s->free_cells += args->planar->free_cells[i];
  *state = s;
  return MCB_OK;
}

static mcb_status odom_step(void* state, const void* step, mcb_belief* b, mcb_error* err) {
  const odom_state* s = (const odom_state*)state;
  const mcb_planar_step* in = (const mcb_planar_step*)step;
  uint32_t k;
  double ids = 0.0;
  int i;
  (void)err;
  b->mean[0] = s->zero ? 0.0 : in->odom_x_m;
  b->mean[1] = s->zero ? 0.0 : in->odom_y_m;
  b->mean[2] = s->zero ? 0.0 : in->odom_heading_rad;
  for (i = 0; i < 9; ++i) b->covariance[i] = (i % 4 == 0) ? s->sigma * s->sigma : 0.0;
  for (k = 0; k < in->sighting_count; ++k) ids += in->sightings[k].beacon_id;
  b->measurements_used = (int32_t)in->sighting_count;
  b->nis = ids;
  b->ess = s->beacon_count;
  b->particles = s->free_cells;
  return MCB_OK;
}

typedef struct rng_state {
  const mcb_host_api* host;
  mcb_rng* rng;
  mcb_rng* init_rng;
} rng_state;

static mcb_status rng_create(const mcb_create_args* args, void** state, mcb_error* err) {
  rng_state* s = (rng_state*)calloc(1, sizeof(rng_state));
  (void)err;
  s->host = args->host;
  s->rng = args->rng;
  s->init_rng = args->init_rng;
  *state = s;
  return MCB_OK;
}

static mcb_status rng_step(void* state, const void* step, mcb_belief* b, mcb_error* err) {
  const rng_state* s = (const rng_state*)state;
  double two[2];
  int i;
  (void)step;
  (void)err;
  b->mean[0] = s->host->uniform(s->rng);
  b->mean[1] = s->host->normal(s->rng);
  b->mean[2] = s->host->uniform(s->init_rng);
  s->host->fill_normal(s->rng, two, 2);
  b->nis = two[0];
  for (i = 0; i < 9; ++i) b->covariance[i] = (i % 4 == 0) ? 1.0 : 0.0;
  return MCB_OK;
}

typedef struct rail_state {
  const mcb_host_api* host;
  const void* models;
  double x, var, wall;
} rail_state;

static mcb_status rail_create(const mcb_create_args* args, void** state, mcb_error* err) {
  rail_state* s;
  if (args->rail == NULL) {
    strcpy(err->message, "rail-echo needs a rail scenario");
    return MCB_ERROR;
  }
  s = (rail_state*)calloc(1, sizeof(rail_state));
  s->host = args->host;
  s->models = args->rail->models;
  s->x = args->rail->init_x_m;
  s->var = args->rail->init_sigma_m * args->rail->init_sigma_m;
  s->wall = args->rail->wall_x_m;
  *state = s;
  return MCB_OK;
}

static mcb_status rail_step(void* state, const void* step, mcb_belief* b, mcb_error* err) {
  rail_state* s = (rail_state*)state;
  const mcb_rail_step* in = (const mcb_rail_step*)step;
  double h = 0.0, dh = 0.0, sigma = 0.0;
  s->x += in->model_speed_mps * in->dt_s;
  if (s->host->rail_sensor_eval(s->models, 0, s->x, &h, &dh, &sigma) != MCB_OK) {
    strcpy(err->message, "sonar1 is not usable");
    return MCB_ERROR;
  }
  memset(b->covariance, 0, sizeof b->covariance);
  b->mean[0] = s->x;
  b->mean[1] = h;
  b->mean[2] = 0.0;
  b->covariance[0] = s->var;
  b->nis = sigma;
  b->ess = s->wall;
  return MCB_OK;
}

static void free_state(void* state) { free(state); }

typedef struct scan_state {
  const double* angles;
  uint32_t beams;
  double max_range, rate;
} scan_state;

static mcb_status scan_create(const mcb_create_args* args, void** state, mcb_error* err) {
  scan_state* s;
  if (args->planar == NULL) {
    strcpy(err->message, "scan-echo needs a planar scenario");
    return MCB_ERROR;
  }
  s = (scan_state*)calloc(1, sizeof(scan_state));
  s->angles = args->planar->laser_angles_rad;
  s->beams = args->planar->laser_beam_count;
  s->max_range = args->planar->laser_max_range_m;
  s->rate = args->planar->laser_rate_hz;
  *state = s;
  return MCB_OK;
}

static mcb_status scan_step(void* state, const void* step, mcb_belief* b, mcb_error* err) {
  const scan_state* s = (const scan_state*)state;
  const mcb_planar_step* in = (const mcb_planar_step*)step;
  double sum = 0.0, geometry = s->rate;
  int32_t returns = 0;
  uint32_t k;
  int i;
  (void)err;
  b->mean[0] = in->odom_x_m;
  b->mean[1] = in->odom_y_m;
  b->mean[2] = in->odom_heading_rad;
  for (i = 0; i < 9; ++i) b->covariance[i] = (i % 4 == 0) ? 0.01 : 0.0;
  for (k = 0; k < s->beams; ++k) geometry += s->angles[k] * s->max_range;
  b->ess = geometry;
  if (in->laser_ranges == NULL) {
    b->measurements_used = -1;
    return MCB_OK;
  }
  for (k = 0; k < s->beams; ++k) {
    sum += in->laser_ranges[k];
    returns += in->laser_ranges[k] < s->max_range;
  }
  b->nis = sum;
  b->nis_dof = 1; /* reported only with a dimension */
  b->measurements_used = returns;
  return MCB_OK;
}

MCB_PLUGIN_ENTRY(host, registrar, abi, err) {
  mcb_estimator_def def;
  *abi = MCB_PLUGIN_ABI_VERSION;
  if (host->abi_version != MCB_PLUGIN_ABI_VERSION) {
    strcpy(err->message, "host ABI version differs");
    return MCB_ERROR;
  }
  memset(&def, 0, sizeof def);
  def.type_name = "odom-echo";
  def.robot = MCB_ROBOT_PLANAR;
  def.doc = "returns the odometry pose";
  def.params = kOdomParams;
  def.param_count = 4;
  def.create = odom_create;
  def.step = odom_step;
  def.destroy = free_state;
  if (host->register_estimator(registrar, &def, err) != MCB_OK) return MCB_ERROR;

  memset(&def, 0, sizeof def);
  def.type_name = "rng-echo";
  def.robot = MCB_ROBOT_PLANAR;
  def.doc = "returns draws from the host streams";
  def.create = rng_create;
  def.step = rng_step;
  def.destroy = free_state;
  if (host->register_estimator(registrar, &def, err) != MCB_OK) return MCB_ERROR;

  memset(&def, 0, sizeof def);
  def.type_name = "rail-echo";
  def.robot = MCB_ROBOT_RAIL;
  def.doc = "dead reckoning on the model speed";
  def.create = rail_create;
  def.step = rail_step;
  def.destroy = free_state;
  if (host->register_estimator(registrar, &def, err) != MCB_OK) return MCB_ERROR;

  memset(&def, 0, sizeof def);
  def.type_name = "scan-echo";
  def.robot = MCB_ROBOT_PLANAR;
  def.doc = "returns the odometry pose and sums the laser scans";
  def.create = scan_create;
  def.step = scan_step;
  def.destroy = free_state;
  return host->register_estimator(registrar, &def, err);
}
