#include "lmi_tab.hpp"

#include <QChart>
#include <QChartView>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineSeries>
#include <QLogValueAxis>
#include <QPushButton>
#include <QScatterSeries>
#include <QVBoxLayout>
#include <QValueAxis>

namespace armlab::gui {

using namespace armlab::lmi;

LmiTab::LmiTab(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto* bar = new QHBoxLayout;
  bar->addWidget(new QLabel(tr("Gain bound ȳ (spectral norm of Y = F Q)")));
  bound_ = new QDoubleSpinBox;
  bound_->setObjectName("lmiBound");
  bound_->setRange(0.1, 1e5);
  bound_->setDecimals(2);
  bound_->setValue(50.0);
  bar->addWidget(bound_);
  bar->addStretch(1);
  layout->addLayout(bar);
  // The actions on a row of their own: on one row with the bound they made the tab 810 px wide, and it scrolled
  // sideways in the middle column of a 1280-pixel window.
  auto* actions = new QHBoxLayout;
  computeButton_ = new QPushButton(tr("Synthesize and plot γ vs bound"));
  actions->addWidget(computeButton_);
  applyButton_ = new QPushButton(tr("Apply kp, kv to P-SMC / hybrid and re-run"));
  applyButton_->setEnabled(false);
  actions->addWidget(applyButton_);
  actions->addStretch(1);
  layout->addLayout(actions);
  summary_ = new QLabel(tr("The LMI synthesis maximises γ for the error dynamics ë + kv ė + kp e = 0 (E15) within the bound; "
                           "E14: the gains sit on the bound, so the bound is what the user trades against γ."));
  summary_->setWordWrap(true);
  layout->addWidget(summary_);

  auto* chart = new QChart;
  chart->setTitle(tr("γ against the gain bound (E14)"));
  curveSeries_ = new QLineSeries;
  curveSeries_->setName(tr("γ (SDP optimum)"));
  chosen_ = new QScatterSeries;
  chosen_->setName(tr("current bound"));
  chosen_->setMarkerSize(10);
  chart->addSeries(curveSeries_);
  chart->addSeries(chosen_);
  auto* x = new QLogValueAxis;
  x->setTitleText(tr("gain bound ȳ [–]"));
  x->setBase(10);
  x->setLabelFormat("%g");
  x->setRange(1, 1000);
  auto* y = new QValueAxis;
  y->setTitleText(tr("γ [–]"));
  y->setRange(0, 1);
  chart->addAxis(x, Qt::AlignBottom);
  chart->addAxis(y, Qt::AlignLeft);
  for (QAbstractSeries* s : {static_cast<QAbstractSeries*>(curveSeries_), static_cast<QAbstractSeries*>(chosen_)}) {
    s->attachAxis(x);
    s->attachAxis(y);
  }
  chartView_ = new QChartView(chart);
  chartView_->setRenderHint(QPainter::Antialiasing);
  layout->addWidget(chartView_, 1);

  connect(computeButton_, &QPushButton::clicked, this, &LmiTab::compute);
  connect(applyButton_, &QPushButton::clicked, this, [this] {
    if (!synthesis_ || synthesis_->status != SdpStatus::Optimal) return;
    emit applyGains(std::vector<double>(synthesis_->kp.data(), synthesis_->kp.data() + synthesis_->kp.size()),
                    std::vector<double>(synthesis_->kv.data(), synthesis_->kv.data() + synthesis_->kv.size()));
  });
  connect(this, &LmiTab::computed, this, &LmiTab::showResults);
}

LmiTab::~LmiTab() {
  if (worker_.joinable()) worker_.join();
}

void LmiTab::compute() {
  if (busy()) return;
  if (worker_.joinable()) worker_.join();
  computeButton_->setEnabled(false);
  summary_->setText(tr("Solving the LMIs …"));
  done_ = false;
  SynthesisOptions options;
  options.dof = dof_;
  options.gainBound = bound_->value();
  worker_ = std::thread([this, options] {
    std::optional<GainSynthesis> synthesis;
    std::vector<TradeOffPoint> curve;
    QString error;
    try {
      synthesis = synthesizeGains(options);
      curve = gammaVersusBound(options, logSpacedBounds(1.0, 1000.0, 13));
    } catch (const std::exception& e) {
      error = QString::fromUtf8(e.what());
    }
    QMetaObject::invokeMethod(this, [this, synthesis = std::move(synthesis), curve = std::move(curve), error]() mutable {
      synthesis_ = std::move(synthesis);
      curve_ = std::move(curve);
      done_ = true;
      if (worker_.joinable()) worker_.join();
      computeButton_->setEnabled(true);
      if (!error.isEmpty()) {
        summary_->setText(tr("LMI failed: %1").arg(error));
        emit failed(error);
      }
      emit computed();
    }, Qt::QueuedConnection);
  });
}

void LmiTab::showResults() {
  QList<QPointF> points;
  for (const TradeOffPoint& p : curve_)
    if (p.status == SdpStatus::Optimal) points.append(QPointF(p.gainBound, p.gamma));
  curveSeries_->replace(points);
  chosen_->clear();
  applyButton_->setEnabled(false);
  if (!synthesis_) return;
  const GainSynthesis& s = *synthesis_;
  if (s.status != SdpStatus::Optimal) {
    summary_->setText(tr("Bound %1: %2 — %3").arg(s.options.gainBound).arg(QString::fromUtf8(toString(s.status)),
                                                                           QString::fromStdString(s.message)));
    return;
  }
  chosen_->replace(QList<QPointF>{QPointF(s.options.gainBound, s.gamma)});
  QString gains;
  for (Eigen::Index j = 0; j < s.kp.size(); ++j)
    gains += tr("joint %1: kp = %2, kv = %3;  ").arg(j + 1).arg(s.kp[j], 0, 'g', 5).arg(s.kv[j], 0, 'g', 5);
  summary_->setText(tr("Bound %1: γ = %2 (β = %3, exact sup‖(jωI − A)⁻¹‖² = %4), %5 SDP iterations. %6")
                        .arg(s.options.gainBound).arg(s.gamma, 0, 'g', 5).arg(s.beta, 0, 'g', 5).arg(s.exactBeta, 0, 'g', 5)
                        .arg(s.iterations).arg(gains));
  applyButton_->setEnabled(true);
}

}  // namespace armlab::gui
