#include "envs/driving/road_map.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace rv::envs::driving {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kSpacing = 0.5;  // at most this far between waypoints
constexpr double kArcPenalty = 0.3;  // m; see query_piece

double wrap_2pi(double a) {
  a = std::fmod(a, 2 * kPi);
  return a < 0 ? a + 2 * kPi : a;
}

double box_distance(Vec2 p, Vec2 lo, Vec2 hi) {
  double dx = std::max({lo.x - p.x, 0.0, p.x - hi.x});
  double dy = std::max({lo.y - p.y, 0.0, p.y - hi.y});
  return std::sqrt(dx * dx + dy * dy);
}

}  // namespace

Vec2 RoadPiece::point_at(double s) const {
  if (kind == Kind::Line) return start + (end - start) * (s / length);
  double a = angle0 + (sweep > 0 ? 1 : -1) * s / radius;
  return centre + direction(a) * radius;
}

Vec2 RoadPiece::tangent_at(double s) const {
  if (kind == Kind::Line) return (end - start) * (1.0 / length);
  double a = angle0 + (sweep > 0 ? 1 : -1) * s / radius;
  Vec2 radial = direction(a);
  return sweep > 0 ? Vec2{-radial.y, radial.x} : Vec2{radial.y, -radial.x};
}

void Route::pose(const std::vector<RoadPiece>& pieces, double s, Vec2& pos, Vec2& dir) const {
  s = std::fmod(s, length);
  if (s < 0) s += length;
  auto it = std::upper_bound(begin.begin(), begin.end(), s);
  std::size_t i = static_cast<std::size_t>(it - begin.begin()) - 1;
  const RoadPiece& p = pieces[legs[i].piece];
  double local = std::min(s - begin[i], p.length);
  if (!legs[i].forward) local = p.length - local;
  pos = p.point_at(local);
  dir = p.tangent_at(local);
  if (!legs[i].forward) dir = dir * -1.0;
}

void RoadMap::add_line(Vec2 a, Vec2 b, bool parking) {
  RoadPiece p;
  p.kind = RoadPiece::Kind::Line;
  p.start = a, p.end = b;
  p.length = (b - a).norm();
  p.parking = parking;
  pieces_.push_back(p);
}

void RoadMap::add_arc(Vec2 centre, double radius, double angle0, double sweep) {
  RoadPiece p;
  p.kind = RoadPiece::Kind::Arc;
  p.centre = centre, p.radius = radius, p.angle0 = angle0, p.sweep = sweep;
  p.length = radius * std::fabs(sweep);
  p.start = centre + direction(angle0) * radius;
  p.end = centre + direction(angle0 + sweep) * radius;
  pieces_.push_back(p);
}

// Rounds a junction: one arc of `radius` between every two perpendicular arms.
void RoadMap::add_junction_arcs(Vec2 j, std::vector<Vec2> arms, double radius) {
  for (std::size_t a = 0; a < arms.size(); ++a) {
    for (std::size_t b = a + 1; b < arms.size(); ++b) {
      Vec2 d1 = arms[a], d2 = arms[b];
      if (std::fabs(d1.dot(d2)) > 1e-9) continue;  // opposite arms: the straight road
      Vec2 c = j + d1 * radius + d2 * radius;
      double a0 = std::atan2(-d2.y, -d2.x), a1 = std::atan2(-d1.y, -d1.x);
      double sweep = std::remainder(a1 - a0, 2 * kPi);
      add_arc(c, radius, a0, sweep);
    }
  }
}

void RoadMap::finish(const std::vector<Vec2>& junctions, double clearance) {
  lo_ = {1e18, 1e18}, hi_ = {-1e18, -1e18};
  for (RoadPiece& p : pieces_) {
    p.intervals = std::max(1, static_cast<int>(std::ceil(p.length / kSpacing - 1e-9)));
    p.first_waypoint = static_cast<int>(waypoints_.size());
    p.box_lo = {1e18, 1e18}, p.box_hi = {-1e18, -1e18};
    for (int k = 0; k <= p.intervals; ++k) {
      Vec2 w = p.point_at(k * p.spacing());
      waypoints_.push_back(w);
      p.box_lo = {std::min(p.box_lo.x, w.x), std::min(p.box_lo.y, w.y)};
      p.box_hi = {std::max(p.box_hi.x, w.x), std::max(p.box_hi.y, w.y)};
    }
    // the arc between two samples bulges by at most r (1 - cos(h / 2r)) < 1 mm
    p.box_lo = p.box_lo - Vec2{0.01, 0.01};
    p.box_hi = p.box_hi + Vec2{0.01, 0.01};
    lo_ = {std::min(lo_.x, p.box_lo.x - 10), std::min(lo_.y, p.box_lo.y - 10)};
    hi_ = {std::max(hi_.x, p.box_hi.x + 10), std::max(hi_.y, p.box_hi.y + 10)};
    if (!p.parking) continue;
    for (double s = 4.0; s <= p.length - 4.0; s += 7.0) {
      Vec2 c = p.point_at(s), t = p.tangent_at(s);
      bool clear = std::all_of(junctions.begin(), junctions.end(),
                               [&](Vec2 j) { return (c - j).norm() >= clearance; });
      if (!clear) continue;
      Vec2 left{-t.y, t.x};
      double h = std::atan2(t.y, t.x);
      parking_.push_back({c + left * 3.0, h});
      parking_.push_back({c - left * 3.0, h});
    }
  }
  find_branches();
  ring_.begin.clear();
  ring_.length = 0;
  for (const Route::Leg& leg : ring_.legs) {
    ring_.begin.push_back(ring_.length);
    ring_.length += pieces_[leg.piece].length;
  }
}

