#include "bench/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace bolyai {
namespace {

constexpr double kWidth = 900, kHeight = 600, kLeft = 80, kRight = 250, kTop = 50, kBottom = 60;

std::string escaped(const std::string& text) {
    std::string out;
    for (char c : text) {
        if (c == '&') out += "&amp;";
        else if (c == '<') out += "&lt;";
        else if (c == '>') out += "&gt;";
        else if (c == '"') out += "&quot;";
        else out += c;
    }
    return out;
}

std::string number(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%.1f", value);
    return text;
}

std::string tick_label(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", value);
    return text;
}

// Round numbers for axis ticks: 1, 2, 5 times powers of ten between lo and hi.
std::vector<double> log_ticks(double lo, double hi) {
    std::vector<double> ticks;
    for (double decade = std::pow(10, std::floor(std::log10(lo))); decade <= hi; decade *= 10)
        for (double m : {1.0, 2.0, 5.0})
            if (m * decade >= lo && m * decade <= hi) ticks.push_back(m * decade);
    return ticks;
}

// A level line across the plot, dashed in red; its label is placed by the caller.
std::string level_line(double y, double plot_w) {
    return "<line x1=\"" + number(kLeft) + "\" x2=\"" + number(kLeft + plot_w) + "\" y1=\"" + number(y) + "\" y2=\"" +
           number(y) + "\" stroke=\"#d22\" stroke-dasharray=\"6 4\"/>\n";
}

std::string svg_header(const std::string& title) {
    std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + number(kWidth) + "\" height=\"" +
                      number(kHeight) + "\" font-family=\"sans-serif\" font-size=\"12\">\n";
    svg += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    svg += "<text x=\"" + number(kLeft) + "\" y=\"28\" font-size=\"16\" font-weight=\"bold\">" + escaped(title) + "</text>\n";
    return svg;
}

}  // namespace

