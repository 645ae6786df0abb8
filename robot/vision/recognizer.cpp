#include "robot/vision/recognizer.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "robot/vision/package.hpp"

namespace situate::vision {

namespace {

// Few pyramid levels: the templates come in several sizes already, and ORB's budget is shared
// out by level area, so every level less leaves more keypoints at full resolution, where
// small packages are.
cv::Ptr<cv::Feature2D> detector(const RecognizerOptions& o, int count) {
  if (o.features == Features::kSift) return cv::SIFT::create(count);
  return cv::ORB::create(count, 1.2f, o.levels, 19, 0, 2, cv::ORB::HARRIS_SCORE, 19, 12);
}

double cross(cv::Point2f a, cv::Point2f b, cv::Point2f c) {
  return static_cast<double>((b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x));
}

double length(cv::Point2f a, cv::Point2f b) {
  return std::hypot(static_cast<double>(a.x - b.x), static_cast<double>(a.y - b.y));
}

// A projected template outline that could be a package front seen by this camera: convex and
// not mirrored (every turn the same way as the template's), of a size between a tenth of a
// template and most of the frame, and with opposite sides of similar length (perspective,
// not a collapse).
bool plausible(const std::array<cv::Point2f, 4>& q, cv::Size frame) {
  for (int i = 0; i < 4; ++i)
    if (cross(q[static_cast<std::size_t>(i)], q[static_cast<std::size_t>((i + 1) % 4)],
              q[static_cast<std::size_t>((i + 2) % 4)]) <= 0)
      return false;
  const std::vector<cv::Point2f> poly(q.begin(), q.end());
  const double area = cv::contourArea(poly);
  const double tmpl = static_cast<double>(kPackageWidth) * kPackageHeight;
  if (area < 0.1 * tmpl || area > 0.6 * frame.area()) return false;
  const double top = length(q[0], q[1]), bottom = length(q[3], q[2]);
  const double left = length(q[0], q[3]), right = length(q[1], q[2]);
  auto similar = [](double a, double b) { return std::min(a, b) / std::max(a, b) > 0.5; };
  if (!similar(top, bottom) || !similar(left, right)) return false;
  const double aspect = (top + bottom) / (left + right);
  const double expected = static_cast<double>(kPackageWidth) / kPackageHeight;
  return aspect > expected / 1.6 && aspect < expected * 1.6;
}

// The appearance check: the frame brought back into the template's frame by the homography
// and compared cell by cell (normalized cross-correlation, so light does not matter). A true
// detection looks like its template wherever it is not covered; a chance alignment of a few
// generic corners (a code strip, letters two names share) does not. Returns the fraction of
// textured cells that agree.
constexpr int kCellsX = 5, kCellsY = 7;

double agreement(const cv::Mat& frame_grey, const cv::Mat& hom, const cv::Mat& templ) {
  cv::Mat back, valid;
  cv::warpPerspective(frame_grey, back, hom, templ.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                      cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::warpPerspective(cv::Mat(frame_grey.size(), CV_8U, cv::Scalar(255)), valid, hom, templ.size(),
                      cv::INTER_NEAREST | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT, cv::Scalar(0));
  const int cw = templ.cols / kCellsX, ch = templ.rows / kCellsY;
  int textured = 0, agree = 0;
  for (int cy = 0; cy < kCellsY; ++cy)
    for (int cx = 0; cx < kCellsX; ++cx) {
      const cv::Rect cell(cx * cw, cy * ch, cw, ch);
      cv::Scalar tm, ts, fm, fs;
      cv::meanStdDev(templ(cell), tm, ts);
      if (ts[0] < 8.0) continue;  // flat: says nothing either way
      ++textured;
      if (cv::countNonZero(valid(cell)) < cell.area() * 9 / 10) continue;  // outside the frame
      cv::meanStdDev(back(cell), fm, fs);
      if (fs[0] < 4.0) continue;
      cv::Mat a, b;
      templ(cell).convertTo(a, CV_32F, 1.0, -tm[0]);
      back(cell).convertTo(b, CV_32F, 1.0, -fm[0]);
      const double ncc = a.dot(b) / (ts[0] * fs[0] * cell.area());
      if (ncc > 0.5) ++agree;
    }
  return textured ? static_cast<double>(agree) / textured : 0.0;
}

// The two nearest templates' descriptors of every frame descriptor, by Hamming distance.
// OpenCV's matcher as packaged here does not use the popcnt instruction; this loop does
// (about ten times faster), and it is the bulk of recognizing a frame.
struct Nearest {
  int best = -1;
  int d1 = std::numeric_limits<int>::max(), d2 = std::numeric_limits<int>::max();
};

template <typename Popcount>
inline void nearest_two(const std::vector<std::uint64_t>& query,
                        const std::vector<std::uint64_t>& train, std::vector<Nearest>& out,
                        Popcount popcount) {
  const std::size_t rows = train.size() / 4;
  for (std::size_t q = 0; q < out.size(); ++q) {
    const std::uint64_t* a = &query[q * 4];
    Nearest n;
    for (std::size_t t = 0; t < rows; ++t) {
      const std::uint64_t* b = &train[t * 4];
      const int d = popcount(a[0] ^ b[0]) + popcount(a[1] ^ b[1]) + popcount(a[2] ^ b[2]) +
                    popcount(a[3] ^ b[3]);
      if (d < n.d1) {
        n.d2 = n.d1;
        n.d1 = d;
        n.best = static_cast<int>(t);
      } else if (d < n.d2) {
        n.d2 = d;
      }
    }
    out[q] = n;
  }
}

#if defined(__x86_64__)
__attribute__((target("popcnt"))) void nearest_two_popcnt(const std::vector<std::uint64_t>& query,
                                                          const std::vector<std::uint64_t>& train,
                                                          std::vector<Nearest>& out) {
  nearest_two(query, train, out, [](std::uint64_t x) { return __builtin_popcountll(x); });
}
#endif

// 32-byte ORB descriptors as four words each.
std::vector<std::uint64_t> words(const cv::Mat& desc) {
  std::vector<std::uint64_t> w(static_cast<std::size_t>(desc.rows) * 4);
  for (int r = 0; r < desc.rows; ++r)
    std::memcpy(&w[static_cast<std::size_t>(r) * 4], desc.ptr(r), 32);
  return w;
}

std::vector<Nearest> match_binary(const cv::Mat& query, const std::vector<std::uint64_t>& train) {
  std::vector<Nearest> out(static_cast<std::size_t>(query.rows));
  const std::vector<std::uint64_t> q = words(query);
#if defined(__x86_64__)
  if (__builtin_cpu_supports("popcnt")) {
    nearest_two_popcnt(q, train, out);
    return out;
  }
#endif
  nearest_two(q, train, out, [](std::uint64_t x) { return std::popcount(x); });
  return out;
}

std::vector<Nearest> match_float(const cv::Mat& query, const cv::Mat& train) {
  std::vector<std::vector<cv::DMatch>> knn;
  cv::BFMatcher(cv::NORM_L2).knnMatch(query, train, knn, 2);
  std::vector<Nearest> out(knn.size());
  for (std::size_t i = 0; i < knn.size(); ++i) {
    if (knn[i].size() < 2) continue;
    // Distances scaled to integers keep one ratio test for both kinds of descriptor.
    out[i] = {knn[i][0].trainIdx, static_cast<int>(knn[i][0].distance * 1000),
              static_cast<int>(knn[i][1].distance * 1000)};
  }
  return out;
}

}  // namespace

Recognizer::Recognizer(const std::vector<std::string>& items, RecognizerOptions options)
    : options_(std::move(options)), items_(items) {
  const auto det = detector(options_, options_.template_features);
  std::vector<cv::Mat> all;
  for (std::size_t t = 0; t < items_.size(); ++t) {
    // The camera's blur is in every frame; soften the template alike so corners match.
    cv::Mat img = package_design(items_[t]), grey;
    cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
    cv::GaussianBlur(grey, grey, {0, 0}, 0.8);
    Template tp;
    tp.grey = grey;
    first_.push_back(static_cast<int>(owner_.size()));
    // Features at several sizes, each with its own budget: a package far from the camera is
    // matched against keypoints found at its own scale, not the few a pyramid leaves.
    for (const double scale : options_.template_scales) {
      cv::Mat sized;
      cv::resize(grey, sized, {}, scale, scale, scale < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
      std::vector<cv::KeyPoint> kps;
      cv::Mat desc;
      det->detectAndCompute(sized, cv::noArray(), kps, desc);
      for (const auto& k : kps) tp.points.push_back(k.pt * static_cast<float>(1.0 / scale));
      for (int r = 0; r < desc.rows; ++r) owner_.push_back(static_cast<int>(t));
      if (!desc.empty()) all.push_back(desc);
    }
    templates_.push_back(std::move(tp));
  }
  if (!all.empty()) cv::vconcat(all, descriptors_);
  if (options_.features == Features::kOrb) train_words_ = words(descriptors_);
}

std::vector<Detection> Recognizer::recognize(const cv::Mat& frame) const {
  std::vector<Detection> out;
  if (frame.empty() || descriptors_.empty()) return out;
  cv::Mat grey;
  if (frame.channels() == 3)
    cv::cvtColor(frame, grey, cv::COLOR_BGR2GRAY);
  else
    grey = frame;
  std::vector<cv::KeyPoint> kps;
  cv::Mat desc;
  detector(options_, options_.frame_features)->detectAndCompute(grey, cv::noArray(), kps, desc);
  if (desc.rows < 2) return out;

  const std::vector<Nearest> nearest = options_.features == Features::kOrb
                                           ? match_binary(desc, train_words_)
                                           : match_float(desc, descriptors_);
  // Good matches per template: (template point, frame point).
  std::vector<std::vector<cv::Point2f>> from(items_.size()), to(items_.size());
  for (std::size_t q = 0; q < nearest.size(); ++q) {
    const Nearest& m = nearest[q];
    if (m.best < 0 || m.d2 == std::numeric_limits<int>::max() ||
        static_cast<double>(m.d1) >= options_.ratio * static_cast<double>(m.d2))
      continue;
    const auto t = static_cast<std::size_t>(owner_[static_cast<std::size_t>(m.best)]);
    from[t].push_back(templates_[t].points[static_cast<std::size_t>(m.best - first_[t])]);
    to[t].push_back(kps[q].pt);
  }

  const std::vector<cv::Point2f> corners{
      {0, 0}, {kPackageWidth, 0}, {kPackageWidth, kPackageHeight}, {0, kPackageHeight}};
  // Several packages of one item (three sodas on a shelf) are several homographies: after each
  // detection its inliers are set aside and RANSAC looks again in what is left.
  for (std::size_t t = 0; t < items_.size(); ++t) {
    for (std::size_t instance = 0; instance < kMaxInstances; ++instance) {
      if (static_cast<int>(from[t].size()) < options_.min_matches) break;
      cv::Mat inlier_mask;
      const cv::Mat hom = cv::findHomography(from[t], to[t], cv::RANSAC, options_.reprojection_px,
                                             inlier_mask, 2000, 0.995);
      if (hom.empty()) break;
      std::vector<cv::Point2f> rest_from, rest_to;
      int inliers = 0;
      for (int i = 0; i < inlier_mask.rows; ++i) {
        const auto k = static_cast<std::size_t>(i);
        if (inlier_mask.at<uchar>(i)) {
          ++inliers;
        } else {
          rest_from.push_back(from[t][k]);
          rest_to.push_back(to[t][k]);
        }
      }
      from[t] = std::move(rest_from);
      to[t] = std::move(rest_to);
      if (inliers < options_.min_inliers) break;
      std::vector<cv::Point2f> projected;
      cv::perspectiveTransform(corners, projected, hom);
      const std::array<cv::Point2f, 4> quad{projected[0], projected[1], projected[2], projected[3]};
      if (!plausible(quad, frame.size())) continue;
      const double by_count = 1.0 - std::exp(-static_cast<double>(inliers) / 12.0);
      const double looks = agreement(grey, hom, templates_[t].grey);
      if (looks < options_.min_agreement) continue;
      // Confidence grows with the inliers and with how much of the front looks right; a front
      // two-thirds visible is as good as a whole one.
      const double confidence = by_count * std::min(1.0, looks / 0.65);
      if (confidence < options_.min_confidence) continue;
      Detection d;
      d.item = items_[t];
      d.confidence = confidence;
      d.inliers = inliers;
      d.quad = quad;
      d.centre = (quad[0] + quad[1] + quad[2] + quad[3]) * 0.25f;
      out.push_back(std::move(d));
    }
  }
  std::sort(out.begin(), out.end(),
            [](const Detection& a, const Detection& b) { return a.confidence > b.confidence; });
  // One package front is one item: of two outlines covering the same place, the weaker goes.
  std::vector<Detection> kept;
  for (auto& d : out) {
    bool clash = false;
    const std::vector<cv::Point2f> dq(d.quad.begin(), d.quad.end());
    for (const auto& k : kept) {
      const std::vector<cv::Point2f> kq(k.quad.begin(), k.quad.end());
      std::vector<cv::Point2f> inter;
      const double shared = cv::intersectConvexConvex(dq, kq, inter);
      if (shared > 0.5 * std::min(cv::contourArea(dq), cv::contourArea(kq))) clash = true;
    }
    if (!clash) kept.push_back(std::move(d));
  }
  return kept;
}

}  // namespace situate::vision
