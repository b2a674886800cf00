#include "tools/jtf/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace jtf::tools {
namespace {

constexpr double kWidth = 900, kPanelHeight = 220, kLeft = 80, kRight = 20, kTop = 40, kGap = 40;
const char* const kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd"};

std::string fmt(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", v);
  return buffer;
}

}  // namespace

void write_svg_plot(std::ostream& out, const std::string& title, const std::vector<double>& t,
                    const std::vector<Panel>& panels) {
  const double height = kTop + static_cast<double>(panels.size()) * (kPanelHeight + kGap);
  out << "<svg xmlns='http://www.w3.org/2000/svg' width='" << kWidth << "' height='" << height
      << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' "
         "fill='white'/>\n<text x='"
      << kWidth / 2 << "' y='22' text-anchor='middle' font-size='15'>" << title << "</text>\n";
  const double t0 = t.empty() ? 0.0 : t.front(), t1 = t.empty() ? 1.0 : t.back();
  const double plot_w = kWidth - kLeft - kRight;
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const double top = kTop + static_cast<double>(p) * (kPanelHeight + kGap);
    double lo = INFINITY, hi = -INFINITY;
    for (const Series& s : panels[p].series)
      for (double v : s.y) lo = std::min(lo, v), hi = std::max(hi, v);
    if (!(hi > lo)) lo -= 1.0, hi += 1.0;
    const auto x_of = [&](double tv) { return kLeft + (tv - t0) / (t1 - t0 + 1e-300) * plot_w; };
    const auto y_of = [&](double v) { return top + kPanelHeight * (1.0 - (v - lo) / (hi - lo)); };
    out << "<rect x='" << kLeft << "' y='" << top << "' width='" << plot_w << "' height='"
        << kPanelHeight << "' fill='none' stroke='#888'/>\n";
    out << "<text x='" << kLeft - 6 << "' y='" << top + 10 << "' text-anchor='end'>" << fmt(hi)
        << "</text><text x='" << kLeft - 6 << "' y='" << top + kPanelHeight
        << "' text-anchor='end'>" << fmt(lo) << "</text>\n";
    out << "<text x='14' y='" << top + kPanelHeight / 2 << "' transform='rotate(-90 14 "
        << top + kPanelHeight / 2 << ")' text-anchor='middle'>" << panels[p].y_label << "</text>\n";
    for (std::size_t k = 0; k < panels[p].series.size(); ++k) {
      const Series& s = panels[p].series[k];
      const char* colour = kColours[k % 4];
      out << "<polyline fill='none' stroke='" << colour << "' stroke-width='1' points='";
      const std::size_t n = std::min(s.y.size(), t.size());
      const std::size_t stride = std::max<std::size_t>(1, n / 3000);  // keep files small
      for (std::size_t i = 0; i < n; i += stride)
        out << fmt(x_of(t[i])) << ',' << fmt(y_of(s.y[i])) << ' ';
      out << "'/>\n<text x='" << kLeft + 10 + 160 * static_cast<double>(k) << "' y='" << top + 16
          << "' fill='" << colour << "'>" << s.label << "</text>\n";
    }
    out << "<text x='" << kLeft + plot_w << "' y='" << top + kPanelHeight + 16
        << "' text-anchor='end'>t [s] " << fmt(t0) << " .. " << fmt(t1) << "</text>\n";
  }
  out << "</svg>\n";
}

}  // namespace jtf::tools
