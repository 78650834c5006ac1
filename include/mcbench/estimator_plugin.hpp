// mcbench estimator plugin SDK for C++ (header-only, C++17 or later) on top of the C ABI in
// estimator_plugin.h. It lets a plugin write an estimator as a class and keeps C++ exceptions
// from crossing the ABI:
//
//   class MyFilter {
//    public:
//     explicit MyFilter(const mcb_create_args& args);            // may throw
//     void Step(const mcb_rail_step& step, mcb_belief* belief);  // or const mcb_planar_step&
//   };
//   const mcb_param_def kParams[] = {mcbench::plugin::Double("q", 0.1, 0, 10, "m", "doc")};
//   MCB_PLUGIN_ENTRY(host, registrar, abi, err) {
//     return mcbench::plugin::RegisterEstimators(host, registrar, abi, err,
//         {mcbench::plugin::MakeEstimatorDef<MyFilter>("my-filter", "one line", kParams)});
//   }
//
// The robot (rail or planar) follows from the type Step takes. A constructor or Step that throws
// becomes MCB_ERROR with the exception's what() as the message (the host then fails that trial).
// One object is made per trial; it must keep all of its state in itself (trials run in parallel)
// and draw randomness only through Rng (the host's keyed streams).
#ifndef MCBENCH_ESTIMATOR_PLUGIN_HPP_
#define MCBENCH_ESTIMATOR_PLUGIN_HPP_

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "mcbench/estimator_plugin.h"

namespace mcbench::plugin {

// Writes `message` into *err, truncated to MCB_ERROR_CAPACITY - 1 bytes; err may be null.
inline void SetError(mcb_error* err, const char* message) noexcept {
  if (err == nullptr) return;
  std::snprintf(err->message, sizeof(err->message), "%s", message != nullptr ? message : "");
}

// A host random stream (mcb_create_args::rng or ::init_rng). Cheap to copy; valid as long as
// the stream is (from create() until destroy()).
class Rng {
 public:
  Rng(const mcb_host_api* host, mcb_rng* rng) : host_(host), rng_(rng) {
    if (host_ == nullptr || rng_ == nullptr)
      throw std::invalid_argument("mcbench: null random stream");
  }
  static Rng Filter(const mcb_create_args& args) { return Rng(args.host, args.rng); }
  static Rng Init(const mcb_create_args& args) { return Rng(args.host, args.init_rng); }

  std::uint64_t NextU64() { return host_->next_u64(rng_); }
  double Uniform() { return host_->uniform(rng_); }  // [0, 1)
  double Normal() { return host_->normal(rng_); }    // standard normal
  double Normal(double mean, double sigma) { return mean + sigma * host_->normal(rng_); }
  void FillNormal(double* out, std::size_t n) { host_->fill_normal(rng_, out, n); }

 private:
  const mcb_host_api* host_;
  mcb_rng* rng_;
};

// ---- Parameter tables ----------------------------------------------------------------------
// Rows for a parameter table. Strings are not copied: pass literals (or storage that outlives
// registration; the host copies the table when registering).

inline mcb_param_def Double(const char* name, double default_value, double min_value,
                            double max_value, const char* unit, const char* doc) {
  return mcb_param_def{name, MCB_PARAM_DOUBLE, default_value, min_value, max_value, unit,
                       doc,  nullptr};
}
inline mcb_param_def Int(const char* name, std::int64_t default_value, std::int64_t min_value,
                         std::int64_t max_value, const char* unit, const char* doc) {
  return mcb_param_def{name,
                       MCB_PARAM_INT,
                       static_cast<double>(default_value),
                       static_cast<double>(min_value),
                       static_cast<double>(max_value),
                       unit,
                       doc,
                       nullptr};
}
inline mcb_param_def Bool(const char* name, bool default_value, const char* doc) {
  return mcb_param_def{name, MCB_PARAM_BOOL, default_value ? 1.0 : 0.0, 0.0, 1.0, "", doc, nullptr};
}
// values: NULL-terminated, e.g. `static const char* const kModes[] = {"a", "b", nullptr};`.
inline mcb_param_def Enum(const char* name, const char* const* values, int default_index,
                          const char* doc) {
  int count = 0;
  while (values != nullptr && values[count] != nullptr) ++count;
  return mcb_param_def{name,
                       MCB_PARAM_ENUM,
                       static_cast<double>(default_index),
                       0.0,
                       static_cast<double>(count > 0 ? count - 1 : 0),
                       "",
                       doc,
                       values};
}

// Reads create() parameter values by their index in the table (the order the table lists them).
// Throws std::out_of_range for an index the host did not pass.
class Params {
 public:
  explicit Params(const mcb_create_args& args) : values_(args.params), count_(args.param_count) {}
  double Double(std::uint32_t i) const { return At(i); }
  std::int64_t Int(std::uint32_t i) const { return static_cast<std::int64_t>(std::llround(At(i))); }
  bool Bool(std::uint32_t i) const { return At(i) != 0.0; }
  int Enum(std::uint32_t i) const { return static_cast<int>(std::lround(At(i))); }
  std::uint32_t size() const { return count_; }

