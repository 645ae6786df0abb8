#include "robot/vision/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <utility>

#include "robot/vision/package.hpp"

namespace situate::vision {

namespace {

constexpr double kDeg = CV_PI / 180.0;

cv::Scalar wood(cv::RNG& rng, int v) {
  cv::Mat px(1, 1, CV_8UC3, cv::Scalar(rng.uniform(10, 22), rng.uniform(90, 160), v));
  cv::cvtColor(px, px, cv::COLOR_HSV2BGR);
  const auto c = px.at<cv::Vec3b>(0, 0);
  return {static_cast<double>(c[0]), static_cast<double>(c[1]), static_cast<double>(c[2])};
}

// Draws a filled polygon both on the frame and, as `label`, on the label map.
void cover(cv::Mat& img, cv::Mat& labels, const std::vector<cv::Point>& poly,
           const cv::Scalar& colour) {
  const std::vector<std::vector<cv::Point>> polys{poly};
  cv::fillPoly(img, polys, colour, cv::LINE_AA);
  cv::fillPoly(labels, polys, cv::Scalar(255));
}

void cover_rect(cv::Mat& img, cv::Mat& labels, cv::Rect r, const cv::Scalar& colour) {
  cover(img, labels, {r.tl(), {r.x + r.width, r.y}, r.br(), {r.x, r.y + r.height}}, colour);
}

}  // namespace

ShelfRenderer::ShelfRenderer(cv::Size size) : size_(size) {}

const cv::Mat& ShelfRenderer::design(const std::string& name) {
  auto it = designs_.find(name);
  if (it == designs_.end()) it = designs_.emplace(name, package_design(name)).first;
  return it->second;
}

Frame ShelfRenderer::render(const std::vector<std::string>& items, std::uint64_t seed,
                            const RenderOptions& options) {
  // Strangers go among the items at positions of their own.
  cv::RNG order(seed ^ 0x9e3779b97f4a7c15ull);
  std::vector<std::string> names = items;
  std::vector<bool> stranger(items.size(), false);
  for (const auto& s : options.strangers) {
    const int at = order.uniform(0, static_cast<int>(names.size()) + 1);
    names.insert(names.begin() + at, s);
    stranger.insert(stranger.begin() + at, true);
  }
  // Redraw until no package is covered beyond the limit; the last tries have no occluders,
  // and without occluders packages never overlap, so this ends.
  for (std::uint64_t attempt = 0;; ++attempt) {
    cv::RNG rng(seed * 0x100000001b3ull + attempt * 0x9e3779b97f4a7c15ull + 1);
    Frame f;
    if (draw(f, names, rng, options, options.occluders && attempt < 4)) {
      for (std::size_t i = 0; i < f.packages.size(); ++i) f.packages[i].stranger = stranger[i];
      return f;
    }
  }
}

bool ShelfRenderer::draw(Frame& frame, const std::vector<std::string>& names, cv::RNG& rng,
                         const RenderOptions& options, bool occluders) {
  const int W = size_.width, H = size_.height;
  cv::Mat img(size_, CV_8UC3), labels(size_, CV_8U, cv::Scalar(0));

  // The back panel (painted planks), the shelf above and the board the packages stand on.
  const int grey = rng.uniform(150, 215);
  img.setTo(cv::Scalar(grey - rng.uniform(0, 25), grey - rng.uniform(0, 15), grey));
  const cv::Scalar seam(grey * 0.8, grey * 0.8, grey * 0.8);
  for (int x = rng.uniform(0, 120); x < W; x += rng.uniform(110, 170))
    cv::line(img, {x, 0}, {x, H}, seam, 2);
  const int top_h = rng.uniform(18, 45);
  cv::rectangle(img, {0, 0}, {W, top_h}, wood(rng, rng.uniform(70, 110)), cv::FILLED);
  cv::line(img, {0, top_h}, {W, top_h}, wood(rng, 190), 2);
  const int board_y = rng.uniform(395, 440);
  const cv::Scalar board = wood(rng, rng.uniform(120, 175));

  // Packages: slots left to right, each with its own scale, lean, perspective and light.
  const std::size_t n = names.size();
  const double margin = 14.0;
  const double slot = n ? (W - 2 * margin) / static_cast<double>(n) : 0.0;
  const bool overlap = occluders && rng.uniform(0.0, 1.0) < 0.4;
  std::vector<std::vector<cv::Point2f>> quads(n);
  std::vector<cv::Mat> lit(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double room = board_y - top_h - 12.0;
    const double aspect = static_cast<double>(kPackageWidth) / kPackageHeight;
    double h = std::min(rng.uniform(170.0, 290.0), room);
    h = std::min(h, slot / aspect / (overlap ? 0.85 : 1.0));
    const double w = h * aspect;
    const double lean = rng.uniform(-12.0, 12.0) * kDeg;
    const double yaw = rng.uniform(-0.15, 0.15), pitch_f = rng.uniform(-0.10, 0.10);
    double cx = margin + slot * (static_cast<double>(i) + 0.5) + rng.uniform(-0.06, 0.06) * slot;
    if (overlap && n > 1) cx += (i % 2 == 0 ? 1 : -1) * rng.uniform(0.0, 0.22) * slot;
    const double bottom = board_y + rng.uniform(-3.0, 5.0);
    std::vector<cv::Point2f> q;
    for (const auto& [sx, sy] :
         std::array<std::pair<double, double>, 4>{{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}}) {
      double x = sx * w / 2 * (1 + sy * pitch_f), y = sy * h / 2 * (1 - sx * yaw);
      x += rng.uniform(-0.025, 0.025) * h;
      y += rng.uniform(-0.025, 0.025) * h;
      const double rx = x * std::cos(lean) - y * std::sin(lean),
                   ry = x * std::sin(lean) + y * std::cos(lean);
      q.emplace_back(static_cast<float>(cx + rx), static_cast<float>(bottom - h / 2 + ry));
    }
    if (!occluders) {
      // Without occluders nothing may cover anything: shrink into the slot if needed.
      const cv::Rect2f b = cv::boundingRect(q);
      const double lo = margin + slot * static_cast<double>(i) + 2, hi = lo + slot - 4;
      const double k = std::min(1.0, std::min((cx - lo) / std::max(1e-3, cx - b.x),
                                              (hi - cx) / std::max(1e-3, b.x + b.width - cx)));
      for (auto& p : q)
        p = {static_cast<float>(cx + (p.x - cx) * k),
             static_cast<float>(bottom - (bottom - p.y) * k)};
    }
    quads[i] = q;
    design(names[i]).convertTo(lit[i], CV_8UC3, rng.uniform(0.70, 1.25), rng.uniform(-20.0, 20.0));
  }
  std::vector<std::size_t> draw_order(n);
  for (std::size_t i = 0; i < n; ++i) draw_order[i] = i;
  if (overlap)
    for (std::size_t i = n; i > 1; --i)
      std::swap(draw_order[i - 1],
                draw_order[static_cast<std::size_t>(rng.uniform(0, static_cast<int>(i)))]);
  const std::vector<cv::Point2f> corners{
      {0, 0}, {kPackageWidth, 0}, {kPackageWidth, kPackageHeight}, {0, kPackageHeight}};
  const cv::Rect whole(0, 0, W, H);
  for (const std::size_t i : draw_order) {
    const cv::Rect roi = cv::boundingRect(quads[i]) & whole;
    if (roi.empty()) continue;
    std::vector<cv::Point2f> local;
    for (const auto& p : quads[i])
      local.emplace_back(p.x - static_cast<float>(roi.x), p.y - static_cast<float>(roi.y));
    const cv::Mat hom = cv::getPerspectiveTransform(corners, local);
    cv::Mat patch, mask;
    cv::warpPerspective(lit[i], patch, hom, roi.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
    cv::warpPerspective(cv::Mat(lit[i].size(), CV_8U, cv::Scalar(255)), mask, hom, roi.size(),
                        cv::INTER_NEAREST, cv::BORDER_CONSTANT);
    patch.copyTo(img(roi), mask);
    labels(roi).setTo(cv::Scalar(static_cast<double>(i + 1)), mask);
  }

  // The board in front (it hides the packages' bottom edge a little) and its price tags.
  cover_rect(img, labels, {0, board_y, W, H - board_y}, board);
  for (int k = 0; k < 4; ++k) {
    const int y = board_y + rng.uniform(6, 20) + k * 9;
    if (y < H) cv::line(img, {0, y}, {W, y + rng.uniform(-3, 4)}, board * 0.85, 1, cv::LINE_AA);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const int x = cvRound(margin + slot * (static_cast<double>(i) + 0.5)) - 26;
    const int y = board_y + rng.uniform(10, 18);
    cv::rectangle(img, {x, y}, {x + 52, y + 24}, cv::Scalar(235, 245, 250), cv::FILLED);
    cv::putText(img, std::to_string(rng.uniform(1, 9)) + "." + std::to_string(rng.uniform(10, 99)),
                {x + 5, y + 18}, cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(20, 20, 160), 1,
                cv::LINE_AA);
  }

  const double big = options.occluder_scale;
  if (occluders && n > 0 && rng.uniform(0.0, 1.0) < 0.65) {
    const int kinds = rng.uniform(1, 3);
    for (int k = 0; k < kinds; ++k) {
      switch (rng.uniform(0, 3)) {
        case 0: {  // a price card hanging in front of a package
          const int cw = std::min(W - 1, cvRound(rng.uniform(40, 95) * big));
          const int ch = std::min(board_y - top_h - 1, cvRound(rng.uniform(28, 62) * big));
          const int x = rng.uniform(0, W - cw), y = rng.uniform(top_h, board_y - ch);
          const cv::Scalar paper =
              rng.uniform(0, 2) ? cv::Scalar(40, 230, 250) : cv::Scalar(245, 245, 245);
          cover_rect(img, labels, {x, y, cw, ch}, paper);
          cv::rectangle(img, {x, y}, {x + cw, y + ch}, cv::Scalar(20, 20, 200), 2);
          cv::putText(img, rng.uniform(0, 2) ? "SALE" : "2x1", {x + 5, y + ch / 2 + 7},
                      cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(20, 20, 200), 2, cv::LINE_AA);
          break;
        }
        case 1: {  // a higher lip on the board
          const int lip = std::min(board_y - top_h, cvRound(rng.uniform(12, 70) * big));
          cover_rect(img, labels, {0, board_y - lip, W, lip}, board * 0.9);
          cv::line(img, {0, board_y - lip}, {W, board_y - lip}, board * 1.2, 2);
          break;
        }
        default: {  // the gripper reaching in from a side
          const bool left = rng.uniform(0, 2) == 0;
          const int len = std::min(W, cvRound(rng.uniform(70, 210) * big)),
                    y = rng.uniform(top_h + 20, board_y - 60);
          const int t = cvRound(rng.uniform(26, 48) * big);
          const int x0 = left ? 0 : W - len;
          const cv::Scalar metal(rng.uniform(55, 95), rng.uniform(55, 95), rng.uniform(60, 100));
          cover_rect(img, labels, {x0, y, len, t}, metal);
          const int tip = left ? len : W - len;
          cover_rect(img, labels, {left ? tip - 14 : tip, y - 18, 14, 18}, metal * 0.8);
          cover_rect(img, labels, {left ? tip - 14 : tip, y + t, 14, 18}, metal * 0.8);
          cv::line(img, {x0, y + t / 2}, {x0 + len, y + t / 2}, metal * 1.4, 2);
        }
      }
    }
  }

  // What is visible of each package; a frame with one covered beyond the limit is redrawn.
  frame.packages.clear();
  for (std::size_t i = 0; i < n; ++i) {
    cv::Mat mine;
    cv::compare(labels, cv::Scalar(static_cast<double>(i + 1)), mine, cv::CMP_EQ);
    const double area = std::max(1.0, cv::contourArea(quads[i]));
    const double occluded = std::clamp(1.0 - cv::countNonZero(mine) / area, 0.0, 1.0);
    if (occluded > options.max_occlusion) return false;
    frame.packages.push_back(
        {names[i], {quads[i][0], quads[i][1], quads[i][2], quads[i][3]}, occluded, false});
  }

  // The light across the scene (a gain in 1/128ths, in 8 bits), the lens (blur), the sensor
  // (noise).
  const double a = rng.uniform(0.80, 1.10), bx = rng.uniform(-0.35, 0.35),
               by = rng.uniform(-0.20, 0.20);
  cv::Mat gain(size_, CV_8UC3);
  for (int y = 0; y < H; ++y) {
    auto* row = gain.ptr<cv::Vec3b>(y);
    for (int x = 0; x < W; ++x) {
      const double g =
          a + bx * (x / static_cast<double>(W) - 0.5) + by * (y / static_cast<double>(H) - 0.5);
      const auto v = cv::saturate_cast<uchar>(128.0 * g);
      row[x] = {v, v, v};
    }
  }
  cv::multiply(img, gain, img, 1.0 / 128.0);
  const double blur = rng.uniform(0.0, options.max_blur_sigma);
  if (blur > 0.3) cv::GaussianBlur(img, img, {0, 0}, blur);
  cv::Mat noise(size_, CV_16SC3);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, rng.uniform(1.0, std::max(1.0, options.max_noise_sigma)));
  cv::add(img, noise, frame.image, cv::noArray(), CV_8U);
  return true;
}

Frame ShelfRenderer::blind(std::uint64_t seed) const {
  cv::RNG rng(seed * 0x100000001b3ull + 7);
  Frame f;
  const int level = rng.uniform(2, 22);
  cv::Mat img(size_, CV_32FC3, cv::Scalar(level, level, level));
  // A faint light leak around the cover, drawn small and blurred up (cheap).
  cv::Mat leak(size_.height / 8, size_.width / 8, CV_32FC3, cv::Scalar(0, 0, 0));
  cv::circle(leak, {rng.uniform(0, leak.cols), rng.uniform(0, leak.rows)}, rng.uniform(8, 25),
             cv::Scalar(rng.uniform(5, 25), rng.uniform(5, 25), rng.uniform(5, 25)), cv::FILLED);
  cv::GaussianBlur(leak, leak, {0, 0}, 5);
  cv::resize(leak, leak, size_, 0, 0, cv::INTER_LINEAR);
  img += leak;
  cv::Mat noise(size_, CV_32FC3);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, rng.uniform(2.0, 6.0));
  img += noise;
  img.convertTo(f.image, CV_8UC3);
  return f;
}

}  // namespace situate::vision
