// plot_panel.cpp - the signal table, the QCustomPlot axis groups (one per unit) and the CSV export.
#include "gui/plot_panel.h"

#include <QFileDialog>
#include <QHBoxLayout>
#include <QListWidget>
#include <QMessageBox>
#include <QPushButton>
#include <QVBoxLayout>

#include <qcustomplot.h>

#include <algorithm>
#include <cmath>

namespace ks::app {

const std::vector<PlotSignal> &plotSignals()
{
    using R = ks::sim::TraceRow;
    static const std::vector<PlotSignal> signalsTable = {
        {"netDistance", "mm", [](const R &r) { return double(r.netDistance); }},
        {"netAngle", "deg", [](const R &r) { return double(r.netAngle); }},
        {"*pLeftWheelSpeed", "mm/s", [](const R &r) { return double(r.leftCmd_mm_s); }},
        {"*pRightWheelSpeed", "mm/s", [](const R &r) { return double(r.rightCmd_mm_s); }},
        {"accelAxes.x", "g", [](const R &r) { return r.accel.x; }},
        {"accelAxes.y", "g", [](const R &r) { return r.accel.y; }},
        {"accelAxes.z", "g", [](const R &r) { return r.accel.z; }},
        {"bumpLeft", "", [](const R &r) { return double(r.sensors.bumps_wheelDrops.bumpLeft); }},
        {"bumpCenter", "", [](const R &r) { return double(r.sensors.bumps_wheelDrops.bumpCenter); }},
        {"bumpRight", "", [](const R &r) { return double(r.sensors.bumps_wheelDrops.bumpRight); }},
        {"cliffLeftSignal", "ADC", [](const R &r) { return double(r.sensors.cliffLeftSignal); }},
        {"cliffCenterSignal", "ADC", [](const R &r) { return double(r.sensors.cliffCenterSignal); }},
        {"cliffRightSignal", "ADC", [](const R &r) { return double(r.sensors.cliffRightSignal); }},
        {"B0", "", [](const R &r) { return double(r.sensors.buttons.B0); }},
        {"state", "id", [](const R &r) { return double(r.state); }},
        {"x", "m", [](const R &r) { return r.pose.x_m; }},
        {"y", "m", [](const R &r) { return r.pose.y_m; }},
        {"yaw", "deg", [](const R &r) { return r.pose.yaw_rad * 180.0 / M_PI; }},
        {"z", "m", [](const R &r) { return r.z_m; }},
        {"pitch", "deg", [](const R &r) { return r.pitch_rad * 180.0 / M_PI; }},
        {"roll", "deg", [](const R &r) { return r.roll_rad * 180.0 / M_PI; }},
        {"speed", "m/s", [](const R &r) { return r.forwardSpeed_m_s; }},
    };
    return signalsTable;
}

namespace {
const QColor kColours[] = {QColor(31, 119, 180), QColor(214, 39, 40), QColor(44, 160, 44),
                           QColor(255, 127, 14), QColor(148, 103, 189), QColor(140, 86, 75),
                           QColor(227, 119, 194), QColor(23, 190, 207)};

bool isOnOff(const QString &unit) { return unit.isEmpty(); }
} // namespace

PlotPanel::PlotPanel(QWidget *parent) : QWidget(parent)
{
    auto *layout = new QHBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    auto *side = new QVBoxLayout;
    m_list = new QListWidget(this);
    m_list->setMaximumWidth(170);
    for (const auto &sig : plotSignals()) {
        auto *item = new QListWidgetItem(QLatin1String(sig.name), m_list);
        item->setFlags(item->flags() | Qt::ItemIsUserCheckable);
        item->setCheckState(Qt::Unchecked);
        item->setToolTip(*sig.unit ? tr("%1, in %2 (signals of one unit share an axis)")
                                         .arg(QLatin1String(sig.name), QLatin1String(sig.unit))
                                   : tr("%1, on/off (0/1)").arg(QLatin1String(sig.name)));
    }
    side->addWidget(m_list, 1);
    auto *exportButton = new QPushButton(tr("Export CSV..."), this);
    exportButton->setToolTip(tr("Write the whole trace of this run as CSV"));
    side->addWidget(exportButton);
    layout->addLayout(side);

    m_plot = new QCustomPlot(this);
    m_plot->setMinimumSize(200, 120);
    m_plot->setToolTip(tr("Wheel: zoom time · drag: scroll back · double-click: follow the latest"));
    m_plot->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
    m_plot->setNoAntialiasingOnDrag(true);
    m_plot->setAutoAddPlottableToLegend(false);   // each group has its own legend (rebuild)
    m_plot->plotLayout()->clear();                // drops the default axis rect and its legend
    m_plot->legend = nullptr;
    layout->addWidget(m_plot, 1);
    connect(m_plot, &QCustomPlot::beforeReplot, this, &PlotPanel::updateRanges);
    connect(m_plot, &QCustomPlot::mouseWheel, this, [this] { m_wheel = true; });
    connect(m_plot, &QCustomPlot::mouseDoubleClick, this, [this] {
        m_follow = true;
        scheduleReplot();
    });

    connect(m_list, &QListWidget::itemChanged, this, [this] {
        rebuild();
        scheduleReplot();
    });
    connect(exportButton, &QPushButton::clicked, this, [this] {
        const QString path = QFileDialog::getSaveFileName(this, tr("Export trace"), QStringLiteral("trace.csv"),
                                                          tr("CSV files (*.csv)"));
        if (path.isEmpty())
            return;
        QString error;
        if (!exportCsv(path, &error))
            QMessageBox::warning(this, tr("Export trace"), error);
    });
    setSignalVisible(QStringLiteral("netDistance"), true);
    setSignalVisible(QStringLiteral("netAngle"), true);
    rebuild();
}

void PlotPanel::rebuild()
{
    m_plot->clearGraphs();
    m_plot->clearItems();
    m_plot->plotLayout()->clear();
    m_plot->plotLayout()->simplify();
    delete m_margins;
    m_margins = new QCPMarginGroup(m_plot);
    m_groups.clear();
    m_fed = 0;
    // One group per unit, in the order the units first appear in the signal list.
    for (int i = 0; i < m_list->count(); ++i) {
        if (m_list->item(i)->checkState() != Qt::Checked)
            continue;
        const QString unit = QLatin1String(plotSignals()[size_t(i)].unit);
        auto found = std::find_if(m_groups.begin(), m_groups.end(), [&](const Group &g) { return g.unit == unit; });
        if (found == m_groups.end()) {
            m_groups.push_back(Group{unit, nullptr, nullptr, {}});
            found = m_groups.end() - 1;
        }
        found->graphs.emplace_back(i, nullptr);
    }
    if (m_groups.empty()) {
        m_plot->plotLayout()->addElement(0, 0, new QCPTextElement(m_plot, tr("Tick signals on the left; they plot while the robot runs.")));
        return;
    }
    size_t colour = 0;
    for (size_t row = 0; row < m_groups.size(); ++row) {
        Group &g = m_groups[row];
        g.rect = new QCPAxisRect(m_plot);
        m_plot->plotLayout()->addElement(int(row), 0, g.rect);
        g.rect->setMarginGroup(QCP::msLeft | QCP::msRight, m_margins);
        g.rect->setRangeDrag(Qt::Horizontal);
        g.rect->setRangeZoom(Qt::Horizontal);
        g.rect->setRangeZoomFactor(0.87, 1.0);
        QCPAxis *time = g.rect->axis(QCPAxis::atBottom);
        QCPAxis *value = g.rect->axis(QCPAxis::atLeft);
        const bool last = row + 1 == m_groups.size();
        time->setTickLabels(last);   // one time scale, under the lowest group
        // Tight vertical margins: several groups share a low dock.
        g.rect->setAutoMargins(last ? QCP::msLeft | QCP::msRight | QCP::msBottom : QCP::msLeft | QCP::msRight);
        g.rect->setMargins(QMargins(0, 6, 0, last ? 0 : 4));
        QFont small = font();
        small.setPointSizeF(font().pointSizeF() * 0.85);
        for (QCPAxis *a : {time, value}) {
            a->setTickLabelFont(small);
            a->setLabelFont(small);
            a->setLabelPadding(2);
        }
        if (last)
            time->setLabel(tr("time [s]"));
        value->setLabel(isOnOff(g.unit) ? tr("on/off") : g.unit);
        value->ticker()->setTickCount(m_groups.size() > 2 ? 2 : 4);   // readable in a low dock
        if (isOnOff(g.unit)) {
            auto ticker = QSharedPointer<QCPAxisTickerFixed>::create();
            ticker->setTickStep(1.0);
            ticker->setScaleStrategy(QCPAxisTickerFixed::ssNone);
            value->setTicker(ticker);
        } else if (g.unit == QLatin1String("id")) {
            auto ticker = QSharedPointer<QCPAxisTickerFixed>::create();   // state ids are whole numbers
            ticker->setTickStep(1.0);
            ticker->setScaleStrategy(QCPAxisTickerFixed::ssMultiples);
            value->setTicker(ticker);
        }
        connect(time, qOverload<const QCPRange &>(&QCPAxis::rangeChanged), this,
                [this, rect = g.rect] { onTimeRangeChanged(rect); });
        auto *legend = new QCPLegend;
        m_plot->plotLayout()->addElement(int(row), 1, legend);
        legend->setLayer(QStringLiteral("legend"));
        legend->setBorderPen(Qt::NoPen);
        legend->setFont(small);
        legend->setRowSpacing(0);
        legend->setIconSize(16, 8);
        legend->setIconTextPadding(4);
        legend->setMargins(QMargins(4, 2, 2, 2));
        legend->setVisible(true);
        for (auto &[index, graph] : g.graphs) {
            const PlotSignal &sig = plotSignals()[size_t(index)];
            graph = m_plot->addGraph(time, value);
            graph->setName(QLatin1String(sig.name));
            graph->setPen(QPen(kColours[colour++ % std::size(kColours)], 1.5));
            if (isOnOff(g.unit))
                graph->setLineStyle(QCPGraph::lsStepLeft);
            graph->addToLegend(legend);
        }
        g.cursor = new QCPItemStraightLine(m_plot);
        g.cursor->setClipAxisRect(g.rect);
        g.cursor->point1->setAxes(time, value);
        g.cursor->point2->setAxes(time, value);
        g.cursor->setPen(QPen(QColor(230, 120, 0), 1.5, Qt::DashLine));
        g.cursor->setVisible(false);
    }
    m_plot->plotLayout()->setRowSpacing(0);
    // The legends take only the width they need; the curves get the rest.
    m_plot->plotLayout()->setColumnStretchFactor(0, 1.0);
    m_plot->plotLayout()->setColumnStretchFactor(1, 0.001);
    feed();
}

void PlotPanel::feed()
{
    if (m_groups.empty())
        return;
    const size_t size = m_rows ? m_rows->size() : 0;
    // A clear, a rewind or another run: plot everything again.
    const bool restart = size < m_fed ||
                         (m_fed > 0 && ((*m_rows)[0].t_s != m_fedFirst_s || (*m_rows)[m_fed - 1].t_s != m_fedLast_s));
    if (restart || size == 0) {
        for (Group &g : m_groups)
            for (auto &[index, graph] : g.graphs)
                graph->data()->clear();
        m_fed = 0;
    }
    if (m_fed >= size)
        return;
    QVector<QCPGraphData> points(int(size - m_fed));
    for (Group &g : m_groups) {
        for (auto &[index, graph] : g.graphs) {
            const PlotSignal &sig = plotSignals()[size_t(index)];
            for (size_t i = m_fed; i < size; ++i) {
                const ks::sim::TraceRow &r = (*m_rows)[i];
                points[int(i - m_fed)] = QCPGraphData(r.t_s, sig.value(r));
            }
            graph->data()->add(points, true);
        }
    }
    m_fed = size;
    m_fedFirst_s = m_rows->front().t_s;
    m_fedLast_s = m_rows->back().t_s;
}

void PlotPanel::updateRanges()
{
    if (m_groups.empty())
        return;
    const double latest = m_rows && !m_rows->empty() ? m_rows->back().t_s : 0.0;
    double lower = m_viewStart_s;
    if (m_follow)
        lower = std::max(m_window_s, latest) - m_window_s;
    const QCPRange time(lower, lower + m_window_s);
    m_updating = true;
    for (Group &g : m_groups) {
        g.rect->axis(QCPAxis::atBottom)->setRange(time);
        QCPAxis *value = g.rect->axis(QCPAxis::atLeft);
        if (isOnOff(g.unit)) {
            value->setRange(-0.2, 1.2);
        } else {
            bool any = false;
            QCPRange span;
            for (auto &[index, graph] : g.graphs) {
                bool found = false;
                const QCPRange r = graph->getValueRange(found, QCP::sdBoth, time);
                if (found)
                    span = any ? QCPRange(std::min(span.lower, r.lower), std::max(span.upper, r.upper)) : r;
                any = any || found;
            }
            if (!any)
                span = QCPRange(0, 1);
            if (span.size() < 1e-9)
                span = QCPRange(span.lower - 1, span.upper + 1);
            const double pad = 0.08 * span.size();
            value->setRange(span.lower - pad, span.upper + pad);
        }
        g.cursor->setVisible(m_cursor_s >= 0);
        g.cursor->point1->setCoords(m_cursor_s, 0);
        g.cursor->point2->setCoords(m_cursor_s, 1);
    }
    m_updating = false;
}

void PlotPanel::onTimeRangeChanged(QCPAxisRect *source)
{
    if (m_updating)
        return;
    // The mouse zoomed or dragged one group's time axis: all groups take it.
    QCPRange r = source->axis(QCPAxis::atBottom)->range();
    const bool wheel = std::exchange(m_wheel, false);
    m_window_s = std::clamp(r.size(), 0.5, 3600.0);
    const double latest = m_rows && !m_rows->empty() ? m_rows->back().t_s : 0.0;
    // A zoom keeps following the newest row; a drag back stops until a double-click.
    m_follow = wheel ? m_follow : r.upper >= std::max(m_window_s, latest) - 1e-6;
    m_viewStart_s = r.lower;
    updateRanges();
    scheduleReplot();
}

void PlotPanel::scheduleReplot()
{
    if (isVisible())
        m_plot->replot(QCustomPlot::rpQueuedReplot);
}

void PlotPanel::showEvent(QShowEvent *event)
{
    QWidget::showEvent(event);
    feed();
    scheduleReplot();
}

void PlotPanel::setRows(const std::vector<ks::sim::TraceRow> *rows)
{
    m_rows = rows;
    m_fed = 0;
    feed();
    scheduleReplot();
}

void PlotPanel::rowsChanged()
{
    if (!isVisible())
        return;   // showEvent feeds what came meanwhile
    feed();
    scheduleReplot();
}

bool PlotPanel::setSignalVisible(const QString &name, bool on)
{
    const auto found = m_list->findItems(name, Qt::MatchExactly);
    if (found.isEmpty())
        return false;
    found.first()->setCheckState(on ? Qt::Checked : Qt::Unchecked);
    return true;
}

QStringList PlotPanel::visibleSignals() const
{
    QStringList out;
    for (int i = 0; i < m_list->count(); ++i)
        if (m_list->item(i)->checkState() == Qt::Checked)
            out << m_list->item(i)->text();
    return out;
}

void PlotPanel::setWindow_s(double seconds)
{
    m_window_s = std::clamp(seconds, 0.5, 3600.0);
    scheduleReplot();
}

void PlotPanel::setCursorTime(double t_s)
{
    m_cursor_s = t_s;
    if (t_s < 0) {
        m_follow = true;
    } else {
        const double lower = m_follow && m_rows && !m_rows->empty()
                                 ? std::max(m_window_s, m_rows->back().t_s) - m_window_s
                                 : m_viewStart_s;
        // The view follows the cursor: when it leaves the window, the window is centred on it.
        if (t_s < lower || t_s > lower + m_window_s) {
            m_follow = false;
            m_viewStart_s = std::max(0.0, t_s - m_window_s / 2);
        } else if (m_follow) {
            m_follow = false;
            m_viewStart_s = lower;
        }
    }
    scheduleReplot();
}

bool PlotPanel::exportCsv(const QString &path, QString *error) const
{
    if (!m_rows || m_rows->empty()) {
        *error = tr("%1: nothing to export yet - run the controller first").arg(path);
        return false;
    }
    std::string err;
    if (!ks::sim::writeTraceCsv(path.toStdString(), *m_rows, &err)) {
        *error = QString::fromStdString(err);
        return false;
    }
    return true;
}

} // namespace ks::app
