#include "inference/diagnosis/branch_and_bound.hpp"

#include <algorithm>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <span>
#include <stdexcept>

#include "inference/diagnosis/ranking.hpp"

namespace situate::diagnosis {

// An option's value and the distribution groups it adds to, from the problem's annotation of
// its explanation (which the full tree scores with too).
BranchAndBound::Option BranchAndBound::make_option(int c, const Explanation* e) {
  Option o;
  o.context = c;
  o.e = e;
  if (!e) return o;
  o.token = e->action.str() + "@" + p_.spec.contexts[static_cast<std::size_t>(c)] + " ";
  int slot = 0;
  for (std::size_t h = 0; h < p_.spec.scoring.size(); ++h) {
    const ScoringFeature& feature = p_.spec.scoring[h];
    switch (feature.kind) {
      case ScoringFeature::Kind::kCount:
        if (e->matches[h]) o.value += feature.weight;
        break;
      case ScoringFeature::Kind::kPrior:
        o.value += feature.weight * e->prior;
        break;
      case ScoringFeature::Kind::kSupport:
        o.value += feature.weight * e->support;
        break;
      case ScoringFeature::Kind::kDistribution:
        for (const int g : e->groups[h]) o.incs.emplace_back(slot, g);
        ++slot;
        break;
    }
  }
  return o;
}

bool BranchAndBound::prepare(StopCheck& stop) {
  if (!p_.segments) return false;
  if (!routes_.build(domain_, p_) || stop.stopped_now()) return false;
  const std::size_t n = p_.spec.contexts.size();

  // A slot per distribution feature, with the reported counts of the problem's groups.
  for (std::size_t h = 0; h < p_.spec.scoring.size(); ++h) {
    const ScoringFeature& feature = p_.spec.scoring[h];
    if (feature.kind != ScoringFeature::Kind::kDistribution) continue;
    DistSlot d{.weight = feature.weight};
    for (const double v : p_.dist_rep[h]) d.reported.push_back(static_cast<int>(v));
    slots_.push_back(std::move(d));
  }
  // The choices: observed facts (context by context, in the order seen), then the items.
  base_mask_.reset();
  for (std::size_t c = 0; c < n; ++c) {
    if (!p_.observed[c] || p_.facts[c].empty()) continue;
    if (const int point = routes_.point_of(c); point >= 0)
      base_mask_.set(static_cast<std::size_t>(point));
    for (const auto& ex : p_.fact_expl[c]) {
      Choice ch;
      for (const auto& e : ex) ch.options.push_back(make_option(static_cast<int>(c), &e));
      choices_.push_back(std::move(ch));
    }
  }
  std::map<int, int> rank_count;
  for (const auto& u : p_.unaccounted) ++rank_count[p_.rank_of(u)];
  std::map<int, int> dup_index;
  for (std::size_t u = 0; u < p_.unaccounted.size(); ++u) {
    Choice ch;
    ch.item = static_cast<int>(u);
    const int r = p_.rank_of(p_.unaccounted[u]);
    if (rank_count[r] > 1)
      ch.dup = dup_index.emplace(r, static_cast<int>(dup_index.size())).first->second;
    for (std::size_t c = 0; c < n; ++c) {
      if (p_.observed[c]) continue;
      if (stop.stopped()) return false;
      for (const auto& e : p_.item_expl[u][c])
        ch.options.push_back(make_option(static_cast<int>(c), &e));
    }
    ch.options.push_back(make_option(-1, nullptr));
    choices_.push_back(std::move(ch));
  }
  // Each step polls the stop: at 100 shelves they take 20-40 ms together.
  if (!search_order(stop) || !prepare_refined_bound(stop)) return false;
  dup_used_.assign(n * dup_index.size(), 0);
  dup_groups_ = dup_index.size();
  if (!prepare_suffix_bounds(stop) || stop.stopped_now()) return false;
  counts_.clear();
  excess_.assign(slots_.size(), 0);
  deficit_.assign(slots_.size(), 0);
  for (std::size_t sl = 0; sl < slots_.size(); ++sl) {
    counts_.emplace_back(slots_[sl].reported.size(), 0);
    deficit_[sl] = std::accumulate(slots_[sl].reported.begin(), slots_[sl].reported.end(), 0);
  }
  ctx_items_.assign(n, 0);
  choice_.assign(choices_.size(), -1);
  placed_token_.assign(choices_.size(), -1);
  order_.assign(choices_.size(), {});
  return true;
}

// The choices are searched the least ambiguous first: those with fewer options as good as their
// best come first, so that the many equal alternatives of the ambiguous ones (an item that may be
// on any of twenty shelves) branch near the leaves, not above every other choice. The sequence
// key still takes the tokens in the choices' own order (token_order_).
bool BranchAndBound::search_order(StopCheck& stop) {
  std::vector<std::size_t> ambiguity(choices_.size(), 0);
  for (std::size_t i = 0; i < choices_.size(); ++i) {
    if (stop.stopped()) return false;
    double best = -std::numeric_limits<double>::infinity();
    for (const auto& o : choices_[i].options) best = std::max(best, o.value);
    for (const auto& o : choices_[i].options) ambiguity[i] += o.value >= best - kTie ? 1 : 0;
  }
  std::vector<std::size_t> by(choices_.size());
  std::iota(by.begin(), by.end(), 0);
  std::stable_sort(by.begin(), by.end(),
                   [&](std::size_t a, std::size_t b) { return ambiguity[a] < ambiguity[b]; });
  std::vector<Choice> searched;
  token_order_.assign(choices_.size(), 0);
  rank_ = by;
  for (std::size_t i = 0; i < by.size(); ++i) {
    token_order_[by[i]] = i;
    searched.push_back(std::move(choices_[by[i]]));
  }
  choices_ = std::move(searched);
  // What the key bound needs: the points each suffix may visit, and the visit tokens.
  suffix_points_.assign(choices_.size() + 1, PointSet{});
  for (std::size_t i = choices_.size(); i-- > 0;) {
    if (stop.stopped()) return false;
    suffix_points_[i] = suffix_points_[i + 1];
    for (const auto& o : choices_[i].options)
      if (o.context >= 0)
        if (const int point = routes_.point_of(static_cast<std::size_t>(o.context)); point >= 0)
          suffix_points_[i].set(static_cast<std::size_t>(point));
  }
  visit_.clear();
  for (std::size_t c = 0; c < p_.spec.contexts.size(); ++c)
    visit_.push_back(routes_.visit_token(c));
  option_tokens_.clear();
  tokens_from_.assign(choices_.size() + 1, 0);
  for (std::size_t i = 0; i < choices_.size(); ++i) {
    tokens_from_[i] = option_tokens_.size();
    for (auto& o : choices_[i].options) {
      if (o.context < 0) continue;
      o.token_index = static_cast<int>(option_tokens_.size());
      option_tokens_.push_back({o.context, rank_[i], &o.token});
    }
  }
  tokens_from_[choices_.size()] = option_tokens_.size();
  return true;
}

// The refined bound needs one distribution feature, penalised, and at most one fact per option.
bool BranchAndBound::prepare_refined_bound(StopCheck& stop) {
  refined_ = slots_.size() == 1 && slots_.front().weight < 0.0;
  for (auto& ch : choices_)
    for (auto& o : ch.options) {
      if (o.incs.size() > 1) refined_ = false;
      if (o.incs.size() == 1) o.group = o.incs.front().second;
    }
  if (!refined_) return true;
  const double w = slots_.front().weight;
  by_group_.assign(slots_.front().reported.size(), {});
  suffix_base_.assign(choices_.size() + 1, 0.0);
  for (std::size_t i = choices_.size(); i-- > 0;) {
    if (stop.stopped()) return false;
    Choice& ch = choices_[i];
    ch.base = -std::numeric_limits<double>::infinity();
    for (const auto& o : ch.options)
      ch.base = std::max(ch.base, o.group < 0 ? o.value : o.value + w);
    std::map<int, double> best;
    for (const auto& o : ch.options)
      if (o.group >= 0 && o.value - w > ch.base)
        best[o.group] = std::max(best.count(o.group) ? best[o.group] : 0.0, o.value - w - ch.base);
    ch.gains.assign(best.begin(), best.end());
    std::stable_sort(ch.gains.begin(), ch.gains.end(),
                     [](const auto& a, const auto& b) { return a.second > b.second; });
    for (const auto& [g, gain] : ch.gains)
      by_group_[static_cast<std::size_t>(g)].push_back({gain, i, 0});
    suffix_base_[i] = suffix_base_[i + 1] + ch.base;
  }
  for (auto& list : by_group_) {
    if (stop.stopped_now()) return false;
    std::sort(list.begin(), list.end(), [](const GroupGain& a, const GroupGain& b) {
      return a.gain != b.gain ? a.gain > b.gain : a.choice < b.choice;
    });
    for (std::size_t end = list.size(); end > 0;) {
      std::size_t start = end - 1;
      while (start > 0 && list[start - 1].gain == list[end - 1].gain) --start;
      for (std::size_t k = start; k < end; ++k) list[k].run_end = end;
      end = start;
    }
  }
  return true;
}

std::size_t BranchAndBound::from_choice(const std::vector<GroupGain>& list, std::size_t at,
                                        std::size_t i) {
  while (at < list.size() && list[at].choice < i) {
    const auto run_end = list.begin() + static_cast<std::ptrdiff_t>(list[at].run_end);
    at = static_cast<std::size_t>(
        std::lower_bound(list.begin() + static_cast<std::ptrdiff_t>(at), run_end, i,
                         [](const GroupGain& e, std::size_t c) { return e.choice < c; }) -
        list.begin());
  }
  return at;
}

// Suffix bounds: best value and most facts still to come, from each choice on.
bool BranchAndBound::prepare_suffix_bounds(StopCheck& stop) {
  const std::size_t m = choices_.size();
  suffix_value_.assign(m + 1, 0.0);
  suffix_facts_.assign(slots_.size(), std::vector<int>(m + 1, 0));
  for (std::size_t i = m; i-- > 0;) {
    if (stop.stopped()) return false;
    double best = -std::numeric_limits<double>::infinity();
    std::vector<int> most(slots_.size(), 0);
    for (const auto& o : choices_[i].options) {
      best = std::max(best, o.value);
      std::vector<int> cnt(slots_.size(), 0);
      for (const auto& [sl, g] : o.incs) ++cnt[static_cast<std::size_t>(sl)];
      for (std::size_t sl = 0; sl < slots_.size(); ++sl) most[sl] = std::max(most[sl], cnt[sl]);
    }
    suffix_value_[i] = suffix_value_[i + 1] + best;
    for (std::size_t sl = 0; sl < slots_.size(); ++sl)
      suffix_facts_[sl][i] = suffix_facts_[sl][i + 1] + most[sl];
  }
  return true;
}

// Each context's segment string under an assignment: its visit token, then its actions' tokens.
std::pair<std::vector<int>, std::string> BranchAndBound::smallest_key(
    const std::vector<int>& choice, const PointSet& W, double route_min) {
  std::vector<std::string> segment(p_.spec.contexts.size());
  for (std::size_t c = 0; c < segment.size(); ++c) segment[c] = routes_.visit_token(c);
  for (const std::size_t i : token_order_) {
    const Option& o = choices_[i].options[static_cast<std::size_t>(choice[i])];
    if (o.context >= 0) segment[static_cast<std::size_t>(o.context)] += o.token;
  }
  auto [points, key] = routes_.smallest_key(segment, W, route_min);
  std::vector<int> contexts;  // in time order, the end last
  contexts.reserve(points.size() + 1);
  for (const int point : points)
    contexts.push_back(routes_.context_of(static_cast<std::size_t>(point)));
  if (routes_.end() >= 0) contexts.push_back(routes_.end());
  return {std::move(contexts), std::move(key)};
}

// Whether a completion of choices [next, m) may have a smaller key than the incumbent's (which
// visits the same contexts).
bool BranchAndBound::key_may_beat(std::size_t next) {
  const std::string& key = incumbent_key();
  placed_tokens_.clear();
  for (std::size_t s = 0; s < next; ++s)
    if (const int t = placed_token_[s]; t >= 0)
      placed_tokens_.push_back(option_tokens_[static_cast<std::size_t>(t)]);
  const std::span<const KeyBound::Token> possible(
      option_tokens_.begin() + static_cast<std::ptrdiff_t>(tokens_from_[next]),
      option_tokens_.end());
  return key_bound_.may_beat(key, inc_.order, visit_, placed_tokens_, possible);
}

double BranchAndBound::incumbent_route() {
  if (!inc_.route_known) {
    const double route = routes_.min_route(inc_.mask);
    if (halted()) return route;  // stopped: unknown still
    inc_.route = route;
    inc_.route_known = true;
  }
  return inc_.route;
}

const std::string& BranchAndBound::incumbent_key() {
  if (!inc_.key_known) {
    auto [order, key] = smallest_key(inc_.choice, inc_.mask, incumbent_route());
    if (halted()) return inc_.key;  // stopped: no key (nor route) to keep
    inc_.order = std::move(order);
    inc_.key = std::move(key);
    inc_.key_known = true;
  }
  return inc_.key;
}

// The search's inner loop, marked inline so that branch() keeps them in its body.
inline double BranchAndBound::distribution_score() const {
  double s = 0.0;
  for (std::size_t sl = 0; sl < slots_.size(); ++sl)
    s += slots_[sl].weight * (excess_[sl] + deficit_[sl]);
  return s;
}

// The best score any completion of choices [i, m) can reach from here.
inline double BranchAndBound::bound(std::size_t i) const {
  double ub = value_ + suffix_value_[i];
  for (std::size_t sl = 0; sl < slots_.size(); ++sl) {
    const double w = slots_[sl].weight;
    const int M = suffix_facts_[sl][i];
    const int lo = excess_[sl] + std::max(0, deficit_[sl] - M), hi = excess_[sl] + deficit_[sl] + M;
    ub += w * (w < 0.0 ? lo : hi);
  }
  return ub;
}

// A tighter bound with one penalised distribution feature w < 0: every remaining choice either
// adds to a group still short of its report (its value - w) or not (its value + w when it adds
// a fact, its value when not). Deficits only shrink, so at most deficit_g choices gain in group
// g, and at most the total deficit gain at all: the bound takes the better of the two caps.
// - Per group short of its report: its deficit's dearest gains among the choices from i on, read
//   from the group's list (the choices before i skipped by halving).
// - Overall: each choice from i on at its dearest gain in a group short of its report (the first
//   such in its gains, which are dearest first), and the total deficit's dearest of those.
// Both read only what they take, and a choice's gains up to its first group still short: at 100
// shelves an item gains in every shelf's group, and reading every gain at every node was most
// of the diagnosis.
double BranchAndBound::refined_bound(std::size_t i) {
  const auto& cnt = counts_.front();
  const auto& rep = slots_.front().reported;
  double per_group = 0.0;
  for (std::size_t g = 0; g < rep.size(); ++g) {
    if (cnt[g] >= rep[g]) continue;
    const auto& list = by_group_[g];
    int left = rep[g] - cnt[g];
    for (std::size_t at = from_choice(list, 0, i); at < list.size() && left > 0;
         at = from_choice(list, at + 1, i)) {
      per_group += list[at].gain;
      --left;
    }
  }
  gains_.clear();
  for (std::size_t j = i; j < choices_.size(); ++j)
    for (const auto& [g, gain] : choices_[j].gains)
      if (cnt[static_cast<std::size_t>(g)] < rep[static_cast<std::size_t>(g)]) {
        gains_.push_back(gain);
        break;
      }
  double overall = 0.0;
  const auto n = std::min(gains_.size(), static_cast<std::size_t>(std::max(0, deficit_.front())));
  if (n > 0 && n < gains_.size())
    std::nth_element(gains_.begin(), gains_.begin() + static_cast<std::ptrdiff_t>(n - 1),
                     gains_.end(), std::greater<>());
  overall = std::accumulate(gains_.begin(), gains_.begin() + static_cast<std::ptrdiff_t>(n), 0.0);
  return value_ + slots_.front().weight * (excess_.front() + deficit_.front()) + suffix_base_[i] +
         std::min(per_group, overall);
}

inline void BranchAndBound::apply(const Option& o, int sign) {
  value_ += sign * o.value;
  for (const auto& [sl, g] : o.incs) {
    const auto usl = static_cast<std::size_t>(sl);
    int& h = counts_[usl][static_cast<std::size_t>(g)];
    const int r = slots_[usl].reported[static_cast<std::size_t>(g)];
    if (sign > 0) {
      if (h < r)
        --deficit_[usl];
      else
        ++excess_[usl];
      ++h;
    } else {
      --h;
      if (h < r)
        ++deficit_[usl];
      else
        --excess_[usl];
    }
  }
}

void BranchAndBound::leaf() {
  ++leaves_;
  const double s = value_ + distribution_score();
  if (!have_inc_ || s > inc_.score + kTie) {
    if (!have_inc_) stop_->answered();
    inc_ = Incumbent{.score = s, .choice = choice_, .mask = mask_};
    have_inc_ = true;
    return;
  }
  if (s < inc_.score - kTie) return;
  // A tie on score: the shorter route wins, so this one is needed only up to the incumbent's.
  const double rb = incumbent_route();
  const double r = routes_.min_route(mask_, rb + kTie);
  if (r == ShortestPaths::kNone) return;  // longer than the incumbent's (or stopped)
  if (r < rb - kTie) {
    inc_ = Incumbent{.score = s, .choice = choice_, .mask = mask_, .route = r, .route_known = true};
    return;
  }
  auto [order, key] = smallest_key(choice_, mask_, r);
  if (halted()) return;  // stopped while it was rebuilt: no key to compare
  if (key < incumbent_key())
    inc_ = Incumbent{.score = s,
                     .choice = choice_,
                     .mask = mask_,
                     .route = r,
                     .route_known = true,
                     .key = std::move(key),
                     .order = std::move(order),
                     .key_known = true};
}

inline bool BranchAndBound::allowed(const Choice& ch, const Option& o) const {
  if (ch.dup < 0 || o.context < 0) return true;
  return !dup_used_[static_cast<std::size_t>(o.context) * dup_groups_ +
                    static_cast<std::size_t>(ch.dup)];
}

inline void BranchAndBound::place(const Choice& ch, const Option& o, int sign) {
  apply(o, sign);
  if (ch.item < 0 || o.context < 0) return;
  const auto c = static_cast<std::size_t>(o.context);
  if (ch.dup >= 0) dup_used_[c * dup_groups_ + static_cast<std::size_t>(ch.dup)] = sign > 0 ? 1 : 0;
  ctx_items_[c] += sign;
  const auto point = static_cast<std::size_t>(routes_.point_of(c));
  if (ctx_items_[c] > 0)
    mask_.set(point);
  else
    mask_.reset(point);
}

void BranchAndBound::branch(std::size_t i) {
  if (stop_->stopped()) return;
  if (budget_ > 0 && stats_.expanded >= budget_) {
    over_budget_ = true;
    return;
  }
  ++stats_.expanded;
  if (i == choices_.size()) return leaf();
  const Choice& ch = choices_[i];
  // Best first: each option's value given the counts so far.
  auto& order = order_[i];  // sized in prepare: the recursion must not reallocate it
  order.clear();
  for (std::size_t k = 0; k < ch.options.size(); ++k) {
    const Option& o = ch.options[k];
    if (!allowed(ch, o)) continue;
    apply(o, +1);
    order.emplace_back(value_ + distribution_score(), k);
    apply(o, -1);
  }
  std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second < b.second;
  });
  for (const auto& entry : order) {
    // Stopped (polled at every option: one may cost a refined bound over every later choice):
    // below the root, the bound the parent took for this node covers every sibling left.
    stop_->stopped();
    if (i > 0 && halted()) break;
    const std::size_t k = entry.second;
    const Option& o = ch.options[k];
    place(ch, o, +1);
    choice_[i] = static_cast<int>(k);
    placed_token_[i] = o.token_index;
    ++stats_.generated;
    double ub = bound(i + 1);
    if (halted()) {  // at the root: each child's plain bound, nothing more
      unexplored_ = std::max(unexplored_, ub);
      place(ch, o, -1);
      continue;
    }
    if (refined_ && have_inc_ && ub >= inc_.score - kTie) ub = std::min(ub, refined_bound(i + 1));
    bool cut = have_inc_ && ub < inc_.score - kTie;
    if (!cut && have_inc_ && routes_.metric() && ub <= inc_.score + kTie) {
      cut = !routes_.route_within(mask_, incumbent_route() + kTie);
    }
    if (!cut && have_inc_ && ub <= inc_.score + kTie && mask_ == inc_.mask &&
        (suffix_points_[i + 1] & ~mask_).none())
      cut = !key_may_beat(i + 1);
    if (!cut) branch(i + 1);
    // Stopped: this subtree (whatever of it was left) is unexplored.
    if (halted()) unexplored_ = std::max(unexplored_, ub);
    place(ch, o, -1);
  }
  choice_[i] = -1;
}

