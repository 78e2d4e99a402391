// plot_panel.h - chosen trace signals over time on one axis (QPainter), wheel zoom, drag pan, CSV export.
#pragma once

#include <vector>

#include <QWidget>

#include "ks/sim/trace.h"

class QListWidget;

namespace ks::app {

/** One plottable signal of a trace row. */
struct PlotSignal {
    const char *name;     ///< as the student writes it, e.g. "netAngle"
    const char *unit;
    double (*value)(const ks::sim::TraceRow &row);
};

/** Every signal the plot offers, in menu order. */
const std::vector<PlotSignal> &plotSignals();

class PlotCanvas;

/** Signal list (check to plot) beside the canvas; rows come from a vector owned elsewhere. */
class PlotPanel : public QWidget {
    Q_OBJECT
public:
    explicit PlotPanel(QWidget *parent = nullptr);

    /** The rows to plot (not owned; the run controller's vector). */
    void setRows(const std::vector<ks::sim::TraceRow> *rows);
    /** Call after rows were appended or cleared (repaints at most once per frame). */
    void rowsChanged();
    /** Shows or hides a signal by name; false if unknown. */
    bool setSignalVisible(const QString &name, bool on);
    QStringList visibleSignals() const;
    /** Visible time span, s (wheel zooms it). */
    double window_s() const;
    void setWindow_s(double seconds);
    /** Writes all rows as CSV (ks::sim::writeTraceCsv); false with a message naming the file. */
    bool exportCsv(const QString &path, QString *error) const;

private:
    QListWidget *m_list = nullptr;
    PlotCanvas *m_canvas = nullptr;
    const std::vector<ks::sim::TraceRow> *m_rows = nullptr;
};

} // namespace ks::app
