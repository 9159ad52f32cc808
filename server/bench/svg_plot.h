// A small scatter-plot writer for the benchmarks: points on a log-scaled x axis and a linear y
// axis, a polyline through the marked ones (a Pareto front), one point highlighted. SVG, so the
// plots are text that diffs and renders in any browser.
#pragma once

#include <string>
#include <vector>

namespace bolyai {

struct PlotPoint {
    double x, y;
    std::string label;
    bool marked = false;       // joined by the line, drawn filled
    bool highlighted = false;  // drawn large, in its own colour, with its label in bold
};

struct ScatterPlot {
    std::string title, x_label, y_label;
    std::vector<PlotPoint> points;
};

std::string svg_scatter(const ScatterPlot& plot);

}  // namespace bolyai
