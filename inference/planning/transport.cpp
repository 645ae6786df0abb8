#include "inference/planning/transport.hpp"

#include <algorithm>
#include <deque>

namespace situate::planning {

Cost min_cost_transport(const std::vector<Cost>& dist, std::size_t nl, std::size_t r,
                        const std::vector<int>& n) {
  struct Arc {
    int to;
    int cap;
    Cost cost;
  };
  std::vector<Arc> arcs;
  std::vector<std::vector<int>> out;
  auto node = [&] {
    out.emplace_back();
    return static_cast<int>(out.size()) - 1;
  };
  auto arc = [&](int a, int b, int cap, Cost cost) {
    out[static_cast<std::size_t>(a)].push_back(static_cast<int>(arcs.size()));
    arcs.push_back({b, cap, cost});
    out[static_cast<std::size_t>(b)].push_back(static_cast<int>(arcs.size()));
    arcs.push_back({a, 0, -cost});
  };
  const int source = node(), sink = node(), end = node();
  arc(end, sink, 1, 0);
  std::vector<int> dep(nl, -1), arr(nl, -1);
  int units = 0;
  for (std::size_t l = 0; l < nl; ++l) {
    const int supply = n[l] + (l == r ? 1 : 0);
    if (supply > 0) {
      dep[l] = node();
      arc(source, dep[l], supply, 0);
      arc(dep[l], end, 1, 0);
      units += supply;
    }
    if (n[l] > 0) {
      arr[l] = node();
      arc(arr[l], sink, n[l], 0);
    }
  }
  const int big = units;
  for (std::size_t a = 0; a < nl; ++a) {
    if (dep[a] < 0) continue;
    for (std::size_t b = 0; b < nl; ++b)
      if (arr[b] >= 0 && dist[a * nl + b] < kInfinite) arc(dep[a], arr[b], big, dist[a * nl + b]);
  }
  Cost total = 0;
  int flow = 0;
  const std::size_t nn = out.size();
  std::vector<Cost> best(nn);
  std::vector<int> via(nn);
  std::vector<char> queued(nn);
  std::deque<int> q;
  while (flow < units) {
    std::fill(best.begin(), best.end(), kInfinite);
    std::fill(via.begin(), via.end(), -1);
    best[static_cast<std::size_t>(source)] = 0;
    q.assign(1, source);
    std::fill(queued.begin(), queued.end(), 0);
    queued[static_cast<std::size_t>(source)] = 1;
    while (!q.empty()) {
      const int u = q.front();
      q.pop_front();
      queued[static_cast<std::size_t>(u)] = 0;
      for (int i : out[static_cast<std::size_t>(u)]) {
        const Arc& a = arcs[static_cast<std::size_t>(i)];
        if (a.cap <= 0) continue;
        const Cost c = best[static_cast<std::size_t>(u)] + a.cost;
        if (c < best[static_cast<std::size_t>(a.to)]) {
          best[static_cast<std::size_t>(a.to)] = c;
          via[static_cast<std::size_t>(a.to)] = i;
          if (!queued[static_cast<std::size_t>(a.to)]) {
            queued[static_cast<std::size_t>(a.to)] = 1;
            q.push_back(a.to);
          }
        }
      }
    }
    if (best[static_cast<std::size_t>(sink)] >= kInfinite)
      return kInfinite;  // an arrival no move reaches
    int push = units - flow;
    for (int v = sink; v != source;) {
      const Arc& a = arcs[static_cast<std::size_t>(via[static_cast<std::size_t>(v)])];
      push = std::min(push, a.cap);
      v = arcs[static_cast<std::size_t>(via[static_cast<std::size_t>(v)] ^ 1)].to;
    }
    for (int v = sink; v != source;) {
      const int i = via[static_cast<std::size_t>(v)];
      arcs[static_cast<std::size_t>(i)].cap -= push;
      arcs[static_cast<std::size_t>(i ^ 1)].cap += push;
      v = arcs[static_cast<std::size_t>(i ^ 1)].to;
    }
    flow += push;
    total += static_cast<Cost>(push) * best[static_cast<std::size_t>(sink)];
  }
  return total;
}

Cost cheapest_walk(const std::vector<Cost>& dist, std::size_t nl, std::size_t r,
                   const std::vector<int>& n, std::vector<Cost>& best) {
  std::vector<std::size_t> places, stride;
  std::size_t states = 1;
  for (std::size_t l = 0; l < nl; ++l)
    if (n[l] > 0) {
      places.push_back(l);
      stride.push_back(states);
      states *= static_cast<std::size_t>(n[l] + 1);
    }
  const std::size_t np = places.size(), width = np + 1;
  // best: [owed * width + c], c < np a place, np: r
  best.assign(states * width, kInfinite);
  for (std::size_t c = 0; c < width; ++c) best[c] = 0;
  for (std::size_t owed = 1; owed < states; ++owed)
    for (std::size_t c = 0; c < width; ++c) {
      const std::size_t from = c == np ? r : places[c];
      Cost b = kInfinite;
      for (std::size_t j = 0; j < np; ++j) {
        const std::size_t digit = (owed / stride[j]) % static_cast<std::size_t>(n[places[j]] + 1);
        if (digit == 0) continue;
        const Cost d = dist[from * nl + places[j]];
        const Cost rest = best[(owed - stride[j]) * width + j];
        if (d < kInfinite && rest < kInfinite) b = std::min(b, d + rest);
      }
      best[owed * width + c] = b;
    }
  return best[(states - 1) * width + np];
}

}  // namespace situate::planning
