#pragma once
// Gain sliders with spin boxes generated from each controller's ParameterSpec list (name, unit, range, default,
// description), one page per compared controller. A change is emitted at once; the window forwards it to the
// simulation thread, which applies it between steps.
#include <QString>
#include <QTabWidget>
#include <vector>

#include "armlab/control/parameter.hpp"

class QSlider;
class QDoubleSpinBox;

namespace armlab::widgets {

struct ControllerParameters {
  QString label;
  QString note;                       ///< shown above the sliders (e.g. C9's remark)
  std::vector<ParameterSpec> specs;
  std::vector<double> values;         ///< current values, specs.size()
};

class GainPanel : public QTabWidget {
  Q_OBJECT
 public:
  explicit GainPanel(QWidget* parent = nullptr);
  void setControllers(const std::vector<ControllerParameters>& controllers);
  /// The slider of `name` on controller page `controller` (objectName "gain-slider:<controller>:<name>"), or null.
  QSlider* slider(int controller, const QString& name) const;
  QDoubleSpinBox* spinBox(int controller, const QString& name) const;
  /// Sets a value from outside (LMI gains, a loaded scenario) without emitting parameterChanged.
  void setValue(int controller, const QString& name, double value);

  /// Slider positions 0…kSliderSteps map onto [min, max]; log-spaced when the range spans over two decades.
  static constexpr int kSliderSteps = 1000;
  static double sliderToValue(const ParameterSpec& spec, int position);
  static int valueToSlider(const ParameterSpec& spec, double value);

 signals:
  void parameterChanged(int controller, const QString& name, double value);

 private:
  struct Row {
    int controller;
    ParameterSpec spec;
    QSlider* slider;
    QDoubleSpinBox* spin;
  };
  std::vector<Row> rows_;
};

}  // namespace armlab::widgets
