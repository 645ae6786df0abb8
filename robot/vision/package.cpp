#include "robot/vision/package.hpp"

#include <algorithm>
#include <array>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

namespace situate::vision {

std::uint64_t name_seed(std::string_view name) {
  std::uint64_t h = 1469598103934665603ull;
  for (const char c : name) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h;
}

namespace {

// An HSV colour (h 0..180, s and v 0..255, OpenCV's ranges) as BGR.
cv::Scalar hsv(int h, int s, int v) {
  cv::Mat px(1, 1, CV_8UC3, cv::Scalar(h % 180, std::clamp(s, 0, 255), std::clamp(v, 0, 255)));
  cv::cvtColor(px, px, cv::COLOR_HSV2BGR);
  const auto c = px.at<cv::Vec3b>(0, 0);
  return {static_cast<double>(c[0]), static_cast<double>(c[1]), static_cast<double>(c[2])};
}

// A colour far in hue and brightness from `hue`, so shapes stand out (corners for features).
cv::Scalar contrasting(cv::RNG& rng, int hue, bool dark) {
  const int h = hue + 45 + rng.uniform(0, 90);
  // In grey, which is what features are found in: very dark, or pale and bright.
  return dark ? hsv(h, rng.uniform(120, 256), rng.uniform(10, 60))
              : hsv(h, rng.uniform(30, 130), rng.uniform(225, 256));
}

cv::Point point_in(cv::RNG& rng, const cv::Rect& r) {
  return {rng.uniform(r.x, r.x + r.width), rng.uniform(r.y, r.y + r.height)};
}

void star(cv::Mat& img, cv::Point c, int r, int spikes, double turn, const cv::Scalar& colour) {
  std::vector<cv::Point> pts;
  for (int i = 0; i < 2 * spikes; ++i) {
    const double a = turn + CV_PI * i / spikes;
    const double rr = (i % 2 == 0) ? r : r * 0.45;
    pts.emplace_back(c.x + cvRound(rr * std::cos(a)), c.y + cvRound(rr * std::sin(a)));
  }
  cv::fillPoly(img, std::vector<std::vector<cv::Point>>{pts}, colour, cv::LINE_AA);
}

}  // namespace

cv::Mat package_design(std::string_view name) {
  const int w = kPackageWidth, h = kPackageHeight;
  cv::RNG rng(name_seed(name));
  const int hue = rng.uniform(0, 180);
  const int value = rng.uniform(150, 235);
  cv::Mat img(h, w, CV_8UC3, hsv(hue, rng.uniform(110, 240), value));

  // A background texture: stripes, dots or a fine grid in a shade of the base colour.
  const cv::Scalar shade = hsv(hue, rng.uniform(80, 255), std::max(0, value - rng.uniform(35, 70)));
  switch (rng.uniform(0, 3)) {
    case 0:
      for (int x = -h; x < w; x += rng.uniform(14, 26))
        cv::line(img, {x, h}, {x + h, 0}, shade, rng.uniform(2, 6), cv::LINE_AA);
      break;
    case 1:
      for (int y = 8; y < h; y += 18)
        for (int x = 8 + (y / 18 % 2) * 9; x < w; x += 18)
          cv::circle(img, {x, y}, 3, shade, cv::FILLED);
      break;
    default:
      for (int x = 0; x < w; x += 15) cv::line(img, {x, 0}, {x, h}, shade, 1);
      for (int y = 0; y < h; y += 15) cv::line(img, {0, y}, {w, y}, shade, 1);
  }

  // The pattern area: a logo polygon and a dozen high-contrast shapes.
  const cv::Rect area(12, 92, w - 24, 120);
  std::vector<cv::Point> logo;
  const cv::Point lc = point_in(rng, {40, 110, w - 80, 80});
  const int sides = rng.uniform(5, 8);
  for (int i = 0; i < sides; ++i) {
    const double a = 2 * CV_PI * i / sides + rng.uniform(-0.3, 0.3);
    const double r = rng.uniform(25, 55);
    logo.emplace_back(lc.x + cvRound(r * std::cos(a)), lc.y + cvRound(r * std::sin(a)));
  }
  cv::fillPoly(img, std::vector<std::vector<cv::Point>>{logo},
               contrasting(rng, hue, rng.uniform(0, 2) == 0));
  cv::polylines(img, logo, true, cv::Scalar(20, 20, 20), 2, cv::LINE_AA);
  for (int i = 0; i < 12; ++i) {
    const cv::Scalar c = contrasting(rng, hue, i % 2 == 0);
    const cv::Point p = point_in(rng, area);
    const int s = rng.uniform(7, 20);
    switch (rng.uniform(0, 5)) {
      case 0:
        cv::rectangle(img, {p.x - s, p.y - s / 2}, {p.x + s, p.y + s / 2}, c, cv::FILLED);
        break;
      case 1:
        cv::circle(img, p, s, c, cv::FILLED, cv::LINE_AA);
        break;
      case 2: {
        std::vector<cv::Point> t{{p.x, p.y - s}, {p.x + s, p.y + s}, {p.x - s, p.y + s / 2}};
        cv::fillPoly(img, std::vector<std::vector<cv::Point>>{t}, c, cv::LINE_AA);
        break;
      }
      case 3:
        star(img, p, s + 4, rng.uniform(4, 7), rng.uniform(0.0, CV_PI), c);
        break;
      default:
        cv::circle(img, p, s, c, 4, cv::LINE_AA);
    }
  }

  // The name band: a contrasting band with the name in one of several fonts.
  const int band_y = rng.uniform(8, 24), band_h = 62;
  const bool dark_band = rng.uniform(0, 2) == 0;
  cv::rectangle(img, {0, band_y}, {w, band_y + band_h}, contrasting(rng, hue, dark_band),
                cv::FILLED);
  const std::array fonts{cv::FONT_HERSHEY_DUPLEX, cv::FONT_HERSHEY_TRIPLEX,
                         cv::FONT_HERSHEY_COMPLEX, cv::FONT_HERSHEY_SIMPLEX};
  const int font = fonts[static_cast<std::size_t>(rng.uniform(0, static_cast<int>(fonts.size())))];
  const std::string label(name);
  const int thick = 2;
  int base = 0;
  const cv::Size one = cv::getTextSize(label, font, 1.0, thick, &base);
  const double scale =
      std::min({1.6, (w - 20.0) / std::max(1, one.width), 40.0 / std::max(1, one.height)});
  const cv::Size ts = cv::getTextSize(label, font, scale, thick, &base);
  const cv::Scalar ink = dark_band ? cv::Scalar(245, 245, 245) : cv::Scalar(15, 15, 15);
  cv::putText(img, label, {(w - ts.width) / 2, band_y + (band_h + ts.height) / 2}, font, scale, ink,
              thick, cv::LINE_AA);

  // A code strip of 2 x 10 cells, black or white: distinct corners for every name.
  const int cell = 16, strip_y = 218;
  const int strip_x = (w - 10 * cell) / 2;
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 10; ++c) {
      const bool on = rng.uniform(0, 2) == 1;
      cv::rectangle(img, {strip_x + c * cell, strip_y + r * cell},
                    {strip_x + (c + 1) * cell - 1, strip_y + (r + 1) * cell - 1},
                    on ? cv::Scalar(20, 20, 20) : cv::Scalar(240, 240, 240), cv::FILLED);
    }

  // A barcode on a white label.
  cv::rectangle(img, {12, 254}, {w - 12, h - 6}, cv::Scalar(250, 250, 250), cv::FILLED);
  for (int x = 18; x < w - 20;) {
    const int bar = rng.uniform(1, 4);
    cv::rectangle(img, {x, 256}, {x + bar - 1, h - 9}, cv::Scalar(10, 10, 10), cv::FILLED);
    x += bar + rng.uniform(1, 4);
  }
  cv::rectangle(img, {0, 0}, {w - 1, h - 1}, cv::Scalar(30, 30, 30), 3);
  return img;
}

}  // namespace situate::vision
