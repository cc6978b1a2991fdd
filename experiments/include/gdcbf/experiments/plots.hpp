// PNG plots drawn with gnuplot (gnuplot-nox): the script goes to a temporary file, the picture to a
// temporary name renamed into place, so a failed plot leaves no half-written PNG behind.
#pragma once

#include <string>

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

// gdcbf certify's picture: the learnt, certified and exact sets over the cells of a certification CSV.
void plot_certification(const std::string& csv, const std::string& png, const std::string& title);

}  // namespace gdcbf::experiments
