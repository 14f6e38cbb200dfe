#pragma once
// armlab-figures' drawing jobs, shared by its two modes (one scenario from the command line; a manifest of jobs
// written by 'armlab-cli replicate', issue 14).
#include <QSize>
#include <QString>
#include <QStringList>

#include "armlab/scenario/scenario.hpp"

namespace armlab::figures {

/// Runs every controller of `scenario` and writes position, error and torque per joint as <quantity>_q<j>.<format>
/// in `outDir` when `singleCharts` (with charts.pdf, one chart per page, when `allPagesPdf`), and for joint j with an entry in
/// `thesisFigures` ("4.1") the thesis's layout, figure_4_1.<format>: that link's position, error and torque stacked.
/// Returns 3 if a run diverged, else 0.
int drawScenarioCharts(const Scenario& scenario, const QString& outDir, const QStringList& formats, QSize size,
                       double dpi, bool allPagesPdf, const QStringList& thesisFigures, bool singleCharts);

/// Runs the jobs of a manifest (JSON, docs/replication.md): "scenario" (as above), "series" (columns of a
/// long-format CSV against t, one series per run and column) and "pdf" (an HTML file printed to PDF). Returns
/// the worst job's exit code; throws InputError for a malformed manifest.
int runManifest(const std::string& path);

}  // namespace armlab::figures
