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

// "#000000" or "#ffffff", whichever reads better on the colour "#rrggbb".
std::string ink_on(const std::string& colour);

// The document's opening tag with a viewBox of width x height (user units
// are pixels at 100 %), and its closing tag.
std::string open_document(double width, double height);
inline constexpr std::string_view kCloseDocument = "</svg>\n";

}  // namespace gp::svg
