#pragma once
// The table of a sweep's factors that the Robustness tab (a sweep) and the Tune tab (a robust cost) edit: one row per
// factor — scenario key path, distribution, min, max, integer — turned into the "factors" array of the sweep format
// (docs/sweeps.md) for the core's own parser (sweep::parseDraws) to read and check. Nothing is validated here: a
// number that does not parse goes to the parser as text, which names the factor and the key.
#include <QStringList>

#include <nlohmann/json.hpp>

class QTableWidget;

namespace armlab::gui {

/// An empty factor table (key path, distribution, min, max, integer) named `objectName`.
QTableWidget* makeFactorTable(const QString& objectName);
/// Appends a row of five cells: path, distribution kind (or a whole distribution object as JSON text, e.g. a
/// normal's {"kind":"normal","mean":0,"sd":1}; min and max are then unused), min, max, "yes"/"no".
void appendFactorRow(QTableWidget* table, const QStringList& cells);
/// The rows as a sweep's "factors" array (rows without a path are skipped).
nlohmann::json factorsJson(const QTableWidget* table);
/// Replaces the rows by a sweep's "factors" array as a spec file has it (a distribution other than a plain
/// min/max one is shown as its JSON text).
void showFactors(QTableWidget* table, const nlohmann::json& factors);

}  // namespace armlab::gui
