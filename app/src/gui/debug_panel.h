// debug_panel.h - debugger docks: the state list, the variables table and the "Why not?" panel.
#pragma once

#include <QSet>
#include <QStringList>
#include <QTreeWidget>

#include "gui/debug_controller.h"

class QLabel;

namespace ks::app {

/** The controller's states; the active one is marked with its time in state, breakpoints with a dot. */
class StateListPanel : public QTreeWidget {
    Q_OBJECT
public:
    explicit StateListPanel(QWidget *parent = nullptr);
    /** The states by value (names[v]). */
    void setStates(const QStringList &names);
    /** Marks the active state (-1 = none) and shows how long it has been active. */
    void setActive(int32_t state, double timeInState_s);
    /** States that carry an enter-state breakpoint (by name). */
    void setBreakpointStates(const QSet<QString> &names);
    int32_t activeState() const { return m_active; }
    /** Name of the selected state, empty if none. */
    QString selectedState() const;

signals:
    /** "Break on entering" from the context menu or a double click. */
    void toggleBreakpointRequested(const QString &stateName);

private:
    void refreshMarks();
    int32_t m_active = -1;
    QSet<QString> m_breakStates;
};

/**
 * Name/value tree of the controller's state, variables and every row field on the shown tick.
 * Dotted names (sensors.buttons.B0) and gdb's struct values ({x = 1, y = {z = 2}}) become
 * expandable struct nodes; expansion and scroll position survive updates. Columns are sized to
 * their content; a cut cell shows its full text in the tooltip.
 */
class VariablesPanel : public QTreeWidget {
    Q_OBJECT
public:
    explicit VariablesPanel(QWidget *parent = nullptr);
    void setValues(const QList<VariableValue> &values);
    /** The value shown for `name` (a struct field by its dotted path, e.g. "sensors.buttons.B0"), empty if none. */
    QString value(const QString &name) const;

protected:
    void resizeEvent(QResizeEvent *event) override;

private:
    /** Shows one value at `path` under `parent` (creating it), and a gdb aggregate's fields below it. */
    void place(QTreeWidgetItem *parent, const QString &path, const QString &label, const QString &value,
               QSet<QString> &seen);
    QTreeWidgetItem *node(QTreeWidgetItem *parent, const QString &path, const QString &label, QSet<QString> &seen);

    QHash<QString, QTreeWidgetItem *> m_items;
    QSet<QString> m_valued;   ///< paths with a value of their own (the others are struct nodes)
};

/** The fields of a gdb aggregate value ("{a = 1, b = {c = 2}}" or "{1, 2}" as [0], [1]); empty if none. */
QList<VariableValue> splitAggregate(const QString &value);

/** "Why didn't this transition fire?": each outgoing transition of the active state with its guard's value. */
class WhyNotPanel : public QWidget {
    Q_OBJECT
public:
    explicit WhyNotPanel(QWidget *parent = nullptr);
    void setView(const WhyNotView &view);
    const WhyNotView &view() const { return m_view; }
    QTreeWidget *table() const { return m_table; }

signals:
    /** A transition row was activated (to select it on the chart). */
    void transitionActivated(const QString &transitionId);

protected:
    void resizeEvent(QResizeEvent *event) override;

private:
    void fitColumns();
    QLabel *m_header = nullptr;
    QTreeWidget *m_table = nullptr;
    WhyNotView m_view;
};

} // namespace ks::app