RoadMap RoadMap::street_grid() {
  RoadMap m;
  m.name_ = "street_grid";
  const double G = 128.0, R = 12.0, stub = 48.0;
  // the outer ring, counter-clockwise: bottom, right, top, left with corner arcs
  m.add_line({-G + R, -G}, {G - R, -G}, true);      // 0 bottom, eastwards
  m.add_arc({G - R, -G + R}, R, -kPi / 2, kPi / 2);  // 1
  m.add_line({G, -G + R}, {G, G - R}, true);        // 2 right, northwards
  m.add_arc({G - R, G - R}, R, 0, kPi / 2);          // 3
  m.add_line({-G + R, G}, {G - R, G}, true);        // 4 top (ring runs it westwards)
  m.add_arc({-G + R, G - R}, R, kPi / 2, kPi / 2);   // 5
  m.add_line({-G, -G + R}, {-G, G - R}, true);      // 6 left (ring runs it southwards)
  m.add_arc({-G + R, -G + R}, R, kPi, kPi / 2);      // 7
  m.ring_.legs = {{0, true}, {1, true}, {2, true}, {3, true},
                  {4, false}, {5, true}, {6, false}, {7, true}};
  // the middle streets and the stub street, a dead end east of the grid
  m.add_line({-G, 0}, {G, 0}, true);
  m.add_line({0, -G}, {0, G}, true);
  m.add_line({G, 0}, {G + stub, 0}, true);
  const Vec2 E{1, 0}, W{-1, 0}, N{0, 1}, S{0, -1};
  m.add_junction_arcs({0, 0}, {E, N, W, S}, R);
  m.add_junction_arcs({0, G}, {E, W, S}, R);
  m.add_junction_arcs({0, -G}, {E, W, N}, R);
  m.add_junction_arcs({-G, 0}, {E, N, S}, R);
  m.add_junction_arcs({G, 0}, {E, N, W, S}, R);
  for (Vec2 d : {E, N, W, S}) m.starts_.push_back({d * 8.0, std::atan2(d.y, d.x)});
  std::vector<Vec2> junctions{{0, 0}, {0, G}, {0, -G}, {-G, 0}, {G, 0},
                              {G, G}, {G, -G}, {-G, G}, {-G, -G}};
  m.finish(junctions, R + 7.0);
  return m;
}

RoadMap RoadMap::single_loop() {
  RoadMap m;
  m.name_ = "single_loop";
  const double W = 60.0, H = 35.0, R = 15.0;  // half sizes and corner radius
  m.add_line({-W + R, -H}, {W - R, -H}, false);
  m.add_arc({W - R, -H + R}, R, -kPi / 2, kPi / 2);
  m.add_line({W, -H + R}, {W, H - R}, false);
  m.add_arc({W - R, H - R}, R, 0, kPi / 2);
  m.add_line({W - R, H}, {-W + R, H}, false);
  m.add_arc({-W + R, H - R}, R, kPi / 2, kPi / 2);
  m.add_line({-W, H - R}, {-W, -H + R}, false);
  m.add_arc({-W + R, -H + R}, R, kPi, kPi / 2);
  for (int i = 0; i < 8; ++i) m.ring_.legs.push_back({i, true});
  m.starts_.push_back({{-W + R + 5.0, -H}, 0.0});
  m.finish({}, 0.0);
  return m;
}