std::string svg_scatter(const ScatterPlot& plot) {
    double x_lo = std::numeric_limits<double>::infinity(), x_hi = 0;
    double y_lo = std::numeric_limits<double>::infinity(), y_hi = -y_lo;
    for (const PlotPoint& p : plot.points) {
        if (!(p.x > 0) || !std::isfinite(p.y)) continue;
        x_lo = std::min(x_lo, p.x), x_hi = std::max(x_hi, p.x);
        y_lo = std::min(y_lo, p.y), y_hi = std::max(y_hi, p.y);
    }
    if (x_hi == 0) x_lo = 1, x_hi = 10, y_lo = 0, y_hi = 1;
    for (const LevelLine& level : plot.levels) y_lo = std::min(y_lo, level.y), y_hi = std::max(y_hi, level.y);
    // Some room around the points; a range of at least one unit so single points stay visible.
    x_lo /= 1.25, x_hi *= 1.25;
    y_lo = std::floor(y_lo - 1), y_hi = std::ceil(y_hi + 1);
    const double plot_w = kWidth - kLeft - kRight, plot_h = kHeight - kTop - kBottom;
    auto sx = [&](double x) { return kLeft + plot_w * (std::log(x) - std::log(x_lo)) / (std::log(x_hi) - std::log(x_lo)); };
    auto sy = [&](double y) { return kTop + plot_h * (y_hi - y) / (y_hi - y_lo); };

    std::string svg = svg_header(plot.title);
    svg += "<rect x=\"" + number(kLeft) + "\" y=\"" + number(kTop) + "\" width=\"" + number(plot_w) + "\" height=\"" +
           number(plot_h) + "\" fill=\"none\" stroke=\"black\"/>\n";
    for (double t : log_ticks(x_lo, x_hi)) {
        svg += "<line x1=\"" + number(sx(t)) + "\" x2=\"" + number(sx(t)) + "\" y1=\"" + number(kTop) + "\" y2=\"" +
               number(kTop + plot_h) + "\" stroke=\"#ddd\"/>\n";
        svg += "<text x=\"" + number(sx(t)) + "\" y=\"" + number(kTop + plot_h + 16) + "\" text-anchor=\"middle\">" +
               tick_label(t) + "</text>\n";
    }
    const double y_step = y_hi - y_lo > 20 ? 5 : y_hi - y_lo > 8 ? 2 : 1;
    for (double t = std::ceil(y_lo / y_step) * y_step; t <= y_hi; t += y_step) {
        svg += "<line x1=\"" + number(kLeft) + "\" x2=\"" + number(kLeft + plot_w) + "\" y1=\"" + number(sy(t)) +
               "\" y2=\"" + number(sy(t)) + "\" stroke=\"#ddd\"/>\n";
        svg += "<text x=\"" + number(kLeft - 6) + "\" y=\"" + number(sy(t) + 4) + "\" text-anchor=\"end\">" + number(t) +
               "</text>\n";
    }
    svg += "<text x=\"" + number(kLeft + plot_w / 2) + "\" y=\"" + number(kHeight - 15) + "\" text-anchor=\"middle\">" +
           escaped(plot.x_label) + "</text>\n";
    svg += "<text transform=\"translate(20 " + number(kTop + plot_h / 2) + ") rotate(-90)\" text-anchor=\"middle\">" +
           escaped(plot.y_label) + "</text>\n";

    for (const LevelLine& level : plot.levels) {
        svg += level_line(sy(level.y), plot_w);
        svg += "<text x=\"" + number(kLeft + plot_w - 6) + "\" y=\"" + number(sy(level.y) - 5) +
               "\" text-anchor=\"end\" font-size=\"11\" fill=\"#d22\">" + escaped(level.label) + "</text>\n";
    }
    std::vector<const PlotPoint*> front;
    for (const PlotPoint& p : plot.points)
        if (p.marked && p.x > 0 && std::isfinite(p.y)) front.push_back(&p);
    std::sort(front.begin(), front.end(), [](const PlotPoint* a, const PlotPoint* b) { return a->x < b->x; });
    if (!front.empty()) {
        svg += "<polyline fill=\"none\" stroke=\"#2a7\" stroke-width=\"2\" points=\"";
        for (const PlotPoint* p : front) svg += number(sx(p->x)) + "," + number(sy(p->y)) + " ";
        svg += "\"/>\n";
    }
    for (const PlotPoint& p : plot.points) {
        if (!(p.x > 0) || !std::isfinite(p.y)) continue;
        const std::string x = number(sx(p.x)), y = number(sy(p.y));
        const char* fill = p.highlighted ? "#d22" : p.marked ? "#2a7" : "white";
        const char* stroke = p.highlighted ? "#d22" : p.marked ? "#2a7" : "#555";
        svg += "<circle cx=\"" + x + "\" cy=\"" + y + "\" r=\"" + (p.highlighted ? "7" : "4") + "\" fill=\"" + fill +
               "\" stroke=\"" + stroke + "\" stroke-width=\"1.5\"/>\n";
        // Labels run right of their points, but for those near the right edge, which would run into the legend.
        const bool near_right = sx(p.x) > kLeft + plot_w - 100;
        svg += "<text x=\"" + number(sx(p.x) + (near_right ? -8 : 8)) + "\" y=\"" + number(sy(p.y) - 6) + "\" font-size=\"10\"" +
               (near_right ? " text-anchor=\"end\"" : "") + (p.highlighted ? " font-weight=\"bold\" fill=\"#d22\"" : "") + ">" +
               escaped(p.label) + "</text>\n";
    }
    // Legend, right of the plot.
    const double lx = kLeft + plot_w + 20;
    svg += "<circle cx=\"" + number(lx) + "\" cy=\"" + number(kTop + 10) + "\" r=\"4\" fill=\"#2a7\"/><text x=\"" +
           number(lx + 10) + "\" y=\"" + number(kTop + 14) + "\">Pareto front</text>\n";
    svg += "<circle cx=\"" + number(lx) + "\" cy=\"" + number(kTop + 30) + "\" r=\"7\" fill=\"#d22\"/><text x=\"" +
           number(lx + 10) + "\" y=\"" + number(kTop + 34) + "\">default interactive</text>\n";
    svg += "<circle cx=\"" + number(lx) + "\" cy=\"" + number(kTop + 50) + "\" r=\"4\" fill=\"white\" stroke=\"#555\"/><text x=\"" +
           number(lx + 10) + "\" y=\"" + number(kTop + 54) + "\">other settings</text>\n";
    for (std::size_t i = 0; i < plot.notes.size(); ++i)
        svg += "<text x=\"" + number(lx - 6) + "\" y=\"" + number(kTop + 90 + 16 * double(i)) + "\" font-size=\"11\" xml:space=\"preserve\">" +
               escaped(plot.notes[i]) + "</text>\n";
    svg += "</svg>\n";
    return svg;
}

