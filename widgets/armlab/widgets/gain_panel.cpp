#include "armlab/widgets/gain_panel.hpp"

#include <QDoubleSpinBox>
#include <QGridLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QMouseEvent>
#include <QPushButton>
#include <QScrollArea>
#include <QSignalBlocker>
#include <QStyle>
#include <QStyleOptionSlider>
#include <algorithm>
#include <cmath>
#include <limits>

namespace armlab::widgets {

namespace {
int decimalsFor(const ParameterSpec& spec) {
  // Enough to show a 1 % step of the smallest useful value; the spin box steps adaptively (about 1 %).
  if (spec.minimum > 0 || spec.defaultValue > 0) {
    const double smallest = spec.minimum > 0 ? spec.minimum : spec.defaultValue / 100.0;
    return std::clamp(static_cast<int>(std::ceil(2.0 - std::log10(smallest))), 2, 8);
  }
  const double span = spec.maximum - spec.minimum;
  return span <= 0 ? 4 : std::clamp(static_cast<int>(std::ceil(3.0 - std::log10(span))), 2, 6);
}

QString unitText(const std::string& unit) { return unit.empty() ? QString() : QStringLiteral(" [%1]").arg(QString::fromStdString(unit)); }
}  // namespace

// ------------------------------------------------------------------------------------------------ GainSlider
GainSlider::GainSlider(QWidget* parent) : QSlider(Qt::Horizontal, parent) {
  setRange(0, GainPanel::kSliderSteps);
  setSingleStep(kArrowSteps);
  setPageStep(10 * kArrowSteps);
}

void GainSlider::mousePressEvent(QMouseEvent* event) {
  // A press anywhere starts a relative drag from the current value (no jump to the pointer): tuning moves a gain
  // from where it is.
  if (event->button() != Qt::LeftButton) return QSlider::mousePressEvent(event);
  dragging_ = true;
  dragStartX_ = event->position().x();
  dragStartValue_ = value();
  setSliderDown(true);
  event->accept();
}

void GainSlider::mouseMoveEvent(QMouseEvent* event) {
  if (!dragging_) return QSlider::mouseMoveEvent(event);
  QStyleOptionSlider option;
  initStyleOption(&option);
  const QRect groove = style()->subControlRect(QStyle::CC_Slider, &option, QStyle::SC_SliderGroove, this);
  const QRect handle = style()->subControlRect(QStyle::CC_Slider, &option, QStyle::SC_SliderHandle, this);
  const double travel = std::max(1, groove.width() - handle.width());
  const Qt::KeyboardModifiers modifiers = event->modifiers();
  const double speed = modifiers & Qt::ControlModifier ? 10.0 : modifiers & Qt::ShiftModifier ? 0.1 : 1.0;
  const double steps = (event->position().x() - dragStartX_) / travel * (maximum() - minimum()) * speed;
  setValue(std::clamp(dragStartValue_ + static_cast<int>(std::lround(steps)), minimum(), maximum()));
  event->accept();
}

void GainSlider::mouseReleaseEvent(QMouseEvent* event) {
  if (!dragging_) return QSlider::mouseReleaseEvent(event);
  dragging_ = false;
  setSliderDown(false);
  event->accept();
  emit adjusted();
}

void GainSlider::keyPressEvent(QKeyEvent* event) {
  if ((event->key() == Qt::Key_Left || event->key() == Qt::Key_Right) && (event->modifiers() & Qt::ShiftModifier)) {
    setValue(value() + (event->key() == Qt::Key_Right ? 1 : -1));
    event->accept();
  } else {
    QSlider::keyPressEvent(event);
  }
  emit adjusted();
}

// ------------------------------------------------------------------------------------------------ GainPanel
GainPanel::GainPanel(QWidget* parent) : QTabWidget(parent) { setDocumentMode(true); }

SliderSpan GainPanel::spanAround(const ParameterSpec& spec, double centre) {
  SliderSpan span;
  if (centre > 0) {
    span.logarithmic = true;
    span.low = std::max(spec.minimum, centre / kSpanFactor);
    span.high = std::min(spec.maximum, centre * kSpanFactor);
    if (span.low <= 0) span.low = std::min(centre, span.high) / kSpanFactor;  // a log span needs low > 0
    if (!(span.high > span.low)) span.logarithmic = false;
    return span;
  }
  if (spec.maximum - spec.minimum <= 2.0) {
    span.low = spec.minimum, span.high = spec.maximum;
  } else {
    span.low = std::max(spec.minimum, centre - 1.0), span.high = std::min(spec.maximum, centre + 1.0);
  }
  return span;
}

double GainPanel::sliderToValue(const SliderSpan& span, int position) {
  const double f = std::clamp(position, 0, kSliderSteps) / static_cast<double>(kSliderSteps);
  if (span.logarithmic) return span.low * std::pow(span.high / span.low, f);
  return span.low + f * (span.high - span.low);
}

int GainPanel::valueToSlider(const SliderSpan& span, double value) {
  if (!(span.high > span.low)) return 0;
  const double v = std::clamp(value, span.low, span.high);
  const double f = span.logarithmic ? std::log(v / span.low) / std::log(span.high / span.low)
                                    : (v - span.low) / (span.high - span.low);
  return static_cast<int>(std::lround(f * kSliderSteps));
}

void GainPanel::setControllers(const std::vector<ControllerParameters>& controllers) {
  while (count() > 0) {
    QWidget* page = widget(0);
    removeTab(0);
    delete page;
  }
  rows_.clear();
  restoreButtons_.clear();
  for (std::size_t c = 0; c < controllers.size(); ++c) {
    const ControllerParameters& controller = controllers[c];
    auto* page = new QWidget;
    auto* grid = new QGridLayout(page);
    grid->setContentsMargins(4, 4, 4, 4);
    grid->setVerticalSpacing(2);
    int row = 0;
    if (!controller.note.isEmpty()) {
      auto* note = new QLabel(controller.note);
      note->setWordWrap(true);
      note->setStyleSheet("color: #b06000;");
      grid->addWidget(note, row++, 0, 1, 3);
    }
    const int controllerIndex = static_cast<int>(c);
    for (std::size_t p = 0; p < controller.specs.size(); ++p) {
      const ParameterSpec& spec = controller.specs[p];
      const double value = p < controller.values.size() ? controller.values[p] : spec.defaultValue;
      const double fallback = p < controller.defaults.size() ? controller.defaults[p] : spec.defaultValue;
      const QString name = QString::fromStdString(spec.name);
      auto* label = new QLabel(name + unitText(spec.unit));
      const QString tip = QString::fromStdString(spec.description) +
                          tr("\ndefault %1; accepted %2 … %3 (type any of it in the box)\nDrag: Ctrl coarse, Shift fine; "
                             "←/→ step (Shift: finer); release at an end to go further")
                              .arg(fallback).arg(spec.minimum).arg(spec.maximum);
      label->setToolTip(tip);
      auto* slider = new GainSlider;
      slider->setObjectName(QStringLiteral("gain-slider:%1:%2").arg(c).arg(name));
      slider->setToolTip(tip);
      auto* spin = new QDoubleSpinBox;
      spin->setObjectName(QStringLiteral("gain-spin:%1:%2").arg(c).arg(name));
      spin->setDecimals(spec.structural ? 0 : decimalsFor(spec));  // a structural parameter is a whole number
      spin->setRange(spec.minimum, spec.maximum);
      spin->setStepType(QAbstractSpinBox::AdaptiveDecimalStepType);
      spin->setKeyboardTracking(false);
      spin->setMinimumWidth(84);
      spin->setToolTip(tip);
      if (spec.structural) {
        // A structural parameter (the RBF node count) sizes the controller's state: it cannot change a running
        // simulation, so typing it rebuilds the run from t = 0 (structuralParameterChanged); no slider.
        const QString fixed = tr("%1 fixes the controller's state size: a new value restarts the run from t = 0\n")
                                  .arg(name);
        label->setToolTip(fixed + tip);
        slider->setEnabled(false);
        spin->setToolTip(fixed + tip);
      }
      grid->addWidget(label, row, 0);
      grid->addWidget(slider, row, 1);
      grid->addWidget(spin, row, 2);
      ++row;
      // The span is centred on the default, and widened to the current value if that lies outside.
      SliderSpan span = spanAround(spec, fallback);
      if (value < span.low || value > span.high) span = spanAround(spec, value);
      rows_.push_back(Row{controllerIndex, spec, fallback, span, label, slider, spin});
      const std::size_t index = rows_.size() - 1;
      show(rows_[index], value);
      connect(slider, &QSlider::valueChanged, this, [this, index](int position) {
        Row& r = rows_[index];
        const double v = sliderToValue(r.span, position);
        show(r, v);
        emit parameterChanged(r.controller, QString::fromStdString(r.spec.name), r.spin->value());
      });
      connect(slider, &GainSlider::adjusted, this, [this, index] {
        // Let go at an end: the span re-centres on the value, so the next drag goes further.
        Row& r = rows_[index];
        const int position = r.slider->value();
        if (position > 0 && position < kSliderSteps) return;
        r.span = spanAround(r.spec, r.spin->value());
        show(r, r.spin->value());
      });
      connect(spin, &QDoubleSpinBox::valueChanged, this, [this, index](double v) {
        Row& r = rows_[index];
        if (v < r.span.low || v > r.span.high) r.span = spanAround(r.spec, v);
        show(r, v);
        if (r.spec.structural) emit structuralParameterChanged(r.controller, QString::fromStdString(r.spec.name), v);
        else emit parameterChanged(r.controller, QString::fromStdString(r.spec.name), v);
      });
    }
    if (controller.specs.empty()) grid->addWidget(new QLabel(tr("This controller has no tunable parameters.")), row++, 0, 1, 3);
    auto* restore = new QPushButton(tr("Restore defaults"));
    restore->setObjectName(QStringLiteral("gain-restore:%1").arg(c));
    restore->setToolTip(tr("Every gain of %1 back to its default (the robot's, scaled to its joint inertias)").arg(controller.label));
    restore->setEnabled(!controller.specs.empty());
    connect(restore, &QPushButton::clicked, this, [this, controllerIndex] { restoreDefaults(controllerIndex); });
    grid->addWidget(restore, row++, 0, 1, 3);
    restoreButtons_.push_back(restore);
    grid->setRowStretch(row, 1);
    grid->setColumnStretch(1, 1);
    auto* scroll = new QScrollArea;
    scroll->setWidget(page);
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    addTab(scroll, controller.label);
  }
}

void GainPanel::show(Row& row, double value) {
  const QSignalBlocker blockSpin(row.spin), blockSlider(row.slider);
  row.spin->setValue(value);
  row.slider->setValue(valueToSlider(row.span, value));
  QFont font = row.label->font();
  const bool changed = std::abs(row.spin->value() - row.defaultValue) > 1e-9 * std::max(1.0, std::abs(row.defaultValue));
  if (font.bold() != changed) {
    font.setBold(changed);
    row.label->setFont(font);
  }
}

GainPanel::Row* GainPanel::find(int controller, const QString& name) {
  for (Row& row : rows_)
    if (row.controller == controller && QString::fromStdString(row.spec.name) == name) return &row;
  return nullptr;
}

const GainPanel::Row* GainPanel::find(int controller, const QString& name) const {
  return const_cast<GainPanel*>(this)->find(controller, name);
}

QSlider* GainPanel::slider(int controller, const QString& name) const {
  const Row* row = find(controller, name);
  return row ? row->slider : nullptr;
}

QDoubleSpinBox* GainPanel::spinBox(int controller, const QString& name) const {
  const Row* row = find(controller, name);
  return row ? row->spin : nullptr;
}

QPushButton* GainPanel::restoreButton(int controller) const {
  return controller >= 0 && controller < static_cast<int>(restoreButtons_.size()) ? restoreButtons_[static_cast<std::size_t>(controller)] : nullptr;
}

double GainPanel::defaultValue(int controller, const QString& name) const {
  const Row* row = find(controller, name);
  return row ? row->defaultValue : std::numeric_limits<double>::quiet_NaN();
}

SliderSpan GainPanel::span(int controller, const QString& name) const {
  const Row* row = find(controller, name);
  return row ? row->span : SliderSpan{};
}

void GainPanel::setValue(int controller, const QString& name, double value) {
  if (Row* row = find(controller, name)) {
    if (value < row->span.low || value > row->span.high) row->span = spanAround(row->spec, value);
    show(*row, value);
  }
}

void GainPanel::restoreDefaults(int controller) {
  for (Row& row : rows_) {
    if (row.controller != controller || row.spec.structural) continue;
    const double before = row.spin->value();
    row.span = spanAround(row.spec, row.defaultValue);
    show(row, row.defaultValue);
    if (row.spin->value() != before) emit parameterChanged(controller, QString::fromStdString(row.spec.name), row.spin->value());
  }
}

}  // namespace armlab::widgets
