#include "armlab/widgets/gain_panel.hpp"

#include <QDoubleSpinBox>
#include <QGridLayout>
#include <QLabel>
#include <QScrollArea>
#include <QSignalBlocker>
#include <QSlider>
#include <algorithm>
#include <cmath>

namespace armlab::widgets {

namespace {
bool logarithmic(const ParameterSpec& spec) { return spec.minimum > 0 && spec.maximum / spec.minimum > 100.0; }

int decimalsFor(const ParameterSpec& spec) {
  const double span = spec.maximum - spec.minimum;
  if (logarithmic(spec) || span <= 0) return 4;
  return std::clamp(static_cast<int>(std::ceil(3.0 - std::log10(span))), 0, 6);
}

QString unitText(const std::string& unit) { return unit.empty() ? QString() : QStringLiteral(" [%1]").arg(QString::fromStdString(unit)); }
}  // namespace

GainPanel::GainPanel(QWidget* parent) : QTabWidget(parent) { setDocumentMode(true); }

double GainPanel::sliderToValue(const ParameterSpec& spec, int position) {
  const double f = std::clamp(position, 0, kSliderSteps) / static_cast<double>(kSliderSteps);
  if (logarithmic(spec)) return spec.minimum * std::pow(spec.maximum / spec.minimum, f);
  return spec.minimum + f * (spec.maximum - spec.minimum);
}

int GainPanel::valueToSlider(const ParameterSpec& spec, double value) {
  if (!(spec.maximum > spec.minimum)) return 0;
  const double v = std::clamp(value, spec.minimum, spec.maximum);
  const double f = logarithmic(spec) ? std::log(v / spec.minimum) / std::log(spec.maximum / spec.minimum)
                                     : (v - spec.minimum) / (spec.maximum - spec.minimum);
  return static_cast<int>(std::lround(f * kSliderSteps));
}

void GainPanel::setControllers(const std::vector<ControllerParameters>& controllers) {
  while (count() > 0) {
    QWidget* page = widget(0);
    removeTab(0);
    delete page;
  }
  rows_.clear();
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
    for (std::size_t p = 0; p < controller.specs.size(); ++p) {
      const ParameterSpec& spec = controller.specs[p];
      const double value = p < controller.values.size() ? controller.values[p] : spec.defaultValue;
      const QString name = QString::fromStdString(spec.name);
      auto* label = new QLabel(name + unitText(spec.unit));
      const QString tip = QString::fromStdString(spec.description) +
                          QStringLiteral("\nrange %1 … %2, default %3").arg(spec.minimum).arg(spec.maximum).arg(spec.defaultValue);
      label->setToolTip(tip);
      auto* slider = new QSlider(Qt::Horizontal);
      slider->setRange(0, kSliderSteps);
      slider->setObjectName(QStringLiteral("gain-slider:%1:%2").arg(c).arg(name));
      slider->setToolTip(tip);
      slider->setValue(valueToSlider(spec, value));
      auto* spin = new QDoubleSpinBox;
      spin->setObjectName(QStringLiteral("gain-spin:%1:%2").arg(c).arg(name));
      spin->setDecimals(decimalsFor(spec));
      spin->setRange(spec.minimum, spec.maximum);
      spin->setValue(value);
      spin->setKeyboardTracking(false);
      spin->setMinimumWidth(84);
      spin->setToolTip(tip);
      grid->addWidget(label, row, 0);
      grid->addWidget(slider, row, 1);
      grid->addWidget(spin, row, 2);
      ++row;
      const int controllerIndex = static_cast<int>(c);
      connect(slider, &QSlider::valueChanged, this, [this, spec, spin, controllerIndex, name](int position) {
        const double v = sliderToValue(spec, position);
        {
          const QSignalBlocker block(spin);
          spin->setValue(v);
        }
        emit parameterChanged(controllerIndex, name, spin->value());
      });
      connect(spin, &QDoubleSpinBox::valueChanged, this, [this, spec, slider, controllerIndex, name](double v) {
        {
          const QSignalBlocker block(slider);
          slider->setValue(valueToSlider(spec, v));
        }
        emit parameterChanged(controllerIndex, name, v);
      });
      rows_.push_back(Row{controllerIndex, spec, slider, spin});
    }
    if (controller.specs.empty()) grid->addWidget(new QLabel(tr("This controller has no tunable parameters.")), row++, 0, 1, 3);
    grid->setRowStretch(row, 1);
    grid->setColumnStretch(1, 1);
    auto* scroll = new QScrollArea;
    scroll->setWidget(page);
    scroll->setWidgetResizable(true);
    scroll->setFrameShape(QFrame::NoFrame);
    addTab(scroll, controller.label);
  }
}

QSlider* GainPanel::slider(int controller, const QString& name) const {
  for (const Row& row : rows_)
    if (row.controller == controller && QString::fromStdString(row.spec.name) == name) return row.slider;
  return nullptr;
}

QDoubleSpinBox* GainPanel::spinBox(int controller, const QString& name) const {
  for (const Row& row : rows_)
    if (row.controller == controller && QString::fromStdString(row.spec.name) == name) return row.spin;
  return nullptr;
}

void GainPanel::setValue(int controller, const QString& name, double value) {
  for (const Row& row : rows_) {
    if (row.controller != controller || QString::fromStdString(row.spec.name) != name) continue;
    const QSignalBlocker blockSpin(row.spin), blockSlider(row.slider);
    row.spin->setValue(value);
    row.slider->setValue(valueToSlider(row.spec, value));
  }
}

}  // namespace armlab::widgets