std::string svg_bars(const BarChart& chart) {
    double y_hi = 0;
    for (const auto& series : chart.values)
        for (double v : series) y_hi = std::max(y_hi, std::isfinite(v) ? v : 0);
    for (const auto& line : chart.targets) y_hi = std::max(y_hi, line.y);
    y_hi = y_hi > 0 ? y_hi * 1.1 : 1;
    const double plot_w = kWidth - kLeft - kRight, plot_h = kHeight - kTop - kBottom - 60;  // room for slanted names
    auto sy = [&](double y) { return kTop + plot_h * (y_hi - y) / y_hi; };
    const double group_w = plot_w / double(std::max<std::size_t>(1, chart.groups.size()));
    const double bar_w = group_w * 0.8 / double(std::max<std::size_t>(1, chart.series.size()));
    const char* colours[] = {"#2a7", "#27c", "#c72", "#a2a"};

    std::string svg = svg_header(chart.title);
    svg += "<rect x=\"" + number(kLeft) + "\" y=\"" + number(kTop) + "\" width=\"" + number(plot_w) + "\" height=\"" +
           number(plot_h) + "\" fill=\"none\" stroke=\"black\"/>\n";
    const double step = std::pow(10, std::floor(std::log10(y_hi / 2)));
    for (double t = 0; t <= y_hi; t += step) {
        svg += "<line x1=\"" + number(kLeft) + "\" x2=\"" + number(kLeft + plot_w) + "\" y1=\"" + number(sy(t)) + "\" y2=\"" +
               number(sy(t)) + "\" stroke=\"#ddd\"/>\n";
        svg += "<text x=\"" + number(kLeft - 6) + "\" y=\"" + number(sy(t) + 4) + "\" text-anchor=\"end\">" + tick_label(t) +
               "</text>\n";
    }
    svg += "<text transform=\"translate(20 " + number(kTop + plot_h / 2) + ") rotate(-90)\" text-anchor=\"middle\">" +
           escaped(chart.y_label) + "</text>\n";
    for (std::size_t s = 0; s < chart.values.size(); ++s)
        for (std::size_t g = 0; g < chart.values[s].size() && g < chart.groups.size(); ++g) {
            double v = std::isfinite(chart.values[s][g]) ? std::max(0.0, chart.values[s][g]) : 0;
            double x = kLeft + group_w * (double(g) + 0.1) + bar_w * double(s);
            svg += "<rect x=\"" + number(x) + "\" y=\"" + number(sy(v)) + "\" width=\"" + number(bar_w * 0.9) + "\" height=\"" +
                   number(sy(0) - sy(v)) + "\" fill=\"" + colours[s % 4] + "\"><title>" + escaped(chart.series[s]) + " " +
                   escaped(chart.groups[g]) + ": " + tick_label(v) + "</title></rect>\n";
        }
    for (std::size_t g = 0; g < chart.groups.size(); ++g) {
        double x = kLeft + group_w * (double(g) + 0.5), y = kTop + plot_h + 14;
        svg += "<text transform=\"translate(" + number(x) + " " + number(y) + ") rotate(30)\" font-size=\"11\">" +
               escaped(chart.groups[g]) + "</text>\n";
    }
    for (const auto& line : chart.targets) {
        svg += level_line(sy(line.y), plot_w);
        svg += "<text x=\"" + number(kLeft + plot_w + 6) + "\" y=\"" + number(sy(line.y) + 4) + "\" fill=\"#d22\">" +
               escaped(line.label) + "</text>\n";
    }
    // The legend, right of the plot at its foot, clear of the targets' labels.
    const double lx = kLeft + plot_w + 20, ly = kTop + plot_h - 20 * double(chart.series.size());
    for (std::size_t s = 0; s < chart.series.size(); ++s)
        svg += "<rect x=\"" + number(lx) + "\" y=\"" + number(ly + 20 * double(s)) + "\" width=\"12\" height=\"12\" fill=\"" +
               colours[s % 4] + "\"/><text x=\"" + number(lx + 18) + "\" y=\"" + number(ly + 20 * double(s) + 11) + "\">" +
               escaped(chart.series[s]) + "</text>\n";
    svg += "</svg>\n";
    return svg;
}

}  // namespace bolyai
