#include "eval/mot_metrics.h"

#include <dlib/optimization/max_cost_assignment.h>

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>
#include <utility>

#include "common/options_check.h"

namespace stereoped::eval {
namespace {

double Iou(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double i = (a & b).area();
  const double u = a.area() + b.area() - i;
  return u > 0 ? i / u : 0.0;
}

// Pairs (a, b) with IoU >= min_iou, one to one, maximising the summed IoU (Hungarian method).
std::vector<std::pair<int, int>> MatchByIou(const std::vector<cv::Rect2d>& a,
                                            const std::vector<cv::Rect2d>& b, double min_iou) {
  std::vector<std::pair<int, int>> out;
  if (a.empty() || b.empty()) return out;
  const long n = static_cast<long>(std::max(a.size(), b.size()));
  dlib::matrix<long> value(n, n);
  value = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    for (size_t j = 0; j < b.size(); ++j) {
      const double iou = Iou(a[i], b[j]);
      if (iou >= min_iou)
        value(static_cast<long>(i), static_cast<long>(j)) = 1 + std::lround(iou * 1e4);
    }
  }
  const std::vector<long> assignment = dlib::max_cost_assignment(value);
  for (size_t i = 0; i < a.size(); ++i) {
    const long j = assignment[i];
    if (j < static_cast<long>(b.size()) && value(static_cast<long>(i), j) > 0) {
      out.emplace_back(static_cast<int>(i), static_cast<int>(j));
    }
  }
  return out;
}

}  // namespace

void MotOptions::Check() const {
  const common::Violation violated("MotOptions");
  if (!(match_iou > 0 && match_iou <= 1)) violated("match_iou", match_iou, "in (0, 1]");
  if (!(link_iou > 0 && link_iou <= 1)) violated("link_iou", link_iou, "in (0, 1]");
  if (!(min_height_px >= 0)) violated("min_height_px", min_height_px, ">= 0");
}

std::vector<TrackFrame> LinkAnnotations(const std::vector<TrackFrame>& annotations,
                                        double link_iou) {
  std::vector<TrackFrame> out = annotations;
  int next = 1;
  for (size_t f = 0; f < out.size(); ++f) {
    for (TrackBox& b : out[f].boxes) b.id = -1;
    if (f > 0) {
      std::vector<cv::Rect2d> prev, cur;
      for (const TrackBox& b : out[f - 1].boxes) prev.push_back(b.box);
      for (const TrackBox& b : out[f].boxes) cur.push_back(b.box);
      for (const auto& [i, j] : MatchByIou(prev, cur, link_iou)) {
        out[f].boxes[j].id = out[f - 1].boxes[i].id;
      }
    }
    for (TrackBox& b : out[f].boxes) {
      if (b.id < 0) b.id = next++;
    }
  }
  return out;
}

