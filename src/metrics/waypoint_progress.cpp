#include "coxswain/metrics/waypoint_progress.hpp"

#include <stdexcept>

namespace coxswain {

WaypointProgress::WaypointProgress(std::vector<PolylinePath::Waypoint> waypoints,
                                   std::vector<double> radius)
    : wps_(std::move(waypoints)), visits_(wps_.size()) {
  if (radius.size() != wps_.size())
    throw std::invalid_argument("one acceptance radius per waypoint is needed");
  for (double r : radius) r2_.push_back(r * r);
}

void WaypointProgress::add(double t, double x, double y) {
  // The first waypoint from next_ on whose circle holds the vessel: the ones before it are
  // missed. (Circles of later waypoints are looked at too, so that a skipped waypoint does not
  // stop the count.)
  for (std::size_t k = next_; k < wps_.size(); ++k) {
    const double dx = x - wps_[k].x, dy = y - wps_[k].y;
    if (dx * dx + dy * dy <= r2_[k]) {
      visits_[k] = {true, t};
      next_ = k + 1;
      return;
    }
  }
}

}  // namespace coxswain
