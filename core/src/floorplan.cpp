#include "sectornav/core/floorplan.hpp"

#include <stdexcept>

namespace sectornav {

Map generate_floor(int n, const FloorDef& d) {
  if (n < 1) throw std::invalid_argument("generate_floor: need at least one room per side");
  const double S = d.room_m, h = d.wall_m / 2, A = S / 2 - d.door_m / 2, W = n * S;
  Ring b;
  b.push_back({0, 0});
  for (int i = 1; i < n; ++i)  // bottom wall, left to right
    for (Vec2 p : {Vec2{i * S - h, 0}, Vec2{i * S - h, A}, Vec2{i * S + h, A}, Vec2{i * S + h, 0}})
      b.push_back(p);
  b.push_back({W, 0});
  for (int j = 1; j < n; ++j)  // right wall, upwards
    for (Vec2 p :
         {Vec2{W, j * S - h}, Vec2{W - A, j * S - h}, Vec2{W - A, j * S + h}, Vec2{W, j * S + h}})
      b.push_back(p);
  b.push_back({W, W});
  for (int i = n - 1; i >= 1; --i)  // top wall, right to left
    for (Vec2 p :
         {Vec2{i * S + h, W}, Vec2{i * S + h, W - A}, Vec2{i * S - h, W - A}, Vec2{i * S - h, W}})
      b.push_back(p);
  b.push_back({0, W});
  for (int j = n - 1; j >= 1; --j)  // left wall, downwards
    for (Vec2 p : {Vec2{0, j * S + h}, Vec2{A, j * S + h}, Vec2{A, j * S - h}, Vec2{0, j * S - h}})
      b.push_back(p);

  std::vector<Ring> obstacles;
  for (int i = 1; i < n; ++i)
    for (int j = 1; j < n; ++j) {
      const double x = i * S, y = j * S;
      obstacles.push_back({{x + A, y - h},
                           {x + A, y + h},
                           {x + h, y + h},
                           {x + h, y + A},
                           {x - h, y + A},
                           {x - h, y + h},
                           {x - A, y + h},
                           {x - A, y - h},
                           {x - h, y - h},
                           {x - h, y - A},
                           {x + h, y - A},
                           {x + h, y - h}});
    }
  if (d.desks)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const bool alt = (i + j) % 2 == 1;
        const double x0 = i * S + (alt ? 0.55 : 0.45) * S, y0 = j * S + (alt ? 0.22 : 0.6) * S;
        obstacles.push_back(
            {{x0, y0}, {x0 + 0.2 * S, y0}, {x0 + 0.2 * S, y0 + 0.15 * S}, {x0, y0 + 0.15 * S}});
      }
  return Map(std::move(b), std::move(obstacles));
}

}  // namespace sectornav