MotResult EvaluateTracks(const std::vector<TrackFrame>& truth,
                         const std::vector<TrackFrame>& hypotheses, const MotOptions& o) {
  o.Check();
  std::map<std::string, const TrackFrame*> hyp_by_name;
  for (const TrackFrame& f : hypotheses) hyp_by_name[f.name] = &f;
  MotResult r;
  std::map<int, int> last_match;    // person -> the track that last covered them
  std::map<int, bool> was_tracked;  // person -> covered when last seen
  std::set<int> people;
  double iou_sum = 0;
  // For the identity measures: per (person, track) the frames where the track covers the person,
  // and the counts of real ground truth and of hypotheses not on ignore people.
  std::map<std::pair<int, int>, int> co;
  int gt_total = 0, hyp_total = 0;
  for (const TrackFrame& t : truth) {
    const auto h = hyp_by_name.find(t.name);
    if (h == hyp_by_name.end()) continue;
    ++r.frames;
    const std::vector<TrackBox>& hyps = h->second->boxes;
    std::vector<bool> hyp_used(hyps.size(), false), hyp_on_ignore(hyps.size(), false);
    std::vector<int> gt_hyp(t.boxes.size(), -1);
    // Keep last frame's correspondences that still hold.
    for (size_t g = 0; g < t.boxes.size(); ++g) {
      const auto m = last_match.find(t.boxes[g].id);
      if (m == last_match.end()) continue;
      for (size_t k = 0; k < hyps.size(); ++k) {
        if (!hyp_used[k] && hyps[k].id == m->second &&
            Iou(t.boxes[g].box, hyps[k].box) >= o.match_iou) {
          gt_hyp[g] = static_cast<int>(k);
          hyp_used[k] = true;
          break;
        }
      }
    }
    // The rest: one to one by IoU.
    std::vector<int> gi, hi;
    std::vector<cv::Rect2d> ga, ha;
    for (size_t g = 0; g < t.boxes.size(); ++g) {
      if (gt_hyp[g] < 0) {
        gi.push_back(static_cast<int>(g));
        ga.push_back(t.boxes[g].box);
      }
    }
    for (size_t k = 0; k < hyps.size(); ++k) {
      if (!hyp_used[k]) {
        hi.push_back(static_cast<int>(k));
        ha.push_back(hyps[k].box);
      }
    }
    for (const auto& [a, b] : MatchByIou(ga, ha, o.match_iou)) {
      gt_hyp[gi[a]] = hi[b];
      hyp_used[hi[b]] = true;
    }
    for (size_t g = 0; g < t.boxes.size(); ++g) {
      const TrackBox& p = t.boxes[g];
      const bool ignore = p.box.height < o.min_height_px;
      const int k = gt_hyp[g];
      if (ignore) {
        if (k >= 0) hyp_on_ignore[k] = true;
        continue;
      }
      ++r.ground_truth;
      ++gt_total;
      people.insert(p.id);
      if (k < 0) {
        ++r.misses;
        if (was_tracked.count(p.id)) was_tracked[p.id] = false;
        continue;
      }
      ++r.matches;
      iou_sum += Iou(p.box, hyps[k].box);
      const auto m = last_match.find(p.id);
      if (m != last_match.end() && m->second != hyps[k].id) ++r.id_switches;
      const auto w = was_tracked.find(p.id);
      if (w != was_tracked.end() && !w->second) ++r.fragmentations;
      was_tracked[p.id] = true;
      last_match[p.id] = hyps[k].id;
    }
    for (size_t k = 0; k < hyps.size(); ++k) {
      if (hyp_on_ignore[k]) continue;
      ++r.hypotheses;
      ++hyp_total;
      if (!hyp_used[k]) ++r.false_positives;
    }
    // Co-occurrences for the identity measures (each real person with each track box it
    // overlaps by match_iou in this frame).
    for (const TrackBox& p : t.boxes) {
      if (p.box.height < o.min_height_px) continue;
      for (size_t k = 0; k < hyps.size(); ++k) {
        if (!hyp_on_ignore[k] && Iou(p.box, hyps[k].box) >= o.match_iou) ++co[{p.id, hyps[k].id}];
      }
    }
  }
  if (r.frames == 0) {
    throw std::invalid_argument(
        "EvaluateTracks: no frame of the tracks is named in the annotations");
  }
  r.people = static_cast<int>(people.size());
  r.mota =
      r.ground_truth > 0
          ? 1.0 - static_cast<double>(r.misses + r.false_positives + r.id_switches) / r.ground_truth
          : 0.0;
  r.motp = r.matches > 0 ? iou_sum / r.matches : 0.0;
  // IDF1: the one-to-one person <-> track assignment with the most co-occurring frames.
  std::vector<int> gids(people.begin(), people.end()), hids;
  {
    std::set<int> h;
    for (const auto& [key, n] : co) h.insert(key.second);
    hids.assign(h.begin(), h.end());
  }
  if (!gids.empty() && !hids.empty()) {
    const long n = static_cast<long>(std::max(gids.size(), hids.size()));
    dlib::matrix<long> value(n, n);
    value = 0;
    for (size_t a = 0; a < gids.size(); ++a) {
      for (size_t b = 0; b < hids.size(); ++b) {
        const auto it = co.find({gids[a], hids[b]});
        if (it != co.end()) value(static_cast<long>(a), static_cast<long>(b)) = it->second;
      }
    }
    const std::vector<long> assignment = dlib::max_cost_assignment(value);
    for (size_t a = 0; a < gids.size(); ++a) {
      r.idtp += static_cast<int>(value(static_cast<long>(a), assignment[a]));
    }
  }
  r.idfn = gt_total - r.idtp;
  r.idfp = hyp_total - r.idtp;
  r.idp = hyp_total > 0 ? static_cast<double>(r.idtp) / hyp_total : 0.0;
  r.idr = gt_total > 0 ? static_cast<double>(r.idtp) / gt_total : 0.0;
  r.idf1 = (2 * r.idtp + r.idfp + r.idfn) > 0 ? 2.0 * r.idtp / (2 * r.idtp + r.idfp + r.idfn) : 0.0;
  return r;
}

}  // namespace stereoped::eval
