#include "navigation_section.hpp"

#include <cstring>
#include <stdexcept>
#include <string>

namespace coxswain::detail {
namespace {

/// The keys whose values are angles or angular rates: each also read as `<key>_deg`, in degrees
/// (deg, deg/s, ...), as the sensors section reads its angular channels.
constexpr const char* kAngular[] = {"heading_sd",
                                    "yaw_rate_sd",
                                    "gyro_bias_sd",
                                    "gyro_bias_random_walk",
                                    "yaw_accel_noise",
                                    "yaw_disturbance_walk",
                                    "initial_heading_sd",
                                    "initial_yaw_rate_sd",
                                    "initial_yaw_disturbance_sd"};

bool angular(const char* key) {
  for (const char* a : kAngular)
    if (std::strcmp(a, key) == 0) return true;
  return false;
}

/// visit_params() visitor over a MapReader that adds the `_deg` forms of the angular keys.
struct NavigationReader {
  MapReader& r;
  void number(const char* key, double& out, Range range, const char* unit, const char* doc) {
    if (!angular(key)) {
      r.number(key, out, range, unit, doc);
      return;
    }
    // Only the form given is read (and listed in Scenario::keys), so that the listed keys
    // load back as they are.
    const std::string deg = std::string(key) + "_deg";
    if (!r.has(deg.c_str())) {
      r.number(key, out, range, unit, doc);
      return;
    }
    if (r.has(key))
      r.context().error(r.node(deg.c_str()), r.key_path(deg.c_str()),
                        std::string("give ") + key + " or " + deg + ", not both");
    r.accept(key);
    r.degrees(deg.c_str(), out, range, doc);
  }
  void choice(const char* key, std::string& out, std::initializer_list<const char*> allowed,
              const char* doc) {
    r.choice(key, out, allowed, doc);
  }
};

}  // namespace

void read_navigation(const YAML::Node& n, Scenario& s, ReadContext& ctx) {
  MapReader r(n, "navigation", ctx);
  if (!r.valid()) return;
  NavigationReader nr{r};
  visit_params(nr, s.navigation);
  r.finish();
}

void resolve_navigation_section(const YAML::Node& n, Scenario& s, ReadContext& ctx) {
  const ControllerContext c = controller_context(s);
  try {
    // Thrusters with a time constant produce a force that lags the command (docs/navigation.md).
    const bool command_is_force = !(c.thrusters && c.thrusters->time_constant > 0.0);
    s.loop.navigation = resolve_navigation(s.navigation, s.loop.sensors, c.nominal, c.limits,
                                           s.loop.control_period, command_is_force);
  } catch (const std::invalid_argument& e) {
    // The message starts with the key it is about ("horizon = ...", "gnss_sd must be ...").
    const std::string msg = e.what();
    const std::string key = msg.substr(0, msg.find_first_of(" ="));
    YAML::Node at;
    if (n.IsMap()) {
      at = n[key];
      if (!at.IsDefined()) at = n[key + "_deg"];
      if (!at.IsDefined()) at = n;
    }
    ctx.error(at, "navigation." + key, msg);
  }
}

}  // namespace coxswain::detail
