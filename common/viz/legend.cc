#include "viz/legend.h"

#include "viz/svg.h"

namespace gp::svg {

namespace {
constexpr double kLegendCharPx = 7.0;  // of the 12 px legend font, generously
}  // namespace

size_t code_points(const std::string& s) {
  size_t n = 0;
  for (unsigned char c : s) n += (c & 0xC0) != 0x80;
  return n;
}

double LegendEntry::width() const {
  return 24 + kLegendCharPx * static_cast<double>(code_points(text));
}

int draw_legend(const std::vector<LegendEntry>& entries, double left, double right, double top_y,
                std::string& out) {
  out += "<g class=\"legend-entries\">\n";
  double x = left, y = top_y;
  int rows = 1;
  for (const LegendEntry& e : entries) {
    if (x > left && x + e.width() - 12 > right) {
      x = left;
      y += kLegendRowPx;
      ++rows;
    }
    out += "<g transform=\"translate(" + num(x) + " " + num(y - 4) + ")\">" + e.shape +
           "</g><text class=\"legend\" x=\"" + num(x + 12) + "\" y=\"" + num(y) + "\">" +
           escape(e.text) + "</text>\n";
    x += e.width();
  }
  out += "</g>\n";
  return rows;
}

}  // namespace gp::svg
