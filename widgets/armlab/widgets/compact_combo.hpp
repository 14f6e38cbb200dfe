#pragma once
// Combo boxes sized to a few words rather than to their longest entry, so that a panel fits its column of a
// 1280-pixel window (the list still opens as wide as its entries).
class QComboBox;

namespace armlab::widgets {

/// AdjustToMinimumContentsLengthWithIcon with `characters` as the preferred length, and `minimumWidth` pixels as the
/// layout's minimum. The policy alone is not enough: its minimum size hint reserves an icon's width per character
/// (8 characters asked for about 230 px, 14 for 400), which made pages wider than their viewports and clipped every
/// field's right edge (docs/gui-engineering.md, "Fields that fit the left column").
void sizeToAFewWords(QComboBox* combo, int minimumWidth, int characters = 0);

}  // namespace armlab::widgets
