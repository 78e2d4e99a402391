// breakpoint_panel.cpp - the Breakpoints dock.
#include "gui/breakpoint_panel.h"

#include "gui/debug_controller.h"

#include "ks/sim/grading/monitors.h"

#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QTreeWidget>
#include <QVBoxLayout>

namespace ks::app {

BreakpointPanel::BreakpointPanel(DebugController *debug, QWidget *parent) : QWidget(parent), m_debug(debug)
{
    auto *layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    auto *row = new QHBoxLayout;
    m_condition = new QLineEdit(this);
    m_condition->setPlaceholderText(tr("Condition in C, e.g. sensors.bumps_wheelDrops.bumpLeft && netAngle < -45"));
    m_condition->setToolTip(tr("Stops at the first tick where the condition becomes true. Fields are spelled as in "
                               "KobukiSensors_t; also netDistance, netAngle, accelAxes.x, state names, chart variables."));
    row->addWidget(m_condition, 1);
    auto *add = new QPushButton(tr("Add condition"), this);
    row->addWidget(add);
    layout->addLayout(row);
    m_error = new QLabel(this);
    m_error->setStyleSheet(QStringLiteral("color: #b02020"));
    m_error->setWordWrap(true);
    m_error->hide();
    layout->addWidget(m_error);
    auto *monitorRow = new QHBoxLayout;
    m_monitors = new QComboBox(this);
    for (const auto &info : ks::sim::monitorRegistry())
        if (info.group == "requirement")
            m_monitors->addItem(QStringLiteral("%1  %2").arg(QString::fromStdString(info.id),
                                                             QString::fromStdString(info.title)),
                                QString::fromStdString(info.id));
    monitorRow->addWidget(new QLabel(tr("Break when requirement fails:"), this));
    monitorRow->addWidget(m_monitors, 1);
    auto *addMonitor = new QPushButton(tr("Add"), this);
    monitorRow->addWidget(addMonitor);
    layout->addLayout(monitorRow);
    m_list = new QTreeWidget(this);
    m_list->setColumnCount(3);
    m_list->setHeaderLabels({tr("Breakpoint"), tr("Hits"), tr("Problem")});
    m_list->setRootIsDecorated(false);
    m_list->header()->setSectionResizeMode(0, QHeaderView::Stretch);
    layout->addWidget(m_list, 1);
    auto *buttons = new QHBoxLayout;
    auto *remove = new QPushButton(tr("Remove"), this);
    auto *removeAll = new QPushButton(tr("Remove all"), this);
    buttons->addStretch(1);
    buttons->addWidget(remove);
    buttons->addWidget(removeAll);
    layout->addLayout(buttons);

    connect(add, &QPushButton::clicked, this, &BreakpointPanel::addTypedCondition);
    connect(m_condition, &QLineEdit::returnPressed, this, &BreakpointPanel::addTypedCondition);
    connect(addMonitor, &QPushButton::clicked, this, [this] {
        QString error;
        if (!m_debug->addMonitor(m_monitors->currentData().toString(), &error)) {
            m_error->setText(error);
            m_error->show();
        }
    });
    connect(remove, &QPushButton::clicked, this, [this] {
        for (QTreeWidgetItem *item : m_list->selectedItems())
            m_debug->remove(item->data(0, Qt::UserRole).toInt());
    });
    connect(removeAll, &QPushButton::clicked, this, [this] {
        const auto all = m_debug->breakpoints();
        for (const auto &bp : all)
            m_debug->remove(bp.id);
    });
    connect(m_list, &QTreeWidget::itemChanged, this, [this](QTreeWidgetItem *item, int column) {
        if (m_refreshing || column != 0)
            return;
        m_debug->setEnabled(item->data(0, Qt::UserRole).toInt(), item->checkState(0) == Qt::Checked);
    });
    connect(m_debug, &DebugController::breakpointsChanged, this, &BreakpointPanel::refresh);
    refresh();
}

QString BreakpointPanel::conditionError() const
{
    return m_error->isVisible() ? m_error->text() : QString();
}

bool BreakpointPanel::addTypedCondition()
{
    const QString text = m_condition->text().trimmed();
    if (text.isEmpty())
        return false;
    QString error;
    if (!m_debug->addCondition(text, &error)) {
        m_error->setText(tr("%1 does not compile: %2").arg(text, error));
        m_error->show();
        // Put the cursor where the error is (columns are 1-based).
        const int column = error.section(QLatin1Char(':'), 0, 0).section(QLatin1Char(' '), 1).toInt();
        if (column > 0)
            m_condition->setCursorPosition(column - 1);
        m_condition->setFocus();
        return false;
    }
    m_error->hide();
    m_condition->clear();
    return true;
}

void BreakpointPanel::refresh()
{
    // Rows are updated in place, never cleared: this runs inside the list's own click handler (the
    // checkbox toggles -> itemChanged -> setEnabled -> breakpointsChanged), and deleting the item
    // Qt's view is still handling crashes the IDE.
    m_refreshing = true;
    const auto &all = m_debug->breakpoints();
    while (m_list->topLevelItemCount() > all.size())
        delete m_list->topLevelItem(m_list->topLevelItemCount() - 1);
    for (int i = 0; i < all.size(); ++i) {
        const DebugBreakpoint &bp = all[i];
        QTreeWidgetItem *item = m_list->topLevelItem(i);
        if (!item) {
            item = new QTreeWidgetItem(m_list);
            item->setFlags(item->flags() | Qt::ItemIsUserCheckable);
        }
        item->setText(0, bp.description);
        item->setToolTip(0, bp.description);
        item->setText(1, QString::number(bp.hits));
        item->setText(2, bp.problem);
        item->setToolTip(2, bp.problem);
        item->setData(0, Qt::UserRole, bp.id);
        const Qt::CheckState check = bp.enabled ? Qt::Checked : Qt::Unchecked;
        if (item->checkState(0) != check || item->data(0, Qt::CheckStateRole).isNull())
            item->setCheckState(0, check);
        item->setForeground(2, bp.problem.isEmpty() ? m_list->palette().text() : QBrush(QColor(176, 32, 32)));
    }
    m_list->resizeColumnToContents(1);
    m_refreshing = false;
}

} // namespace ks::app
