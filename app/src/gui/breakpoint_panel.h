// breakpoint_panel.h - the Breakpoints dock: list with enable, hit count and remove; add a condition or a monitor.
#pragma once

#include <QWidget>

class QComboBox;
class QLabel;
class QLineEdit;
class QTreeWidget;

namespace ks::app {

class DebugController;

/**
 * Lists the debugger's breakpoints (checkbox = enabled, description, hits, problem) and adds
 * condition breakpoints typed by the user (compile errors shown with their column) and
 * requirement-monitor breakpoints.
 */
class BreakpointPanel : public QWidget {
    Q_OBJECT
public:
    explicit BreakpointPanel(DebugController *debug, QWidget *parent = nullptr);

    QLineEdit *conditionEdit() const { return m_condition; }
    /** The last compile error of a typed condition ("column 9: unknown field ..."), empty after a success. */
    QString conditionError() const;
    QTreeWidget *list() const { return m_list; }
    /** Adds the typed condition; false (error shown) when it does not compile. */
    bool addTypedCondition();

private:
    void refresh();

    DebugController *m_debug;
    QTreeWidget *m_list = nullptr;
    QLineEdit *m_condition = nullptr;
    QLabel *m_error = nullptr;
    QComboBox *m_monitors = nullptr;
    bool m_refreshing = false;
};

} // namespace ks::app