 private:
  double At(std::uint32_t i) const {
    if (values_ == nullptr || i >= count_) {
      throw std::out_of_range("mcbench: parameter " + std::to_string(i) + " not passed (" +
                              std::to_string(count_) + " given)");
    }
    return values_[i];
  }
  const double* values_;
  std::uint32_t count_;
};

// ---- Host helpers ----------------------------------------------------------------------------

struct RailSensorValue {
  double h;      // expected reading (sonar m, IR V)
  double dh_dx;  // its slope per m
  double sigma;  // reading noise standard deviation
};
// host->rail_sensor_eval on the models of mcb_rail_scenario::models, throwing
// std::runtime_error on MCB_ERROR (a bad sensor index or an unusable sensor).
inline RailSensorValue EvalRailSensor(const mcb_host_api* host, const void* models, int sensor,
                                      double x_m) {
  RailSensorValue v{};
  if (host->rail_sensor_eval(models, sensor, x_m, &v.h, &v.dh_dx, &v.sigma) != MCB_OK) {
    throw std::runtime_error("mcbench: rail_sensor_eval failed for sensor " +
                             std::to_string(sensor));
  }
  return v;
}

// ---- Estimator definitions -------------------------------------------------------------------

namespace detail {

template <class C, class S>
S StepArgOf(void (C::*)(const S&, mcb_belief*));
template <class C, class S>
S StepArgOf(void (C::*)(const S&, mcb_belief*) noexcept);

template <class S>
struct RobotOf;
template <>
struct RobotOf<mcb_rail_step> {
  static constexpr mcb_robot kRobot = MCB_ROBOT_RAIL;
};
template <>
struct RobotOf<mcb_planar_step> {
  static constexpr mcb_robot kRobot = MCB_ROBOT_PLANAR;
};

// Runs f, turning any exception into MCB_ERROR with its message.
template <class F>
mcb_status Guard(mcb_error* err, F&& f) noexcept {
  try {
    f();
    return MCB_OK;
  } catch (const std::exception& e) {
    SetError(err, e.what());
  } catch (...) {
    SetError(err, "mcbench plugin: unknown exception");
  }
  return MCB_ERROR;
}

template <class E>
mcb_status Create(const mcb_create_args* args, void** state, mcb_error* err) {
  return Guard(err, [&] {
    if (args == nullptr || state == nullptr) throw std::invalid_argument("null create arguments");
    *state = nullptr;
    *state = new E(*args);
  });
}

template <class E, class S>
mcb_status Step(void* state, const void* step, mcb_belief* belief, mcb_error* err) {
  return Guard(err, [&] {
    if (state == nullptr || step == nullptr || belief == nullptr) {
      throw std::invalid_argument("null step arguments");
    }
    static_cast<E*>(state)->Step(*static_cast<const S*>(step), belief);
  });
}

template <class E>
void Destroy(void* state) {
  delete static_cast<E*>(state);
}

}  // namespace detail

// The ABI definition of estimator class E (see the top of this file). E::Step's step type picks
// the robot. The strings and `params` must outlive the registration call.
template <class E>
mcb_estimator_def MakeEstimatorDef(const char* type_name, const char* doc,
                                   const mcb_param_def* params, std::uint32_t param_count) {
  using S = decltype(detail::StepArgOf(&E::Step));
  static_assert(std::is_nothrow_destructible_v<E>, "the estimator's destructor must not throw");
  mcb_estimator_def def{};
  def.type_name = type_name;
  def.robot = detail::RobotOf<S>::kRobot;
  def.doc = doc;
  def.params = params;
  def.param_count = param_count;
  def.create = &detail::Create<E>;
  def.step = &detail::Step<E, S>;
  def.destroy = &detail::Destroy<E>;
  return def;
}
template <class E, std::size_t N>
mcb_estimator_def MakeEstimatorDef(const char* type_name, const char* doc,
                                   const mcb_param_def (&params)[N]) {
  return MakeEstimatorDef<E>(type_name, doc, params, static_cast<std::uint32_t>(N));
}
template <class E>
mcb_estimator_def MakeEstimatorDef(const char* type_name, const char* doc) {
  return MakeEstimatorDef<E>(type_name, doc, nullptr, 0);
}

// The body of MCB_PLUGIN_ENTRY: sets *plugin_abi_version first, refuses a host of another ABI
// version (or a smaller function table), then registers `defs` in order, stopping at the first
// the host refuses (its message is passed on).
inline mcb_status RegisterEstimators(const mcb_host_api* host, mcb_registrar* registrar,
                                     std::uint32_t* plugin_abi_version, mcb_error* err,
                                     std::initializer_list<mcb_estimator_def> defs) noexcept {
  if (plugin_abi_version != nullptr) *plugin_abi_version = MCB_PLUGIN_ABI_VERSION;
  if (host == nullptr) {
    SetError(err, "mcbench plugin: null host function table");
    return MCB_ERROR;
  }
  if (host->abi_version != MCB_PLUGIN_ABI_VERSION) {
    char message[160];
    std::snprintf(message, sizeof(message),
                  "mcbench plugin: built for plugin ABI version %u, the host has version %u",
                  static_cast<unsigned>(MCB_PLUGIN_ABI_VERSION),
                  static_cast<unsigned>(host->abi_version));
    SetError(err, message);
    return MCB_ERROR;
  }
  if (host->struct_size < sizeof(mcb_host_api)) {
    SetError(err, "mcbench plugin: the host's function table is smaller than this ABI's");
    return MCB_ERROR;
  }
  for (const mcb_estimator_def& def : defs) {
    if (host->register_estimator(registrar, &def, err) != MCB_OK) return MCB_ERROR;
  }
  return MCB_OK;
}

}  // namespace mcbench::plugin

#endif  // MCBENCH_ESTIMATOR_PLUGIN_HPP_