bool BranchAndBound::run(StopCheck& stop, std::size_t budget) {
  stop_ = &stop;
  budget_ = budget;
  over_budget_ = false;
  routes_.set_stop(&stop);
  mask_ = base_mask_;
  root_bound_ = bound(0);
  branch(0);
  if (have_inc_ && !halted()) incumbent_key();  // the chosen order
  routes_.set_stop(nullptr);
  const bool done = !halted();
  stop_ = nullptr;
  if (!done) {
    // Stopped: the incumbent is the answer, its contexts in the order of a good route (not
    // proven the shortest) unless its key was known already.
    if (have_inc_ && !inc_.key_known) {
      inc_.order.clear();
      for (const int point : routes_.good_order(inc_.mask))
        inc_.order.push_back(routes_.context_of(static_cast<std::size_t>(point)));
      if (routes_.end() >= 0) inc_.order.push_back(routes_.end());
    }
    return false;
  }
  // Every assignment is a hypothesis, so this cannot happen.
  if (!have_inc_) throw std::logic_error("diagnosis: the exact search found no assignment");
  return true;
}

std::optional<double> BranchAndBound::score_found() const {
  if (!have_inc_) return std::nullopt;
  return inc_.score;
}

double BranchAndBound::root_bound() const {
  return bound(0);
}

