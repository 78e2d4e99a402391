// diagnostics_panel.h - the list of compiler and world-file diagnostics; activating one jumps to its line.
#pragma once

#include <QTreeWidget>

#include "ks/sim/diagnostic.h"

namespace ks::app {

/** One row per diagnostic (severity, file:line:column, message and hint). */
class DiagnosticsPanel : public QTreeWidget {
    Q_OBJECT
public:
    explicit DiagnosticsPanel(QWidget *parent = nullptr);

    void setDiagnostics(const ks::sim::Diagnostics &diagnostics);
    const ks::sim::Diagnostics &diagnostics() const { return m_diagnostics; }
    /** Emits activated() for row `index` as if the user double-clicked it. */
    void activateRow(int index);

signals:
    /** The user chose a diagnostic: open `file` at a 1-based line and column. */
    void activated(const QString &file, int line, int column);

private:
    ks::sim::Diagnostics m_diagnostics;
};

} // namespace ks::app
