// debug_panel.cpp - state list, variables table and "Why not?" panel of the debugger.
#include "gui/debug_panel.h"

#include <QHeaderView>
#include <QLabel>
#include <QMenu>
#include <QVBoxLayout>

namespace ks::app {
namespace {
const QColor kActiveBack(215, 245, 220);
const QColor kFires(30, 130, 60);
const QColor kFalse(170, 40, 40);
} // namespace

StateListPanel::StateListPanel(QWidget *parent) : QTreeWidget(parent)
{
    setColumnCount(3);
    setHeaderLabels({tr("State"), tr("Value"), tr("Time in state")});
    setRootIsDecorated(false);
    header()->setSectionResizeMode(0, QHeaderView::Stretch);
    setContextMenuPolicy(Qt::CustomContextMenu);
    setToolTip(tr("The controller's states (its enum). Right-click or double-click: break on entering."));
    connect(this, &QWidget::customContextMenuRequested, this, [this](const QPoint &pos) {
        QTreeWidgetItem *item = itemAt(pos);
        if (!item)
            return;
        const QString name = item->text(0);
        QMenu menu(this);
        menu.addAction(m_breakStates.contains(name) ? tr("Remove breakpoint on entering %1").arg(name)
                                                    : tr("Break on entering %1").arg(name),
                       this, [this, name] { emit toggleBreakpointRequested(name); });
        menu.exec(viewport()->mapToGlobal(pos));
    });
    connect(this, &QTreeWidget::itemDoubleClicked, this,
            [this](QTreeWidgetItem *item) { emit toggleBreakpointRequested(item->text(0)); });
}

void StateListPanel::setStates(const QStringList &names)
{
    clear();
    for (int v = 0; v < names.size(); ++v) {
        if (names[v].isEmpty())
            continue;
        auto *item = new QTreeWidgetItem(this, {names[v], QString::number(v), QString()});
        item->setData(0, Qt::UserRole, v);
    }
    m_active = -2;
    setActive(-1, 0.0);
    refreshMarks();
}

void StateListPanel::setActive(int32_t state, double timeInState_s)
{
    for (int i = 0; i < topLevelItemCount(); ++i) {
        QTreeWidgetItem *item = topLevelItem(i);
        const bool active = item->data(0, Qt::UserRole).toInt() == state;
        item->setText(2, active ? tr("%1 s").arg(timeInState_s, 0, 'f', 2) : QString());
        if (state == m_active)
            continue;
        QFont f = item->font(0);
        f.setBold(active);
        for (int c = 0; c < 3; ++c) {
            item->setFont(c, f);
            item->setBackground(c, active ? QBrush(kActiveBack) : QBrush());
        }
    }
    m_active = state;
}

void StateListPanel::setBreakpointStates(const QSet<QString> &names)
{
    m_breakStates = names;
    refreshMarks();
}

void StateListPanel::refreshMarks()
{
    for (int i = 0; i < topLevelItemCount(); ++i) {
        QTreeWidgetItem *item = topLevelItem(i);
        const bool on = m_breakStates.contains(item->text(0));
        item->setIcon(0, QIcon());
        item->setForeground(1, on ? QBrush(QColor(180, 0, 120)) : QBrush());
        item->setText(1, QString::number(item->data(0, Qt::UserRole).toInt()) + (on ? QStringLiteral("  ●") : QString()));
        item->setToolTip(0, on ? tr("Breaks when %1 is entered").arg(item->text(0)) : QString());
    }
}

QString StateListPanel::selectedState() const
{
    const auto items = selectedItems();
    return items.isEmpty() ? QString() : items.front()->text(0);
}

VariablesPanel::VariablesPanel(QWidget *parent) : QTreeWidget(parent)
{
    setColumnCount(2);
    setHeaderLabels({tr("Name"), tr("Value")});
    setRootIsDecorated(false);
    header()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
    setToolTip(tr("The controller's state and variables on the shown tick, then every field a condition can use"));
}

void VariablesPanel::setValues(const QList<VariableValue> &values)
{
    // Update in place so the scroll position survives.
    while (topLevelItemCount() > values.size())
        delete topLevelItem(topLevelItemCount() - 1);
    for (int i = 0; i < values.size(); ++i) {
        QTreeWidgetItem *item = i < topLevelItemCount() ? topLevelItem(i) : new QTreeWidgetItem(this);
        const bool changed = item->text(0) == values[i].name && item->text(1) != values[i].value;
        item->setText(0, values[i].name);
        item->setText(1, values[i].value);
        QFont f = item->font(1);
        f.setBold(changed);
        item->setFont(1, f);
    }
}

QString VariablesPanel::value(const QString &name) const
{
    for (int i = 0; i < topLevelItemCount(); ++i)
        if (topLevelItem(i)->text(0) == name)
            return topLevelItem(i)->text(1);
    return {};
}

WhyNotPanel::WhyNotPanel(QWidget *parent) : QWidget(parent)
{
    auto *layout = new QVBoxLayout(this);
    layout->setContentsMargins(2, 2, 2, 2);
    m_header = new QLabel(this);
    m_header->setWordWrap(true);
    layout->addWidget(m_header);
    m_table = new QTreeWidget(this);
    m_table->setColumnCount(5);
    m_table->setHeaderLabels({tr("Transition"), tr("Priority"), tr("Guard"), tr("Verdict"), tr("Values")});
    m_table->setRootIsDecorated(false);
    m_table->setWordWrap(true);
    layout->addWidget(m_table, 1);
    connect(m_table, &QTreeWidget::itemActivated, this, [this](QTreeWidgetItem *item) {
        const QString id = item->data(0, Qt::UserRole).toString();
        if (!id.isEmpty())
            emit transitionActivated(id);
    });
    setView({});
}

void WhyNotPanel::setView(const WhyNotView &view)
{
    m_view = view;
    m_header->setText(view.state.isEmpty() ? tr("Stop the run (a breakpoint, Pause or a scrub on the timeline) to see "
                                               "why a transition did or did not fire.")
                                           : tr("<b>Active state: %1</b><br>%2").arg(view.state.toHtmlEscaped(),
                                                                                    view.note.toHtmlEscaped()));
    m_table->clear();
    for (const auto &line : view.lines) {
        auto *item = new QTreeWidgetItem(m_table, {line.transition, QString::number(line.priority), line.guard,
                                                   line.verdict, line.values});
        item->setData(0, Qt::UserRole, line.transitionId);
        item->setForeground(3, line.fires ? kFires : kFalse);
        item->setToolTip(4, line.values);
        item->setToolTip(2, line.guard);
    }
    for (int c = 0; c < 4; ++c)
        m_table->resizeColumnToContents(c);
}

} // namespace ks::app
