#pragma once
// Small pieces shared by the SVG pictures GraphProx draws (episode renders,
// learning curves): text escaping, compact numbers and a colour palette.
// The pictures are plain SVG 1.1 with SMIL animation, so any browser shows
// them without scripts or fonts beyond the generic families.

#include <string>
#include <string_view>

namespace gp::svg {

// Text and attribute values with &, <, >, " and ' escaped.
std::string escape(std::string_view text);

// `v` with at most `decimals` decimals and no trailing zeros ("12", "0.25",
// "-3.5"); NaN and infinities print as 0 so the file stays valid.
std::string num(double v, int decimals = 2);

// Colour `i` of a sequence of well-separated hues, as "#rrggbb". Neighbouring indices
// differ strongly (golden-angle hue steps), and lightness alternates, so
// hundreds of robots stay distinguishable from their neighbours.
std::string palette(int i);

// WCAG 2 relative luminance of "#rrggbb" (0 black .. 1 white; 1 when unreadable).
double relative_luminance(const std::string& colour);
// WCAG 2 contrast ratio of two colours, 1 (none) to 21 (black on white).
double contrast_ratio(const std::string& a, const std::string& b);
// "#000000" or "#ffffff", whichever has the higher WCAG contrast on "#rrggbb".
std::string ink_on(const std::string& colour);

// The document's opening tag with a viewBox of width x height (user units
// are pixels at 100 %), and its closing tag.
std::string open_document(double width, double height);
inline constexpr std::string_view kCloseDocument = "</svg>\n";

}  // namespace gp::svg
