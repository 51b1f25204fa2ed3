// A small bitmap font for figure labels: printable ASCII in a 5 × 9 cell (7 rows
// above the baseline, 2 for descenders), drawn by figure_canvas at integer scales.
#pragma once

#include <array>
#include <cstdint>

namespace gouge::figure {

inline constexpr int kGlyphWidth = 5;
inline constexpr int kGlyphHeight = 9;
inline constexpr int kGlyphAdvance = 6; ///< width plus one column of spacing
inline constexpr int kLineHeight = 11;

/// Rows of the glyph, top first; bit 4 is the leftmost column. Characters without a
/// glyph are drawn as '?'.
const std::array<std::uint8_t, kGlyphHeight>& glyph(char c);

} // namespace gouge::figure
