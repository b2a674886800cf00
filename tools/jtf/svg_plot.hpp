// A small SVG line plot: stacked panels sharing the time axis, a few series each.
#pragma once
#include <string>
#include <vector>

namespace jtf::tools {

struct Series {
  std::string label;
  std::vector<double> y;
};

struct Panel {
  std::string y_label;
  std::vector<Series> series;
};

// Writes an SVG with one panel per entry, x = t. Throws std::runtime_error if it cannot write.
void write_svg_plot(const std::string& path, const std::string& title, const std::vector<double>& t,
                    const std::vector<Panel>& panels);

}  // namespace jtf::tools
