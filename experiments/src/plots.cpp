#include "gdcbf/experiments/plots.hpp"

#include "gdcbf/core/external_program.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

namespace gdcbf::experiments {

namespace {
// A label inside a single-quoted gnuplot string: quotes doubled.
std::string gnuplot_string(const std::string& text) {
  std::string out;
  for (char ch : text) out += ch == '\'' ? std::string("''") : std::string(1, ch);
  return out;
}
}  // namespace

void draw_png(const std::string& png, int width, int height, const std::string& body) {
  const DrawingFiles files = drawing_files(png, ".gp", ".png");
  draw_picture(files,
               fmt::format("set terminal png size {},{}\nset output '{}'\n{}", width, height, gnuplot_string(files.output), body),
               {"gnuplot", files.input}, png, "gnuplot-nox");
}

void plot_critics_scatter(const std::string& csv, const std::string& png, const std::string& title) {
  draw_png(png, 900, 700,
           fmt::format("set datafile separator ','\nset xlabel 'Q_h (safety critic)'\nset ylabel 'Q_r (reward critic)'\n"
                       "set title '{}' noenhanced\n"
                       "set arrow from 0, graph 0 to 0, graph 1 nohead dt 2 lc rgb 'black'\n"
                       "plot '{}' every ::1 using 1:($3>0?$2:1/0) with points pt 7 ps 0.4 lc rgb '#d62728' title 'cost > 0', \\\n"
                       "     '' every ::1 using 1:($3>0?1/0:$2) with points pt 7 ps 0.4 lc rgb '#1f77b4' title 'cost = 0'\n",
                       gnuplot_string(title), gnuplot_string(csv)));
}

void plot_by_share(const std::vector<ShareSeries>& series, const std::string& png, const std::string& title) {
  // The points go into the script as data blocks: method labels hold quotes and commas that a CSV
  // column filter would have to unquote.
  std::string blocks, reward_plot, cost_plot, iou_plot;
  double max_share = 0, max_cost = 0;
  bool any_iou = false;
  for (std::size_t i = 0; i < series.size(); ++i) {
    blocks += fmt::format("$s{} << EOD\n", i);
    for (const auto& p : series[i].points) {
      blocks += fmt::format("{} {} {} {} {} {} {}\n", p.share, p.reward_mean, p.reward_std, p.cost_mean, p.cost_std,
                            std::isnan(p.iou_mean) ? std::string("NaN") : fmt::format("{}", p.iou_mean),
                            std::isnan(p.iou_std) ? std::string("NaN") : fmt::format("{}", p.iou_std));
      max_share = std::max(max_share, p.share);
      max_cost = std::max(max_cost, p.cost_mean + p.cost_std);
      any_iou = any_iou || !std::isnan(p.iou_mean);
    }
    blocks += "EOD\n";
    const std::string sep = i == 0 ? "plot " : ", ", label = gnuplot_string(series[i].label);
    reward_plot += fmt::format("{}$s{} using 1:2:3 with yerrorlines lw 2 title '{}'", sep, i, label);
    cost_plot += fmt::format("{}$s{} using 1:4:5 with yerrorlines lw 2 title '{}'", sep, i, label);
    iou_plot += fmt::format("{}$s{} using 1:6:7 with yerrorlines lw 2 title '{}'", sep, i, label);
  }
  // The cost limit stays in sight when every cost is 0; the outer points' error bars clear the border.
  draw_png(png, any_iou ? 1950 : 1400, 520,
           fmt::format("{}set termoption noenhanced\nset multiplot layout 1,{} title '{}'\n"
                       "set xlabel 'share of corrupted episodes'\nset xrange [-0.05:{}]\nset key bottom left\n"
                       "set ylabel 'normalised reward'\n{}\n"
                       "set ylabel 'normalised cost'\nset yrange [0:{}]\nset key top left\n"
                       "set arrow from graph 0, first 1 to graph 1, first 1 nohead dt 2 lc rgb 'black'\n"
                       "{}, 1/0 with lines dt 2 lc rgb 'black' title 'cost limit'\n"
                       "{}unset multiplot\n",
                       blocks, any_iou ? 3 : 2, gnuplot_string(title), max_share + 0.05, reward_plot,
                       std::max(1.25, 1.1 * max_cost), cost_plot,
                       any_iou ? "unset arrow\nset autoscale y\nset ylabel 'safe-set IoU (learnt against exact)'\nset key bottom left\n" +
                                     iou_plot + "\n"
                               : std::string()));
}

void plot_curve_bands(const std::vector<CurveBand>& bands, const std::string& png, const std::string& title) {
  // Data blocks, as plot_by_share: labels may hold quotes and commas. Each band is drawn before the
  // lines so that no band hides another method's mean.
  std::string blocks, reward_plot, cost_plot;
  double max_cost = 0;
  for (std::size_t i = 0; i < bands.size(); ++i) {
    blocks += fmt::format("$c{} << EOD\n", i);
    for (const auto& p : bands[i].points) {
      blocks += fmt::format("{} {} {} {} {}\n", p.step, p.reward_mean, p.reward_std, p.cost_mean, p.cost_std);
      max_cost = std::max(max_cost, p.cost_mean + p.cost_std);
    }
    blocks += "EOD\n";
  }
  for (std::size_t i = 0; i < bands.size(); ++i) {
    const std::string sep = i == 0 ? "plot " : ", ";
    reward_plot += fmt::format("{}$c{} using 1:($2-$3):($2+$3) with filledcurves lc {} fs transparent solid 0.2 notitle", sep, i, i + 1);
    cost_plot += fmt::format("{}$c{} using 1:($4-$5):($4+$5) with filledcurves lc {} fs transparent solid 0.2 notitle", sep, i, i + 1);
  }
  for (std::size_t i = 0; i < bands.size(); ++i) {
    const std::string label = gnuplot_string(fmt::format("{} ({} runs)", bands[i].label, bands[i].runs));
    reward_plot += fmt::format(", $c{} using 1:2 with lines lw 2 lc {} title '{}'", i, i + 1, label);
    cost_plot += fmt::format(", $c{} using 1:4 with lines lw 2 lc {} title '{}'", i, i + 1, label);
  }
  draw_png(png, 1400, 520,
           fmt::format("{}set termoption noenhanced\nset multiplot layout 1,2 title '{}'\n"
                       "set xlabel 'training step'\nset format x \"%.0s%c\"\nset key bottom right\n"
                       "set ylabel 'normalised reward (band: +- 1 sample std over runs)'\n{}\n"
                       "set ylabel 'normalised cost'\nset yrange [0:{}]\nset key top right\n"
                       "{}, 1 with lines dt 2 lc rgb 'black' title 'cost limit'\nunset multiplot\n",
                       blocks, gnuplot_string(title), reward_plot, std::max(1.25, 1.1 * max_cost), cost_plot));
}

void plot_critics_side_by_side(const std::vector<std::pair<std::string, std::string>>& panels, const std::string& png,
                               const std::string& title) {
  std::string body = fmt::format("set datafile separator ','\nset termoption noenhanced\nset multiplot layout 1,{} title '{}'\n"
                                 "set xlabel 'Q_h (safety critic)'\nset ylabel 'Q_r (reward critic)'\n"
                                 "set arrow 1 from 0, graph 0 to 0, graph 1 nohead dt 2 lc rgb 'black'\n",
                                 panels.size(), gnuplot_string(title));
  for (const auto& [label, csv] : panels)
    body += fmt::format("set title '{}'\nplot '{}' every ::1 using 1:($3>0?$2:1/0) with points pt 7 ps 0.4 lc rgb '#d62728' "
                        "title 'cost > 0', '' every ::1 using 1:($3>0?1/0:$2) with points pt 7 ps 0.4 lc rgb '#1f77b4' "
                        "title 'cost = 0'\n",
                        gnuplot_string(label), gnuplot_string(csv));
  draw_png(png, int(520 * panels.size()), 520, body + "unset multiplot\n");
}

void plot_learning_curves(const std::string& metrics, const std::string& png, const std::string& title) {
  // Columns of the trainer's metrics.csv: 1 step, 2 loss_qh, 4 loss_qr, 6 loss_actor, 7 mean_qh,
  // 8 share_qh_positive, 9 mean_qr_safe, 10 mean_qr_unsafe.
  draw_png(png, 1500, 420,
           fmt::format("set datafile separator ','\nset multiplot layout 1,3 title '{}' noenhanced\nset xlabel 'step'\nset format x \"%.0s%c\"\n"
                       "set logscale y\nplot '{}' every ::1 using 1:2 with lines title 'Q_h loss', '' every ::1 using 1:4 "
                       "with lines title 'Q_r loss', '' every ::1 using 1:($6>0?$6:1/0) with lines title 'actor loss'\n"
                       "unset logscale y\nset y2tics\nplot '{}' every ::1 using 1:7 with lines title 'mean Q_h', "
                       "'' every ::1 using 1:8 axes x1y2 with lines title 'share Q_h > 0 (right)'\n"
                       "unset y2tics\nplot '{}' every ::1 using 1:9 with lines title 'mean Q_r where Q_h <= 0', "
                       "'' every ::1 using 1:10 with lines title 'mean Q_r where Q_h > 0'\nunset multiplot\n",
                       gnuplot_string(title), gnuplot_string(metrics), gnuplot_string(metrics), gnuplot_string(metrics)));
}

void plot_safe_set(const std::string& csv, const std::string& png, const std::string& title) {
  // Cells coloured by the share of target phases at which they are learnt-safe; the exact set's boundary
  // is the 0.5 contour of the CSV's own exact column, so no task's formula is written here and the
  // picture follows whatever dynamics the comparison used. gnuplot writes contours separated by
  // blanks, so the two layers are drawn as a multiplot on the same fixed axes.
  draw_png(png, 900, 720,
           fmt::format("set datafile separator ','\nstats '{1}' skip 1 using 1:2 nooutput\n"
                       "set table $exact\nset contour base\nset cntrparam levels discrete 0.5\nunset surface\n"
                       "set view map\nsplot '{1}' skip 1 using 1:2:5 with lines notitle\nunset table\nunset contour\n"
                       "set xrange [STATS_min_x:STATS_max_x]\nset yrange [STATS_min_y:STATS_max_y]\n"
                       "set lmargin at screen 0.1\nset rmargin at screen 0.8\nset bmargin at screen 0.1\n"
                       "set tmargin at screen 0.92\nset multiplot\n"
                       "set title '{0}' noenhanced\nset xlabel 'position p'\nset ylabel 'velocity v'\n"
                       "set cbrange [0:1]\nset cblabel 'share of target phases with min_u Q_h <= 0'\n"
                       "set palette defined (0 '#f4f4f4', 1 '#2ca02c')\n"
                       "plot '{1}' skip 1 using 1:2:4 with image notitle\n"
                       "set datafile separator whitespace\nunset title\nunset xlabel\nunset ylabel\nunset colorbox\n"
                       "set border 0\nunset xtics\nunset ytics\nset key top left\n"
                       "plot $exact using 1:2 with lines lw 2 lc rgb 'black' title 'exact safe set'\nunset multiplot\n",
                       gnuplot_string(title), gnuplot_string(csv)));
}

void plot_certification(const std::string& csv, const std::string& png, const std::string& title, bool shares) {
  // One filled rectangle per cell (CSV columns p_lo,p_hi,v_lo,v_hi,learnt,certified,exact,...): learnt but not
  // certified in orange, certified in green, exact-safe cells the network does not claim in grey, and
  // with the tenth column (subdivision) cells certified in part in light green.
  const std::string partly = shares ? ", \\\n     '' skip 1 using ($10>0 && $6==0 ? ($1+$2)/2 : 1/0):(($3+$4)/2):(($2-$1)/2):(($4-$3)/2) "
                                      "with boxxyerror lc rgb '#98df8a' title 'certified in part'"
                                    : "";
  draw_png(png, 900, 720,
           fmt::format("set datafile separator ','\nstats '{1}' skip 1 using 1:3 nooutput\nxmin = STATS_min_x\n"
                       "ymin = STATS_min_y\nstats '{1}' skip 1 using 2:4 nooutput\nset xrange [xmin:STATS_max_x]\n"
                       "set yrange [ymin:STATS_max_y]\nset title '{0}' noenhanced\nset xlabel 'position p'\n"
                       "set ylabel 'velocity v'\nset key outside right top\nset style fill solid 1.0 noborder\n"
                       "plot '{1}' skip 1 using ($7>0 && $5==0 ? ($1+$2)/2 : 1/0):(($3+$4)/2):(($2-$1)/2):(($4-$3)/2) "
                       "with boxxyerror lc rgb '#c8c8c8' title 'exact, not learnt', \\\n"
                       "     '' skip 1 using ($5>0 && $6==0 ? ($1+$2)/2 : 1/0):(($3+$4)/2):(($2-$1)/2):(($4-$3)/2) "
                       "with boxxyerror lc rgb '#ff9f40' title 'learnt, not certified', \\\n"
                       "     '' skip 1 using ($6>0 ? ($1+$2)/2 : 1/0):(($3+$4)/2):(($2-$1)/2):(($4-$3)/2) "
                       "with boxxyerror lc rgb '#2ca02c' title 'certified'{2}\n",
                       gnuplot_string(title), gnuplot_string(csv), partly));
}

}  // namespace gdcbf::experiments
