// A small plot writer for the benchmarks: scatter plots of points on a log-scaled x axis and a
// linear y axis, a polyline through the marked ones (a Pareto front), one point highlighted, level
// lines and notes; and grouped bar charts with target lines. SVG, so the plots are text that diffs and renders in any
// browser.
#pragma once

#include <string>
#include <vector>

namespace bolyai {

// A horizontal line across a plot at y: a target or a bound.
struct LevelLine {
    double y;
    std::string label;
};

struct PlotPoint {
    double x, y;
    std::string label;
    bool marked = false;       // joined by the line, drawn filled
    bool highlighted = false;  // drawn large, in its own colour, with its label in bold
};

struct ScatterPlot {
    std::string title, x_label, y_label;
    std::vector<PlotPoint> points;
    std::vector<LevelLine> levels;   // dashed, labelled inside the plot; the y range takes them in
    std::vector<std::string> notes;  // lines of text right of the plot, under the legend
};

std::string svg_scatter(const ScatterPlot& plot);

// Bars per group, one per series (values[series][group]), from zero, with horizontal lines
// where the targets are.
struct BarChart {
    std::string title, y_label;
    std::vector<std::string> groups, series;
    std::vector<std::vector<double>> values;
    std::vector<LevelLine> targets;
};

std::string svg_bars(const BarChart& chart);

}  // namespace bolyai
