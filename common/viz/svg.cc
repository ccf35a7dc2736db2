#include "viz/svg.h"

#include <algorithm>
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

double relative_luminance(const std::string& colour) {
  unsigned rgb[3] = {0, 0, 0};
  if (colour.size() != 7 ||
      std::sscanf(colour.c_str(), "#%2x%2x%2x", &rgb[0], &rgb[1], &rgb[2]) != 3)
    return 1.0;  // unreadable: treated as white, so ink_on gives black
  // WCAG 2: linearised sRGB channels, weighted.
  double linear[3];
  for (int k = 0; k < 3; ++k) {
    const double c = rgb[k] / 255.0;
    linear[k] = c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
  }
  return 0.2126 * linear[0] + 0.7152 * linear[1] + 0.0722 * linear[2];
}

double contrast_ratio(const std::string& a, const std::string& b) {
  const double la = relative_luminance(a), lb = relative_luminance(b);
  return (std::max(la, lb) + 0.05) / (std::min(la, lb) + 0.05);
}

std::string ink_on(const std::string& colour) {
  return contrast_ratio(colour, "#000000") >= contrast_ratio(colour, "#ffffff") ? "#000000"
                                                                                : "#ffffff";
}

std::string open_document(double width, double height) {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" +
         num(width, 1) + "\" height=\"" + num(height, 1) + "\" viewBox=\"0 0 " + num(width, 1) +
         " " + num(height, 1) + "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n";
}

}  // namespace gp::svg
