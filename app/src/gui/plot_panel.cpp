// plot_panel.cpp - the signal table, the canvas (min/max per pixel column) and the CSV export.
#include "gui/plot_panel.h"

#include <QCoreApplication>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QListWidget>
#include <QMessageBox>
#include <QMouseEvent>
#include <QPainter>
#include <QPushButton>
#include <QVBoxLayout>
#include <QWheelEvent>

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

/** Paints the visible signals; the newest row is at the right edge unless panned back. */
class PlotCanvas : public QWidget {
public:
    explicit PlotCanvas(QWidget *parent) : QWidget(parent)
    {
        setMinimumSize(200, 120);
        setAttribute(Qt::WA_OpaquePaintEvent);
    }
    const std::vector<ks::sim::TraceRow> *rows = nullptr;
    std::vector<int> visible;     ///< indices into plotSignals()
    double window_s = 20.0;
    double backOffset_s = 0.0;    ///< how far the right edge is before the newest row

protected:
    void paintEvent(QPaintEvent *) override;
    void wheelEvent(QWheelEvent *e) override
    {
        window_s = std::clamp(window_s * std::pow(0.87, e->angleDelta().y() / 120.0), 0.5, 3600.0);
        update();
    }
    void mousePressEvent(QMouseEvent *e) override { m_lastX = e->position().x(); }
    void mouseMoveEvent(QMouseEvent *e) override
    {
        const double dx = e->position().x() - m_lastX;
        m_lastX = e->position().x();
        backOffset_s = std::max(0.0, backOffset_s + dx * window_s / std::max(1, width()));
        update();
    }
    void mouseDoubleClickEvent(QMouseEvent *) override
    {
        backOffset_s = 0;
        update();
    }

private:
    double m_lastX = 0;
};

namespace {
const QColor kColours[] = {QColor(31, 119, 180), QColor(214, 39, 40), QColor(44, 160, 44),
                           QColor(255, 127, 14), QColor(148, 103, 189), QColor(140, 86, 75),
                           QColor(227, 119, 194), QColor(23, 190, 207)};
}

void PlotCanvas::paintEvent(QPaintEvent *)
{
    QPainter p(this);
    p.fillRect(rect(), Qt::white);
    const QRectF area = QRectF(rect()).adjusted(48, 8, -8, -22);
    p.setPen(QColor(180, 180, 180));
    p.drawRect(area);
    if (!rows || rows->empty() || visible.empty()) {
        p.setPen(Qt::gray);
        p.drawText(area, Qt::AlignCenter, QCoreApplication::translate("ks::app::PlotPanel", "Tick signals on the left; they plot while the robot runs."));
        return;
    }
    const double tEnd = std::max(window_s, rows->back().t_s - backOffset_s);
    const double tStart = tEnd - window_s;
    // Rows are in time order: binary search the visible range.
    auto lo = std::lower_bound(rows->begin(), rows->end(), tStart,
                               [](const ks::sim::TraceRow &r, double t) { return r.t_s < t; });
    auto hi = std::upper_bound(lo, rows->end(), tEnd,
                               [](double t, const ks::sim::TraceRow &r) { return t < r.t_s; });
    if (lo != rows->begin())
        --lo;
    double vmin = 1e300, vmax = -1e300;
    for (int s : visible) {
        for (auto it = lo; it != hi; ++it) {
            const double v = plotSignals()[static_cast<size_t>(s)].value(*it);
            vmin = std::min(vmin, v);
            vmax = std::max(vmax, v);
        }
    }
    if (vmin > vmax) {
        vmin = 0;
        vmax = 1;
    }
    if (vmax - vmin < 1e-9) {
        vmin -= 1;
        vmax += 1;
    }
    const double pad = 0.05 * (vmax - vmin);
    vmin -= pad;
    vmax += pad;
    auto X = [&](double t) { return area.left() + (t - tStart) / window_s * area.width(); };
    auto Y = [&](double v) { return area.bottom() - (v - vmin) / (vmax - vmin) * area.height(); };
    // Axes labels.
    p.setPen(Qt::darkGray);
    for (int i = 0; i <= 4; ++i) {
        const double v = vmin + (vmax - vmin) * i / 4;
        p.drawText(QRectF(0, Y(v) - 8, 44, 16), Qt::AlignRight | Qt::AlignVCenter,
                   QString::number(v, 'g', 4));
    }
    for (int i = 0; i <= 4; ++i) {
        const double t = tStart + window_s * i / 4;
        p.drawText(QRectF(X(t) - 30, area.bottom() + 3, 60, 16), Qt::AlignCenter,
                   QCoreApplication::translate("ks::app::PlotPanel", "%1 s").arg(t, 0, 'f', 1));
    }
    p.setClipRect(area);
    p.setRenderHint(QPainter::Antialiasing);
    int legendY = 8;
    size_t colour = 0;
    for (int s : visible) {
        const PlotSignal &sig = plotSignals()[static_cast<size_t>(s)];
        const QColor c = kColours[colour++ % std::size(kColours)];
        // At most two points per pixel column (min and max) keeps long runs cheap to draw.
        QPolygonF line;
        int column = -1;
        double cmin = 0, cmax = 0;
        for (auto it = lo; it != hi; ++it) {
            const int col = static_cast<int>(X(it->t_s));
            const double v = sig.value(*it);
            if (col != column) {
                if (column >= 0) {
                    line << QPointF(column, Y(cmin));
                    if (cmax != cmin)
                        line << QPointF(column, Y(cmax));
                }
                column = col;
                cmin = cmax = v;
            } else {
                cmin = std::min(cmin, v);
                cmax = std::max(cmax, v);
            }
        }
        if (column >= 0)
            line << QPointF(column, Y(cmin));
        p.setPen(QPen(c, 1.5));
        p.drawPolyline(line);
        p.drawText(QPointF(area.left() + 6, area.top() + (legendY += 14)),
                   *sig.unit ? QStringLiteral("%1 [%2]").arg(QLatin1String(sig.name), QLatin1String(sig.unit))
                             : QLatin1String(sig.name));
    }
}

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
    }
    side->addWidget(m_list, 1);
    auto *exportButton = new QPushButton(tr("Export CSV..."), this);
    exportButton->setToolTip(tr("Write the whole trace of this run as CSV"));
    side->addWidget(exportButton);
    layout->addLayout(side);
    m_canvas = new PlotCanvas(this);
    m_canvas->setToolTip(tr("Wheel: zoom time · drag: scroll back · double-click: latest"));
    layout->addWidget(m_canvas, 1);

    connect(m_list, &QListWidget::itemChanged, this, [this] {
        m_canvas->visible.clear();
        for (int i = 0; i < m_list->count(); ++i)
            if (m_list->item(i)->checkState() == Qt::Checked)
                m_canvas->visible.push_back(i);
        m_canvas->update();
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
}

void PlotPanel::setRows(const std::vector<ks::sim::TraceRow> *rows)
{
    m_rows = rows;
    m_canvas->rows = rows;
    m_canvas->update();
}

void PlotPanel::rowsChanged()
{
    if (m_canvas->isVisible())
        m_canvas->update();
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
    for (int i : m_canvas->visible)
        out << QLatin1String(plotSignals()[static_cast<size_t>(i)].name);
    return out;
}

double PlotPanel::window_s() const { return m_canvas->window_s; }

void PlotPanel::setWindow_s(double seconds)
{
    m_canvas->window_s = std::clamp(seconds, 0.5, 3600.0);
    m_canvas->update();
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
