#include "armlab/widgets/compact_combo.hpp"

#include <QComboBox>

namespace armlab::widgets {

void sizeToAFewWords(QComboBox* combo, int minimumWidth, int characters) {
  combo->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  combo->setMinimumContentsLength(characters);
  combo->setMinimumWidth(minimumWidth);
}

}  // namespace armlab::widgets
