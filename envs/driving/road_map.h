// The road network of the driving simulator: centrelines made of straight
// pieces and circular arcs, sampled every 0.5 m or less into the waypoint
// list, with the queries a step needs (distance to the nearest waypoint, the
// exact signed offset from the centreline, the centreline ahead), the closed
// route the moving cars follow, and where cars may park or the ego may start.
//
// Two maps: the street grid of the driving task (three streets each way,
// 128 m apart, a dead-end stub street east of the grid, every corner and
// junction rounded with 12 m arcs) and the single loop of the small task.
#pragma once

#include <string>
#include <vector>

#include "envs/driving/geometry.h"

namespace rv::envs::driving {

struct RoadPiece {
  enum class Kind { Line, Arc };
  Kind kind = Kind::Line;
  Vec2 start, end;           // end points (an arc's full circle has start == end)
  Vec2 centre;               // arc only
  double radius = 0;         // arc only
  double angle0 = 0;         // arc: polar angle of `start` about `centre`
  double sweep = 0;          // arc: signed swept angle (positive counter-clockwise)
  double length = 0;
  int intervals = 1;         // waypoints at s = k * length / intervals, k = 0..intervals
  int first_waypoint = 0;    // index of s = 0 in RoadMap::waypoints()
  Vec2 box_lo, box_hi;       // bounding box of the centreline
  bool parking = false;      // cars may park beside it

  Vec2 point_at(double s) const;
  Vec2 tangent_at(double s) const;  // unit, in the direction of increasing s
  double spacing() const { return length / intervals; }
};

// The nearest centreline point and waypoint to a position.
struct RoadQuery {
  double min_pos = 0;     // distance to the nearest waypoint
  double offset = 0;      // exact distance to the centreline
  double signed_offset = 0;  // positive to the left of the nearest piece's direction
  int piece = -1;         // the piece of the nearest centreline point
  double s = 0;           // arc length of that point on the piece
  Vec2 tangent;           // the piece's direction there
};

// A closed path through the network, for the moving cars.
struct Route {
  struct Leg {
    int piece;
    bool forward;
  };
  std::vector<Leg> legs;
  std::vector<double> begin;  // route arc length where each leg starts
  double length = 0;

  bool empty() const { return legs.empty(); }
  // Position and unit direction at route arc length s (taken modulo length).
  void pose(const std::vector<RoadPiece>& pieces, double s, Vec2& pos, Vec2& dir) const;
};

// A place where a driver travelling along piece `from` at arc length `s` in
// direction `sign` can carry on along piece `to` from `to_s` in `to_sign`.
struct Branch {
  int from;
  double s, sign;
  int to;
  double to_s, to_sign;
};

struct Pose {
  Vec2 pos;
  double heading = 0;
};

class RoadMap {
 public:
  static RoadMap street_grid();
  static RoadMap single_loop();

  const std::string& name() const { return name_; }
  const std::vector<RoadPiece>& pieces() const { return pieces_; }
  const std::vector<Vec2>& waypoints() const { return waypoints_; }
  const Route& ring() const { return ring_; }
  // Candidate parking places: centre and heading, 3 m beside a centreline.
  const std::vector<Pose>& parking_spots() const { return parking_; }
  // Where an episode may start: a point on a centreline and the heading.
  const std::vector<Pose>& start_lines() const { return starts_; }
  double half_width() const { return 4.0; }
  const std::vector<Branch>& branches() const { return branches_; }
  Vec2 bounds_lo() const { return lo_; }
  Vec2 bounds_hi() const { return hi_; }

  // `hint` is the piece found by the last query (or -1): tried first, so the
  // others can be culled by their bounding boxes.
  RoadQuery query(Vec2 p, int hint = -1) const;
  // The nearest point of one piece: its arc length and distance.
  double project(int piece, Vec2 p, double& distance) const;
  // The centreline point `distance` metres from q's point along its piece in
  // direction `sign` (+1/-1), continuing onto a piece that carries on smoothly
  // at an end, else stopping at the end.
  Vec2 ahead(const RoadQuery& q, double sign, double distance) const;

 private:
  void add_line(Vec2 a, Vec2 b, bool parking);
  void add_arc(Vec2 centre, double radius, double angle0, double sweep);
  void add_junction_arcs(Vec2 junction, std::vector<Vec2> arms, double radius);
  void finish(const std::vector<Vec2>& junctions, double clearance);
  void query_piece(int i, Vec2 p, RoadQuery& best, double& best_offset) const;
  void find_branches();

  std::string name_;
  std::vector<RoadPiece> pieces_;
  std::vector<Vec2> waypoints_;
  Route ring_;
  std::vector<Pose> parking_, starts_;
  std::vector<Branch> branches_;
  Vec2 lo_, hi_;
};

}  // namespace rv::envs::driving
