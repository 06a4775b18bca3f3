#include "plan/trajectory.hpp"

#include <algorithm>

namespace ffr {
namespace {

/// Arc length travelled after `elapsed` seconds of the unstretched profile.
double profile_arc(const Leg& leg, double elapsed) {
  const double cruise_length = leg.length() - leg.arrival_length;
  const double cruise_time = cruise_length / leg.cruise_speed;
  if (elapsed <= cruise_time) return leg.cruise_speed * elapsed;
  return std::min(leg.length(), cruise_length + leg.arrival_speed * (elapsed - cruise_time));
}

int segment_at(const Leg& leg, double s) {
  const auto it = std::upper_bound(leg.arc.begin(), leg.arc.end(), s);
  const int k = static_cast<int>(it - leg.arc.begin()) - 1;
  return std::clamp(k, 0, static_cast<int>(leg.arc.size()) - 2);
}

}  // namespace

Leg make_leg(Move move, double cruise_speed, double arrival_speed, double arrival_length, double minimum_duration) {
  Leg leg;
  leg.arc.push_back(0);
  for (std::size_t k = 1; k < move.path.size(); ++k) {
    leg.arc.push_back(leg.arc.back() + (move.path[k] - move.path[k - 1]).norm());
  }
  if (leg.arc.size() == 1) {
    leg.arc.push_back(0);
    move.path.push_back(move.path.front());
  }
  leg.move = std::move(move);
  leg.cruise_speed = cruise_speed;
  leg.arrival_speed = arrival_speed;
  leg.arrival_length = std::min(arrival_length, leg.length());
  leg.nominal_duration = std::max(
      minimum_duration, (leg.length() - leg.arrival_length) / cruise_speed + leg.arrival_length / arrival_speed);
  leg.duration = leg.nominal_duration;
  return leg;
}

Vec2 leg_position(const Leg& leg, double t) {
  if (leg.duration <= 0 || t <= leg.start) return leg.move.path.front();
  if (t >= leg.end()) return leg.move.path.back();
  const double s = profile_arc(leg, (t - leg.start) * leg.nominal_duration / leg.duration);
  const int k = segment_at(leg, s);
  const double span = leg.arc[k + 1] - leg.arc[k];
  const double f = span > 0 ? (s - leg.arc[k]) / span : 0.0;
  return leg.move.path[k] + f * (leg.move.path[k + 1] - leg.move.path[k]);
}

Vec2 leg_velocity(const Leg& leg, double t) {
  if (leg.duration <= 0 || t < leg.start || t >= leg.end()) return Vec2::Zero();
  const double stretch = leg.nominal_duration / leg.duration;
  const double elapsed = (t - leg.start) * stretch;
  const double s = profile_arc(leg, elapsed);
  const double cruise_time = (leg.length() - leg.arrival_length) / leg.cruise_speed;
  const double speed = (elapsed <= cruise_time ? leg.cruise_speed : leg.arrival_speed) * stretch;
  const int k = segment_at(leg, s);
  const Vec2 d = leg.move.path[k + 1] - leg.move.path[k];
  const double span = d.norm();
  return span > 0 ? Vec2(d * (speed / span)) : Vec2::Zero();
}

double Schedule::makespan() const {
  double end = shift_duration;
  for (const Leg& leg : legs) end = std::max(end, leg.end());
  return end;
}

double Schedule::path_length() const {
  double total = 0;
  for (const Leg& leg : legs) total += leg.length();
  return total;
}

int Schedule::active_leg(int m, double t) const {
  for (const int k : legs_of_module[m]) {
    if (t >= legs[k].start && t < legs[k].end()) return k;
  }
  return -1;
}

int Schedule::moving_leg(int m, double t) const {
  const int k = active_leg(m, t);
  return k >= 0 && legs[k].length() > 0 ? k : -1;
}

Vec2 Schedule::position(int m, double t) const {
  if (t < shift_duration) return starts[m] + shift * (t / shift_duration);
  Vec2 p = origin(m);
  for (const int k : legs_of_module[m]) {
    if (t < legs[k].start) return p;
    if (t < legs[k].end()) return leg_position(legs[k], t);
    p = legs[k].move.path.back();
  }
  return p;
}

Vec2 Schedule::velocity(int m, double t) const {
  if (t < shift_duration) return shift / shift_duration;
  const int k = moving_leg(m, t);
  return k >= 0 ? leg_velocity(legs[k], t) : Vec2::Zero();
}

void Schedule::index_modules(int modules) {
  legs_of_module.assign(modules, {});
  for (int k = 0; k < static_cast<int>(legs.size()); ++k) legs_of_module[legs[k].move.module].push_back(k);
  for (auto& list : legs_of_module) {
    std::sort(list.begin(), list.end(), [&](int a, int b) { return legs[a].start < legs[b].start; });
  }
}

}  // namespace ffr
