#pragma once
// The laser half of a simulated planar source (private to the engine; the source builder uses
// it): `"laser": {...}` read into LaserParams, and a PlanarSource that carries the laser and
// time-scales its inner source's runs by `speed` (a robot driving the same path `speed` times
// faster: times divided by speed, commands and velocity odometry multiplied by it; the poses and
// the odometry increments are unchanged, and the laser keeps its scan rate, so a faster robot
// gets fewer scans per metre).
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "mcb/core/input_error.h"
#include "mcb/robots/planar/laser_simulator.h"
#include "mcb/robots/planar/planar_source.h"

namespace mcb {

// The fields of LaserParams (laser_simulator.h gives the defaults): beams, fov_rad,
// max_range_m, rate_hz, sigma_hit_m, z_hit, z_short, z_max, z_rand, lambda_short_per_m. Errors
// name the field under `pointer` (e.g. "/scenario/source/laser/beams").
std::optional<InputError> ReadLaserParams(const nlohmann::json& laser, const std::string& pointer,
                                          LaserParams* out);

// laser may be null (speed only; then distance_field too: the laser's map's, likelihood_field.h);
// speed > 0.
std::shared_ptr<const PlanarSource> MakeLaserPlanarSource(std::shared_ptr<const PlanarSource> inner,
                                                          std::shared_ptr<const LaserSimulator> laser,
                                                          std::shared_ptr<const DistanceField> distance_field,
                                                          double speed);

}  // namespace mcb
