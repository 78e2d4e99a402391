// debug_panel.cpp - state list, variables table and "Why not?" panel of the debugger.
#include "gui/debug_panel.h"

#include "gui/fitted_columns.h"

#include <QHeaderView>
#include <QRegularExpression>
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

QList<VariableValue> splitAggregate(const QString &value)
{
    QList<VariableValue> out;
    const QString v = value.trimmed();
    if (v.size() < 2 || !v.startsWith(QLatin1Char('{')) || !v.endsWith(QLatin1Char('}')))
        return out;
    // Split the inside at top-level commas (not inside braces or quotes).
    QStringList parts;
    int depth = 0, start = 1;
    QChar quote;
    for (int i = 1; i < v.size() - 1; ++i) {
        const QChar c = v[i];
        if (!quote.isNull()) {
            if (c == QLatin1Char('\\'))
                ++i;
            else if (c == quote)
                quote = QChar();
        } else if (c == QLatin1Char('"') || c == QLatin1Char('\'')) {
            quote = c;
        } else if (c == QLatin1Char('{')) {
            ++depth;
        } else if (c == QLatin1Char('}')) {
            --depth;
        } else if (c == QLatin1Char(',') && depth == 0) {
            parts << v.mid(start, i - start).trimmed();
            start = i + 1;
        }
    }
    parts << v.mid(start, v.size() - 1 - start).trimmed();
    static const QRegularExpression named(QStringLiteral("^([A-Za-z_][A-Za-z0-9_]*) = (.*)$"),
                                          QRegularExpression::DotMatchesEverythingOption);
    int index = 0;
    for (const QString &part : parts) {
        if (part.isEmpty())
            continue;
        const auto m = named.match(part);
        if (m.hasMatch())
            out.push_back({m.captured(1), m.captured(2)});
        else
            out.push_back({QStringLiteral("[%1]").arg(index), part});
        ++index;
    }
    return out;
}

VariablesPanel::VariablesPanel(QWidget *parent) : QTreeWidget(parent)
{
    setColumnCount(2);
    setHeaderLabels({tr("Name"), tr("Value")});
    setRootIsDecorated(true);
    setUniformRowHeights(true);
    setToolTip(tr("The controller's state and variables on the shown tick, then every field a condition can use"));
}

void VariablesPanel::resizeEvent(QResizeEvent *event)
{
    QTreeWidget::resizeEvent(event);
    fitNameValueColumns(this, columnContentWidth(this, 0, false), columnContentWidth(this, 1, true));
}

QTreeWidgetItem *VariablesPanel::node(QTreeWidgetItem *parent, const QString &path, const QString &label,
                                      QSet<QString> &seen)
{
    seen.insert(path);
    QTreeWidgetItem *item = m_items.value(path);
    if (!item) {
        item = parent ? new QTreeWidgetItem(parent) : new QTreeWidgetItem(this);
        item->setText(0, label);
        item->setToolTip(0, path);
        m_items.insert(path, item);
    }
    return item;
}

void VariablesPanel::place(QTreeWidgetItem *parent, const QString &path, const QString &label, const QString &value,
                           QSet<QString> &seen)
{
    const bool existed = m_items.contains(path);
    QTreeWidgetItem *item = node(parent, path, label, seen);
    m_valued.insert(path);
    const bool changed = existed && item->text(1) != value;
    if (item->text(1) != value) {
        item->setText(1, value);
        item->setToolTip(1, value);
    }
    if (item->font(1).bold() != changed) {
        QFont f = item->font(1);
        f.setBold(changed);
        item->setFont(1, f);
    }
    for (const VariableValue &field : splitAggregate(value))
        place(item, path + QLatin1Char('.') + field.name, field.name, field.value, seen);
}

void VariablesPanel::setValues(const QList<VariableValue> &values)
{
    // Update in place so the scroll position and what is expanded survive.
    QSet<QString> seen;
    m_valued.clear();
    for (const VariableValue &v : values) {
        // A dotted name hangs under its struct's node (sensors -> buttons -> B0).
        const QStringList parts = v.name.contains(QLatin1Char(' ')) ? QStringList{v.name}
                                                                    : v.name.split(QLatin1Char('.'));
        QTreeWidgetItem *parent = nullptr;
        QString path;
        for (int i = 0; i + 1 < parts.size(); ++i) {
            path += (i ? QStringLiteral(".") : QString()) + parts[i];
            const bool fresh = !m_items.contains(path);
            parent = node(parent, path, parts[i], seen);
            if (fresh)
                parent->setExpanded(true);   // the row fields stay in view as before; collapse at will
        }
        place(parent, v.name, parts.last(), v.value, seen);
    }
    // Drop what this tick no longer has (children before their parents).
    QStringList gone;
    for (auto it = m_items.cbegin(); it != m_items.cend(); ++it)
        if (!seen.contains(it.key()))
            gone << it.key();
    std::sort(gone.begin(), gone.end(), [](const QString &a, const QString &b) { return a.size() > b.size(); });
    for (const QString &path : gone)
        delete m_items.take(path);
    // A struct node without a value of its own says how many fields it has.
    for (auto it = m_items.cbegin(); it != m_items.cend(); ++it)
        if (it.value()->childCount() > 0 && !m_valued.contains(it.key()))
            it.value()->setText(1, it.value()->childCount() == 1 ? tr("{1 field}")
                                                                 : tr("{%1 fields}").arg(it.value()->childCount()));
    fitNameValueColumns(this, columnContentWidth(this, 0, false), columnContentWidth(this, 1, true));
}

QString VariablesPanel::value(const QString &name) const
{
    const QTreeWidgetItem *item = m_items.value(name);
    return item ? item->text(1) : QString();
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
    // The verdict comes right after the transition: a long guard can never push it off-screen.
    m_table->setHeaderLabels({tr("Transition"), tr("Verdict"), tr("Priority"), tr("Guard"), tr("Values")});
    m_table->setRootIsDecorated(false);
    m_table->setTextElideMode(Qt::ElideMiddle);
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
        auto *item = new QTreeWidgetItem(m_table, {line.transition, line.verdict, QString::number(line.priority),
                                                   line.guard, line.values});
        item->setData(0, Qt::UserRole, line.transitionId);
        item->setForeground(1, line.fires ? kFires : kFalse);
        for (int c = 0; c < 5; ++c)
            item->setToolTip(c, item->text(c));   // a cut guard or value is whole in its tooltip
    }
    fitColumns();
}

void WhyNotPanel::fitColumns()
{
    // Transition, verdict and priority get their content (the transition at most a third); the guard
    // what is left (elided in the middle), the values the rest.
    const int avail = m_table->viewport()->width();
    for (int c = 0; c < 4; ++c)
        m_table->resizeColumnToContents(c);
    m_table->setColumnWidth(0, std::min(m_table->columnWidth(0), avail / 3));
    const int used = m_table->columnWidth(0) + m_table->columnWidth(1) + m_table->columnWidth(2);
    m_table->setColumnWidth(3, std::max(60, std::min(m_table->columnWidth(3), avail - used - 40)));
}

void WhyNotPanel::resizeEvent(QResizeEvent *event)
{
    QWidget::resizeEvent(event);
    fitColumns();
}

} // namespace ks::app
