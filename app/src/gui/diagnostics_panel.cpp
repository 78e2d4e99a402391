// diagnostics_panel.cpp - fills the tree from ks::sim::Diagnostics and forwards activation.
#include "gui/diagnostics_panel.h"

#include <QFileInfo>
#include <QHeaderView>

namespace ks::app {

DiagnosticsPanel::DiagnosticsPanel(QWidget *parent) : QTreeWidget(parent)
{
    setColumnCount(3);
    setHeaderLabels({tr("Severity"), tr("Location"), tr("Message")});
    setRootIsDecorated(false);
    setUniformRowHeights(true);
    header()->setSectionResizeMode(2, QHeaderView::Stretch);
    connect(this, &QTreeWidget::itemActivated, this, [this](QTreeWidgetItem *item, int) {
        activateRow(indexOfTopLevelItem(item));
    });
}

void DiagnosticsPanel::setDiagnostics(const ks::sim::Diagnostics &diagnostics)
{
    m_diagnostics = diagnostics;
    clear();
    for (const auto &d : diagnostics) {
        QString severity = tr("error");
        QColor colour(200, 30, 30);
        if (d.severity == ks::sim::Severity::Warning) {
            severity = tr("warning");
            colour = QColor(190, 120, 0);
        } else if (d.severity == ks::sim::Severity::Note) {
            severity = tr("note");
            colour = QColor(60, 60, 60);
        }
        QString where = QFileInfo(QString::fromStdString(d.file)).fileName();
        if (d.line > 0)
            where += QStringLiteral(":%1").arg(d.line);
        if (d.column > 0)
            where += QStringLiteral(":%1").arg(d.column);
        QString message = QString::fromStdString(d.message);
        if (!d.field.empty())
            message += QStringLiteral(" [%1]").arg(QString::fromStdString(d.field));
        if (!d.hint.empty())
            message += QStringLiteral(" — %1").arg(QString::fromStdString(d.hint));
        auto *item = new QTreeWidgetItem(this, {severity, where, message});
        item->setForeground(0, colour);
        item->setToolTip(2, message);
    }
    resizeColumnToContents(0);
    resizeColumnToContents(1);
}

void DiagnosticsPanel::activateRow(int index)
{
    if (index < 0 || index >= static_cast<int>(m_diagnostics.size()))
        return;
    const auto &d = m_diagnostics[static_cast<size_t>(index)];
    setCurrentItem(topLevelItem(index));
    emit activated(QString::fromStdString(d.file), d.line, d.column);
}

} // namespace ks::app
