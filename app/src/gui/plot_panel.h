// plot_panel.h - chosen trace signals over time (QCustomPlot): one axis group per unit, legends beside
// the curves, wheel zoom and drag pan of the time axis, the timeline cursor, CSV export.
#pragma once

#include <vector>

#include <QWidget>

#include "ks/sim/trace.h"

class QListWidget;
class QCustomPlot;
class QCPGraph;
class QCPAxisRect;
class QCPItemStraightLine;
class QCPMarginGroup;

namespace ks::app {

/** One plottable signal of a trace row. */
struct PlotSignal {
    const char *name;     ///< as the student writes it, e.g. "netAngle"
    const char *unit;     ///< signals of one unit share a y axis; "" = on/off (0/1)
    double (*value)(const ks::sim::TraceRow &row);
};

/** Every signal the plot offers, in menu order. */
const std::vector<PlotSignal> &plotSignals();

/** Signal list (check to plot) beside the plot; rows come from a vector owned elsewhere. */
class PlotPanel : public QWidget {
    Q_OBJECT
public:
    explicit PlotPanel(QWidget *parent = nullptr);

    /** The rows to plot (not owned; the run controller's vector). */
    void setRows(const std::vector<ks::sim::TraceRow> *rows);
    /** Call after rows were appended, truncated or cleared (replots at most once per event loop pass). */
    void rowsChanged();
    /** Shows or hides a signal by name; false if unknown. */
    bool setSignalVisible(const QString &name, bool on);
    QStringList visibleSignals() const;
    /** Visible time span, s (the wheel zooms it). */
    double window_s() const { return m_window_s; }
    void setWindow_s(double seconds);
    /** The timeline cursor's time (a vertical line in every group; the view follows it); < 0 = none. */
    void setCursorTime(double t_s);
    double cursorTime() const { return m_cursor_s; }
    /** True while the newest row is at the right edge (false after a drag back; double-click: true). */
    bool followsLatest() const { return m_follow; }
    /** Writes all rows as CSV (ks::sim::writeTraceCsv); false with a message naming the file. */
    bool exportCsv(const QString &path, QString *error) const;

protected:
    void showEvent(QShowEvent *event) override;

private:
    struct Group {
        QString unit;
        QCPAxisRect *rect = nullptr;
        QCPItemStraightLine *cursor = nullptr;
        std::vector<std::pair<int, QCPGraph *>> graphs;   ///< (index into plotSignals(), graph)
    };
    void rebuild();          ///< one axis rect and legend per unit of the checked signals
    void feed();             ///< appends the rows not plotted yet (or replots all after a clear/rewind)
    void updateRanges();     ///< time window (follow / panned / cursor) and each group's value range
    void onTimeRangeChanged(QCPAxisRect *source);
    void scheduleReplot();

    QListWidget *m_list = nullptr;
    QCustomPlot *m_plot = nullptr;
    QCPMarginGroup *m_margins = nullptr;
    std::vector<Group> m_groups;
    const std::vector<ks::sim::TraceRow> *m_rows = nullptr;
    size_t m_fed = 0;                 ///< rows already in the graphs
    double m_fedFirst_s = 0, m_fedLast_s = 0;
    double m_window_s = 20.0;
    double m_viewStart_s = 0.0;       ///< left edge while not following
    double m_cursor_s = -1.0;
    bool m_follow = true;
    bool m_updating = false;          ///< ranges set by the panel, not by the mouse
    bool m_wheel = false;             ///< the range change comes from the wheel
};

} // namespace ks::app
