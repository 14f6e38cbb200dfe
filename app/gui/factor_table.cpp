#include "factor_table.hpp"

#include <QHeaderView>
#include <QTableWidget>
#include <set>

namespace armlab::gui {

QTableWidget* makeFactorTable(const QString& objectName) {
  auto* table = new QTableWidget(0, 5);
  table->setObjectName(objectName);
  table->setHorizontalHeaderLabels(
      {QObject::tr("scenario key path"), QObject::tr("distribution"), QObject::tr("min"), QObject::tr("max"),
       QObject::tr("integer")});
  table->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table->horizontalHeader()->setSectionResizeMode(0, QHeaderView::Stretch);
  table->verticalHeader()->setVisible(false);
  return table;
}

void appendFactorRow(QTableWidget* table, const QStringList& cells) {
  const int row = table->rowCount();
  table->insertRow(row);
  for (int c = 0; c < 5; ++c) table->setItem(row, c, new QTableWidgetItem(c < cells.size() ? cells[c] : QString()));
}

nlohmann::json factorsJson(const QTableWidget* table) {
  nlohmann::json factors = nlohmann::json::array();
  for (int r = 0; r < table->rowCount(); ++r) {
    auto text = [&](int c) { return table->item(r, c) ? table->item(r, c)->text().trimmed() : QString(); };
    if (text(0).isEmpty()) continue;
    nlohmann::json distribution;
    if (text(1).startsWith('{')) {
      // A distribution given whole (loaded from a spec file); text that is not JSON goes to the parser as a string,
      // which refuses it naming the factor.
      distribution = nlohmann::json::parse(text(1).toStdString(), nullptr, false);
      if (distribution.is_discarded()) distribution = text(1).toStdString();
    } else {
      distribution = {{"kind", text(1).toStdString()}};
      bool okMin = false, okMax = false;
      const double minimum = text(2).toDouble(&okMin), maximum = text(3).toDouble(&okMax);
      distribution["min"] = okMin ? nlohmann::json(minimum) : nlohmann::json(text(2).toStdString());
      distribution["max"] = okMax ? nlohmann::json(maximum) : nlohmann::json(text(3).toStdString());
    }
    factors.push_back({{"path", text(0).toStdString()},
                       {"distribution", distribution},
                       {"integer", text(4).startsWith("y", Qt::CaseInsensitive)}});
  }
  return factors;
}

void showFactors(QTableWidget* table, const nlohmann::json& factors) {
  table->setRowCount(0);
  if (!factors.is_array()) return;
  for (const nlohmann::json& factor : factors) {
    if (!factor.is_object()) continue;
    const nlohmann::json distribution = factor.value("distribution", nlohmann::json::object());
    const bool integer = factor.value("integer", false) == true;
    const QString path = QString::fromStdString(factor.value("path", std::string()));
    // min and max alone (with the kind) fit the columns; anything else is kept whole as its JSON text.
    bool plain = distribution.is_object() && distribution.contains("min") && distribution.contains("max") &&
                 distribution.at("min").is_number() && distribution.at("max").is_number() &&
                 distribution.value("kind", nlohmann::json()).is_string();
    if (plain)
      for (const auto& [key, value] : distribution.items()) plain = plain && std::set<std::string>{"kind", "min", "max"}.count(key);
    if (plain)
      appendFactorRow(table, {path, QString::fromStdString(distribution.at("kind").get<std::string>()),
                              QString::number(distribution.at("min").get<double>(), 'g', 17),
                              QString::number(distribution.at("max").get<double>(), 'g', 17), integer ? "yes" : "no"});
    else
      appendFactorRow(table, {path, QString::fromStdString(distribution.dump()), "–", "–", integer ? "yes" : "no"});
  }
}

}  // namespace armlab::gui
