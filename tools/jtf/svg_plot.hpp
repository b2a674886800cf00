// A small SVG line plot: stacked panels sharing the time axis, a few series each.
#pragma once
#include <ostream>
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

// Writes an SVG with one panel per entry, x = t (to an OutputFile's stream: atomic_file.hpp).
void write_svg_plot(std::ostream& out, const std::string& title, const std::vector<double>& t,
                    const std::vector<Panel>& panels);

}  // namespace jtf::tools