double BranchAndBound::score_bound() const {
  if (!have_inc_ && unexplored_ == -std::numeric_limits<double>::infinity()) return root_bound_;
  return std::max(have_inc_ ? inc_.score : unexplored_, unexplored_);
}

Path BranchAndBound::chosen_path(std::vector<int>& placed) {
  const std::vector<int>& contexts_in_time = inc_.order;
  std::vector<Path> segment(p_.spec.contexts.size());
  for (const std::size_t i : token_order_) {
    const Option& o = choices_[i].options[static_cast<std::size_t>(inc_.choice[i])];
    if (o.context >= 0)
      segment[static_cast<std::size_t>(o.context)].push_back(
          Step{.e = o.e, .context = o.context, .item = choices_[i].item});
  }
  Path path;
  placed.assign(p_.unaccounted.size(), -1);
  for (auto c = contexts_in_time.rbegin(); c != contexts_in_time.rend(); ++c) {
    const auto& seg = segment[static_cast<std::size_t>(*c)];
    for (auto s = seg.rbegin(); s != seg.rend(); ++s) {
      path.push_back(*s);
      if (s->item >= 0) placed[static_cast<std::size_t>(s->item)] = s->context;
    }
    path.push_back(Step{.context = *c});
  }
  return path;
}

std::size_t BranchAndBound::memory_bytes() const {
  return routes_.memory_bytes() + choices_.size() * sizeof(Choice);
}

}  // namespace situate::diagnosis