void RoadMap::query_piece(int i, Vec2 p, RoadQuery& best, double& best_score) const {
  const RoadPiece& r = pieces_[i];
  double s, offset, signed_offset;
  if (r.kind == RoadPiece::Kind::Line) {
    Vec2 u = r.tangent_at(0);
    Vec2 rel = p - r.start;
    s = std::clamp(rel.dot(u), 0.0, r.length);
    signed_offset = u.cross(rel);
    offset = (rel - u * s).norm();
  } else {
    Vec2 rel = p - r.centre;
    double dist = rel.norm();
    double dir = r.sweep > 0 ? 1.0 : -1.0;
    double along = wrap_2pi(dir * (std::atan2(rel.y, rel.x) - r.angle0));
    double span = std::fabs(r.sweep);
    if (along > span) along = (along - span < 2 * kPi - along) ? span : 0.0;
    s = along * r.radius;
    signed_offset = dir * (r.radius - dist);
    offset = (p - r.point_at(s)).norm();
  }
  double k = std::round(s / r.spacing());
  double min_pos = (p - waypoints_[r.first_waypoint + static_cast<int>(k)]).norm();
  if (min_pos < best.min_pos) best.min_pos = min_pos;
  if (offset < best.offset) best.offset = offset;
  // the piece a driver is on: through roads win over junction arcs that start beside them
  double score = offset + (r.kind == RoadPiece::Kind::Arc ? kArcPenalty : 0.0);
  if (score < best_score) {
    best_score = score;
    best.signed_offset = std::fabs(signed_offset) <= offset + 1e-9 ? signed_offset
                                                                  : std::copysign(offset, signed_offset);
    best.piece = i;
    best.s = s;
  }
}

// Where two pieces meet at an end point of one of them and run in the same
// direction there: the places a driver can change pieces (a street into a
// junction arc and out of it, a corner arc into the next street).
void RoadMap::find_branches() {
  int n = static_cast<int>(pieces_.size());
  std::vector<Vec2> points;
  for (const RoadPiece& p : pieces_) points.insert(points.end(), {p.start, p.end});
  auto can_leave = [](const RoadPiece& p, double s, double sign) {  // travel on from s
    return !(s < 1e-9 && sign < 0) && !(s > p.length - 1e-9 && sign > 0);
  };
  for (int from = 0; from < n; ++from) {
    for (int to = 0; to < n; ++to) {
      const RoadPiece &a = pieces_[from], &b = pieces_[to];
      if (from == to || (a.kind == RoadPiece::Kind::Arc && b.kind == RoadPiece::Kind::Arc)) continue;
      for (Vec2 point : points) {
        double da, db;
        double sa = project(from, point, da), sb = project(to, point, db);
        if (da > 1e-6 || db > 1e-6) continue;
        double along = a.tangent_at(sa).dot(b.tangent_at(sb));
        if (std::fabs(along) < 0.95) continue;
        for (double sign : {1.0, -1.0}) {
          double to_sign = along > 0 ? sign : -sign;
          // arrive along `from` (so it must extend behind), leave along `to`
          if (!can_leave(a, sa, -sign) || !can_leave(b, sb, to_sign)) continue;
          bool duplicate = std::any_of(branches_.begin(), branches_.end(), [&](const Branch& x) {
            return x.from == from && x.to == to && x.sign == sign && std::fabs(x.s - sa) < 1e-6;
          });
          if (!duplicate) branches_.push_back({from, sa, sign, to, sb, to_sign});
        }
      }
    }
  }
}

double RoadMap::project(int piece, Vec2 p, double& distance) const {
  RoadQuery q;
  q.min_pos = q.offset = 1e300;
  double score = 1e300;
  query_piece(piece, p, q, score);
  distance = q.offset;
  return q.s;
}

RoadQuery RoadMap::query(Vec2 p, int hint) const {
  RoadQuery best;
  best.min_pos = best.offset = 1e300;
  double best_offset = 1e300;
  int n = static_cast<int>(pieces_.size());
  if (hint >= 0 && hint < n) query_piece(hint, p, best, best_offset);
  for (int i = 0; i < n; ++i) {
    if (i == hint) continue;
    if (box_distance(p, pieces_[i].box_lo, pieces_[i].box_hi) > best.min_pos) continue;
    query_piece(i, p, best, best_offset);
  }
  best.tangent = pieces_[best.piece].tangent_at(best.s);
  return best;
}

Vec2 RoadMap::ahead(const RoadQuery& q, double sign, double distance) const {
  int piece = q.piece;
  double s = q.s, left = distance;
  for (int hop = 0; hop < 4; ++hop) {
    const RoadPiece& r = pieces_[piece];
    double target = s + sign * left;
    if (target >= 0 && target <= r.length) return r.point_at(target);
    double at = sign > 0 ? r.length : 0.0;
    left -= std::fabs(at - s);
    Vec2 end = r.point_at(at), out = r.tangent_at(at) * sign;
    int next = -1;
    for (int i = 0; i < static_cast<int>(pieces_.size()) && next < 0; ++i) {
      if (i == piece) continue;
      const RoadPiece& c = pieces_[i];
      if ((c.start - end).norm() < 1e-6 && c.tangent_at(0).dot(out) > 0.95) next = i, s = 0, sign = 1;
      else if ((c.end - end).norm() < 1e-6 && c.tangent_at(c.length).dot(out) < -0.95)
        next = i, s = c.length, sign = -1;
    }
    if (next < 0) return end;
    piece = next;
  }
  return pieces_[piece].point_at(s);
}

}  // namespace rv::envs::driving
