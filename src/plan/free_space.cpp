#include "plan/free_space.hpp"

#include <algorithm>
#include <cmath>

namespace ffr {

FreeSpaceGrid::FreeSpaceGrid(const Vec2& lower, const Vec2& upper, double cell)
    : lower_(lower),
      cell_(cell),
      width_(std::max(1, static_cast<int>(std::ceil((upper.x() - lower.x()) / cell)))),
      height_(std::max(1, static_cast<int>(std::ceil((upper.y() - lower.y()) / cell)))),
      blocked_(static_cast<std::size_t>(width_) * height_, 0),
      reached_(blocked_.size(), 0) {}

void FreeSpaceGrid::set_obstacles(std::span<const Vec2> centres, double clearance) {
  std::fill(blocked_.begin(), blocked_.end(), 0);
  const double c2 = clearance * clearance;
  for (const Vec2& c : centres) {
    const int x0 = std::max(0, static_cast<int>(std::floor((c.x() - clearance - lower_.x()) / cell_)));
    const int x1 = std::min(width_ - 1, static_cast<int>(std::ceil((c.x() + clearance - lower_.x()) / cell_)));
    const int y0 = std::max(0, static_cast<int>(std::floor((c.y() - clearance - lower_.y()) / cell_)));
    const int y1 = std::min(height_ - 1, static_cast<int>(std::ceil((c.y() + clearance - lower_.y()) / cell_)));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const Vec2 p = lower_ + Vec2((x + 0.5) * cell_, (y + 0.5) * cell_);
        if ((p - c).squaredNorm() < c2) blocked_[index(x, y)] = 1;
      }
    }
  }
}

void FreeSpaceGrid::flood(std::vector<int>& frontier) {
  while (!frontier.empty()) {
    const int k = frontier.back();
    frontier.pop_back();
    const int x = k % width_, y = k / width_;
    const int next[4][2] = {{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}};
    for (const auto& [nx, ny] : next) {
      if (nx < 0 || ny < 0 || nx >= width_ || ny >= height_) continue;
      const int m = index(nx, ny);
      if (blocked_[m] || reached_[m]) continue;
      reached_[m] = 1;
      frontier.push_back(m);
    }
  }
}

void FreeSpaceGrid::flood_from(const Vec2& seed) {
  std::fill(reached_.begin(), reached_.end(), 0);
  std::vector<int> frontier;
  const int x = static_cast<int>(std::floor((seed.x() - lower_.x()) / cell_));
  const int y = static_cast<int>(std::floor((seed.y() - lower_.y()) / cell_));
  // A module at rest touches its neighbours, so its own cell may sit on the blocked edge.
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const int cx = x + dx, cy = y + dy;
      if (cx < 0 || cy < 0 || cx >= width_ || cy >= height_) continue;
      const int k = index(cx, cy);
      if (blocked_[k] || reached_[k]) continue;
      reached_[k] = 1;
      frontier.push_back(k);
    }
  }
  flood(frontier);
}

void FreeSpaceGrid::flood_from_border() {
  std::fill(reached_.begin(), reached_.end(), 0);
  std::vector<int> frontier;
  for (int x = 0; x < width_; ++x) {
    for (const int y : {0, height_ - 1}) {
      const int k = index(x, y);
      if (!blocked_[k] && !reached_[k]) reached_[k] = 1, frontier.push_back(k);
    }
  }
  for (int y = 0; y < height_; ++y) {
    for (const int x : {0, width_ - 1}) {
      const int k = index(x, y);
      if (!blocked_[k] && !reached_[k]) reached_[k] = 1, frontier.push_back(k);
    }
  }
  flood(frontier);
}

bool FreeSpaceGrid::reached(const Vec2& point) const {
  const int x = static_cast<int>(std::floor((point.x() - lower_.x()) / cell_));
  const int y = static_cast<int>(std::floor((point.y() - lower_.y()) / cell_));
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const int cx = x + dx, cy = y + dy;
      if (cx >= 0 && cy >= 0 && cx < width_ && cy < height_ && reached_[index(cx, cy)]) return true;
    }
  }
  return false;
}

}  // namespace ffr
