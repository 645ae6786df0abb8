#pragma once
// The agent's routes, for the exact method: the ranking's second key depends only on the set of
// contexts a hypothesis visits. The route's points are the contexts that can be visited, with the
// current observation's context as the fixed end; the minimum route through a set of points is a
// shortest path from the origin through them to the end (shortest_paths.hpp), remembered and
// shared by all hypotheses. Among the minimum routes, the smallest sequence key is rebuilt
// greedily from the origin: the next context is the one with the smallest segment string that
// can still finish within the minimum (the segment strings begin with distinct visits, so
// comparing keys segment by segment is comparing the strings).
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "inference/diagnosis/problem.hpp"
#include "inference/diagnosis/shortest_paths.hpp"
#include "inference/domain.hpp"

namespace situate::diagnosis {

class Routes {
 public:
  // False when the method does not apply: more than kMaxRoutePoints visitable contexts, a
  // negative leg, or visit strings that are prefixes of one another (keys could not be compared
  // segment by segment).
  bool build(const Domain& domain, const Problem& p);

  int end() const { return end_; }  // the current observation's context, last in time; or -1
  std::size_t points() const { return context_of_.size(); }
  int point_of(std::size_t context) const { return point_of_[context]; }  // -1: not a point
  int context_of(std::size_t point) const { return context_of_[point]; }
  const std::string& visit_token(std::size_t context) const { return visit_token_[context]; }
  // The triangle inequality: visiting more never shortens a route.
  bool metric() const { return metric_; }

  // The minimum route through the points of W, the end last; with a limit, kNone when it is
  // longer than the limit (cheaper to learn). kNone also once `stop` (set_stop) says stop.
  double min_route(const PointSet& W, double limit = ShortestPaths::kNone);
  // Whether some route through W is at most `limit` long (cheaper to learn than its length).
  bool route_within(const PointSet& W, double limit) {
    return paths_.fits(paths_.start(), W, limit);
  }

  // The smallest key among the minimum routes through W (of length route_min), given each
  // context's segment string (its visit token, then its actions' tokens): the points in time
  // order (the end excluded) and the key.
  std::pair<std::vector<int>, std::string> smallest_key(const std::vector<std::string>& segment,
                                                        PointSet W, double route_min);

  // The points of W in the order of a good route (quickly, not necessarily the shortest), the
  // end excluded.
  std::vector<int> good_order(const PointSet& W) const;

  void set_stop(StopCheck* stop) { paths_.set_stop(stop); }
  std::size_t memory_bytes() const { return paths_.memory_bytes(); }

 private:
  bool travel_is_metric(const std::vector<std::vector<double>>& leg,
                        const std::vector<double>& to_end) const;

  std::vector<std::string> visit_token_;  // per context: "move(c)@c "
  int end_ = -1;
  std::vector<int> point_of_;    // context -> route point, or -1
  std::vector<int> context_of_;  // route point -> context
  bool metric_ = false;
  ShortestPaths paths_;
};

}  // namespace situate::diagnosis
