#include "viz/svg.h"

#include <cmath>
#include <cstdio>

namespace gp::svg {

std::string escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string num(double v, int decimals) {
  if (!std::isfinite(v)) return "0";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s = buf;
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

namespace {

// HSL to "#rrggbb"; h in degrees, s and l in 0..1.
std::string hsl(double h, double s, double l) {
  const double c = (1.0 - std::fabs(2.0 * l - 1.0)) * s;
  const double hp = std::fmod(h, 360.0) / 60.0;
  const double x = c * (1.0 - std::fabs(std::fmod(hp, 2.0) - 1.0));
  double r = 0, g = 0, b = 0;
  if (hp < 1)
    r = c, g = x;
  else if (hp < 2)
    r = x, g = c;
  else if (hp < 3)
    g = c, b = x;
  else if (hp < 4)
    g = x, b = c;
  else if (hp < 5)
    r = x, b = c;
  else
    r = c, b = x;
  const double m = l - c / 2.0;
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", static_cast<int>(std::lround((r + m) * 255)),
                static_cast<int>(std::lround((g + m) * 255)),
                static_cast<int>(std::lround((b + m) * 255)));
  return buf;
}

}  // namespace

std::string palette(int i) {
  constexpr double kGoldenAngle = 137.50776405;
  const double hue = std::fmod(20.0 + kGoldenAngle * i, 360.0);
  const double lightness = (i % 3 == 0) ? 0.45 : (i % 3 == 1) ? 0.55 : 0.38;
  return hsl(hue, 0.78, lightness);
}

std::string ink_on(const std::string& colour) {
  unsigned r = 0, g = 0, b = 0;
  if (colour.size() != 7 || std::sscanf(colour.c_str(), "#%2x%2x%2x", &r, &g, &b) != 3)
    return "#000000";
  // Relative luminance with the sRGB weights, on the gamma-encoded values.
  const double y = (0.2126 * r + 0.7152 * g + 0.0722 * b) / 255.0;
  return y > 0.55 ? "#000000" : "#ffffff";
}

std::string open_document(double width, double height) {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" +
         num(width, 1) + "\" height=\"" + num(height, 1) + "\" viewBox=\"0 0 " + num(width, 1) +
         " " + num(height, 1) + "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n";
}

}  // namespace gp::svg
