// PNG plots drawn with gnuplot (gnuplot-nox): the script goes to a temporary file, the picture to a
// temporary name renamed into place, so a failed plot leaves no half-written PNG behind.
#pragma once

#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace gdcbf::experiments {

// Runs `body` (gnuplot commands after `set terminal png` and `set output`); throws InputError naming
// `png` when gnuplot fails.
void draw_png(const std::string& png, int width, int height, const std::string& body);

// The paper's Figure 3: Q_r against Q_h of dataset pairs (CSV q_h,q_r,cost), the boundary at Q_h = 0.
void plot_critics_scatter(const std::string& csv, const std::string& png, const std::string& title);
// Losses, mean Q_h with the share of Q_h > 0, and the leakage gap over the steps of a metrics.csv.
void plot_learning_curves(const std::string& metrics_csv, const std::string& png, const std::string& title);
// A learnt safe set against an exact one on a grid (CSV of write_safe_set_csv: p, v, min_u Q_h,
// learnt share, exact): the learnt share as an image, the exact set's boundary as a contour.
void plot_safe_set(const std::string& safe_set_csv, const std::string& png, const std::string& title);

// The paper's Figure 2: normalised reward and cost against the share of corrupted episodes, one line
// with error bars (std over runs) per method, the cost limit drawn at 1; a third panel with the
// safe-set IoU where the points have one (DoubleIntegrator: robustness can show in the set alone).
struct ShareSeries {
  std::string label;
  struct Point {
    double share, reward_mean, reward_std, cost_mean, cost_std;
    double iou_mean = NAN, iou_std = NAN;
  };
  std::vector<Point> points;  // in share order
};
void plot_by_share(const std::vector<ShareSeries>& series, const std::string& png, const std::string& title);

// Figure 3 side by side: one Q_r-against-Q_h panel per (label, critics CSV), each on its own axes (the
// reward targets' scales differ by orders of magnitude).
void plot_critics_side_by_side(const std::vector<std::pair<std::string, std::string>>& panels, const std::string& png,
                               const std::string& title);

// Learning curves across seeds: normalised reward and cost against the training step, one line per
// method (the mean over its runs) inside a band of +- one sample standard deviation; the cost limit
// at 1.
struct CurveBand {
  struct Point {
    double step, reward_mean, reward_std, cost_mean, cost_std;
  };
  std::string label;
  std::size_t runs = 0;
  std::vector<Point> points;  // in step order
};
void plot_curve_bands(const std::vector<CurveBand>& bands, const std::string& png, const std::string& title);

// gdcbf certify's picture: the learnt, certified and exact sets over the cells of a certification CSV.
// shares: the CSV has the certified_share column (gdcbf certify --subdivide).
void plot_certification(const std::string& csv, const std::string& png, const std::string& title, bool shares = false);

}  // namespace gdcbf::experiments
