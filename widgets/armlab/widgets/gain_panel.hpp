#pragma once
// Gain sliders with spin boxes generated from each controller's ParameterSpec list (name, unit, range, default,
// description), one page per compared controller. A change is emitted at once; the window forwards it to the
// simulation thread, which applies it between steps.
//
// Tuning (issue 11, item 3): a slider spans a useful range around its parameter's default (the robot's, when the
// window scales it to the joint inertias), not the whole accepted range: ×/÷ kSpanFactor on a log scale (the default
// in the middle), so a 10 px drag changes a gain by a few per cent. Releasing the handle at an end re-centres the
// span on the value (drag again to go further); Ctrl while dragging moves ten times as fast (coarse), Shift ten
// times as slowly (fine). Keys: ←/→ one step (Shift: a tenth), PgUp/PgDn ten steps. The spin box takes typed
// values anywhere in the accepted range (Enter) and steps by about 1 % (adaptive decimal steps). "Restore defaults"
// on each page brings that controller's defaults back; a changed gain's name is shown in bold.
#include <QSlider>
#include <QString>
#include <QTabWidget>
#include <vector>

#include "armlab/control/parameter.hpp"

class QDoubleSpinBox;
class QLabel;
class QPushButton;

namespace armlab::widgets {

struct ControllerParameters {
  QString label;
  QString note;                       ///< shown above the sliders (e.g. C9's remark)
  std::vector<ParameterSpec> specs;
  std::vector<double> values;         ///< current values, specs.size()
  std::vector<double> defaults;       ///< what Restore defaults sets (empty: each spec's defaultValue)
};

/// The values a slider covers: [low, high], log-spaced when `logarithmic`.
struct SliderSpan {
  double low = 0, high = 1;
  bool logarithmic = false;
};

/// A gain slider: Ctrl-drag coarse, Shift-drag and Shift+arrow fine (see the file comment).
class GainSlider : public QSlider {
  Q_OBJECT
 public:
  explicit GainSlider(QWidget* parent = nullptr);
  static constexpr int kArrowSteps = 10;   ///< ←/→ (Shift: 1)
 signals:
  /// The user let go of the handle (mouse) or finished a key step.
  void adjusted();

 protected:
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;

 private:
  bool dragging_ = false;
  double dragStartX_ = 0;
  int dragStartValue_ = 0;
};

class GainPanel : public QTabWidget {
  Q_OBJECT
 public:
  explicit GainPanel(QWidget* parent = nullptr);
  void setControllers(const std::vector<ControllerParameters>& controllers);
  /// The slider of `name` on controller page `controller` (objectName "gain-slider:<controller>:<name>"), or null.
  QSlider* slider(int controller, const QString& name) const;
  QDoubleSpinBox* spinBox(int controller, const QString& name) const;
  /// Page `controller`'s Restore defaults button (objectName "gain-restore:<controller>").
  QPushButton* restoreButton(int controller) const;
  /// Sets a value from outside (LMI gains, a loaded scenario) without emitting parameterChanged.
  void setValue(int controller, const QString& name, double value);
  /// Sets every gain of `controller` back to its default, emitting parameterChanged for each that changes.
  void restoreDefaults(int controller);
  /// The default of `name` on page `controller` (NaN if there is none).
  double defaultValue(int controller, const QString& name) const;
  /// The current slider span of `name` on page `controller`.
  SliderSpan span(int controller, const QString& name) const;

  /// Slider positions 0…kSliderSteps map onto the span.
  static constexpr int kSliderSteps = 1000;
  /// A slider covers default / kSpanFactor … default · kSpanFactor (log) at first.
  static constexpr double kSpanFactor = 1.4142135623730951;
  /// The span around `centre` within the spec's accepted range: log ×/÷ kSpanFactor for centre > 0; for a zero
  /// centre a linear span (the whole range if it is at most 2 units wide, else ±1 unit about the centre).
  static SliderSpan spanAround(const ParameterSpec& spec, double centre);
  static double sliderToValue(const SliderSpan& span, int position);
  static int valueToSlider(const SliderSpan& span, double value);

 signals:
  void parameterChanged(int controller, const QString& name, double value);
  /// A structural parameter (ParameterSpec::structural, e.g. the RBF node count) was typed: it cannot change a
  /// running simulation, so the receiver rebuilds the run with it.
  void structuralParameterChanged(int controller, const QString& name, double value);

 private:
  struct Row {
    int controller;
    ParameterSpec spec;
    double defaultValue;
    SliderSpan span;
    QLabel* label;
    GainSlider* slider;
    QDoubleSpinBox* spin;
  };
  Row* find(int controller, const QString& name);
  const Row* find(int controller, const QString& name) const;
  /// Shows `value` in the row's slider and spin box without signals, and marks a changed gain.
  void show(Row& row, double value);
  std::vector<Row> rows_;
  std::vector<QPushButton*> restoreButtons_;
};

}  // namespace armlab::widgets
