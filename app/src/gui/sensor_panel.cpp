// sensor_panel.cpp - builds the field tree once, then only changes texts (cheap at 60 Hz).
#include "gui/sensor_panel.h"

#include "gui/fitted_columns.h"

#include <QFontMetrics>
#include <QHeaderView>

#include <cmath>

namespace ks::app {
namespace {
QString yesNo(bool b) { return b ? QStringLiteral("true") : QStringLiteral("false"); }
QString num(double v, int decimals) { return QString::number(v, 'f', decimals); }
const char *const kChargerNames[] = {"DISCHARGING", "DOCKING_CHARGED", "DOCKING_CHARGING",
                                     "ADAPTER_CHARGED", "ADAPTER_CHARGING"};
} // namespace

SensorPanel::SensorPanel(QWidget *parent) : QTreeWidget(parent)
{
    setColumnCount(2);
    setHeaderLabels({tr("Field"), tr("Value")});
    setUniformRowHeights(true);
    setIndentation(14);   // one level of groups: a small indent leaves the names their room
    setRow(ks::sim::TraceRow{});
    expandAll();
    m_nameWidth = columnContentWidth(this, 0, false);
    m_valueWidth = columnContentWidth(this, 1, true);
    fitNameValueColumns(this, m_nameWidth, m_valueWidth);
}

void SensorPanel::resizeEvent(QResizeEvent *event)
{
    QTreeWidget::resizeEvent(event);
    fitNameValueColumns(this, m_nameWidth, m_valueWidth);
}

QTreeWidgetItem *SensorPanel::group(const QString &title)
{
    m_group = nullptr;
    for (int i = 0; i < topLevelItemCount(); ++i) {
        if (topLevelItem(i)->text(0) == title)
            m_group = topLevelItem(i);
    }
    if (!m_group) {
        m_group = new QTreeWidgetItem(this, {title});
        m_group->setFirstColumnSpanned(true);
    }
    return m_group;
}

void SensorPanel::set(const QString &path, const QString &value)
{
    QTreeWidgetItem *item = m_items.value(path);
    if (!item) {
        // Show the last component (the tree's group says the rest); the tooltip has the C path.
        item = new QTreeWidgetItem(m_group, {path.section(QLatin1Char('.'), -1), value});
        item->setToolTip(0, path);
        item->setToolTip(1, value);
        m_items.insert(path, item);
        return;
    }
    if (item->text(1) != value) {
        item->setText(1, value);
        item->setToolTip(1, value);
        if (m_nameWidth > 0) {
            // A longer value than any before widens the value column (never narrows it: no jitter).
            QFont bold = font();
            bold.setBold(true);
            const int w = QFontMetrics(bold).horizontalAdvance(value) + 12;
            if (w > m_valueWidth) {
                m_valueWidth = w;
                fitNameValueColumns(this, m_nameWidth, m_valueWidth);
            }
        }
        QFont f = item->font(1);
        f.setBold(true);
        item->setFont(1, f);
    } else if (item->font(1).bold()) {
        QFont f = item->font(1);
        f.setBold(false);
        item->setFont(1, f);
    }
}

QString SensorPanel::value(const QString &path) const
{
    const QTreeWidgetItem *item = m_items.value(path);
    return item ? item->text(1) : QString();
}

void SensorPanel::setRow(const ks::sim::TraceRow &r)
{
    const KobukiSensors_t &s = r.sensors;
    group(tr("Controller"));
    QString state = tr("unknown");
    if (r.state >= 0)
        state = r.state < m_stateNames.size() ? QStringLiteral("%1 (%2)").arg(m_stateNames[r.state]).arg(r.state)
                                              : QString::number(r.state);
    set(QStringLiteral("state"), state);
    set(QStringLiteral("time"), tr("%1 s (tick %2)").arg(num(r.t_s, 2)).arg(r.tick));
    set(QStringLiteral("netDistance"), tr("%1 mm").arg(r.netDistance));
    set(QStringLiteral("netAngle"), tr("%1 °").arg(r.netAngle));
    set(QStringLiteral("*pLeftWheelSpeed"), tr("%1 mm/s").arg(r.leftCmd_mm_s));
    set(QStringLiteral("*pRightWheelSpeed"), tr("%1 mm/s").arg(r.rightCmd_mm_s));
    // The base-control command sent to the Kobuki, as two short rows (one long value would squeeze the names).
    set(QStringLiteral("base speed"), tr("%1 mm/s").arg(r.baseSpeed_mm_s));
    set(QStringLiteral("base radius"), tr("%1 mm").arg(r.baseRadius_mm));
    group(tr("Accelerometer (filtered, g)"));
    set(QStringLiteral("accelAxes.x"), num(r.accel.x, 3));
    set(QStringLiteral("accelAxes.y"), num(r.accel.y, 3));
    set(QStringLiteral("accelAxes.z"), num(r.accel.z, 3));
    group(tr("Bumpers and wheel drops"));
    const auto &b = s.bumps_wheelDrops;
    set(QStringLiteral("sensors.bumps_wheelDrops.bumpLeft"), yesNo(b.bumpLeft));
    set(QStringLiteral("sensors.bumps_wheelDrops.bumpCenter"), yesNo(b.bumpCenter));
    set(QStringLiteral("sensors.bumps_wheelDrops.bumpRight"), yesNo(b.bumpRight));
    set(QStringLiteral("sensors.bumps_wheelDrops.wheeldropLeft"), yesNo(b.wheeldropLeft));
    set(QStringLiteral("sensors.bumps_wheelDrops.wheeldropRight"), yesNo(b.wheeldropRight));
    group(tr("Cliff sensors"));
    set(QStringLiteral("sensors.cliffLeft"), yesNo(s.cliffLeft));
    set(QStringLiteral("sensors.cliffCenter"), yesNo(s.cliffCenter));
    set(QStringLiteral("sensors.cliffRight"), yesNo(s.cliffRight));
    set(QStringLiteral("sensors.cliffLeftSignal"), QString::number(s.cliffLeftSignal));
    set(QStringLiteral("sensors.cliffCenterSignal"), QString::number(s.cliffCenterSignal));
    set(QStringLiteral("sensors.cliffRightSignal"), QString::number(s.cliffRightSignal));
    group(tr("Buttons"));
    set(QStringLiteral("sensors.buttons.B0"), yesNo(s.buttons.B0));
    set(QStringLiteral("sensors.buttons.B1"), yesNo(s.buttons.B1));
    set(QStringLiteral("sensors.buttons.B2"), yesNo(s.buttons.B2));
    group(tr("Wheels"));
    set(QStringLiteral("sensors.LeftWheelEncoder"), QString::number(s.LeftWheelEncoder));
    set(QStringLiteral("sensors.RightWheelEncoder"), QString::number(s.RightWheelEncoder));
    set(QStringLiteral("sensors.LeftWheelCurrent"), QString::number(s.LeftWheelCurrent));
    set(QStringLiteral("sensors.RightWheelCurrent"), QString::number(s.RightWheelCurrent));
    set(QStringLiteral("sensors.LeftWheelPWM"), QString::number(s.LeftWheelPWM));
    set(QStringLiteral("sensors.RightWheelPWM"), QString::number(s.RightWheelPWM));
    set(QStringLiteral("sensors.LeftWheelOverCurrent"), yesNo(s.LeftWheelOverCurrent));
    set(QStringLiteral("sensors.RightWheelOverCurrent"), yesNo(s.RightWheelOverCurrent));
    group(tr("Other"));
    set(QStringLiteral("sensors.TimeStamp"), tr("%1 ms").arg(s.TimeStamp));
    set(QStringLiteral("sensors.BatteryVoltage"), tr("%1 (%2 V)").arg(s.BatteryVoltage).arg(num(s.BatteryVoltage * 0.1, 1)));
    const int cs = static_cast<int>(s.chargingState);
    set(QStringLiteral("sensors.chargingState"),
        cs >= 0 && cs < 5 ? QLatin1String(kChargerNames[cs]) : QString::number(cs));
    set(QStringLiteral("sensors.Angle"), tr("%1 (%2 °)").arg(s.Angle).arg(num(s.Angle / 100.0, 2)));
    set(QStringLiteral("sensors.AngleRate"), QString::number(s.AngleRate));
    group(tr("True state (simulator only)"));
    set(QStringLiteral("x, y"), tr("%1 m, %2 m").arg(num(r.pose.x_m, 3), num(r.pose.y_m, 3)));
    set(QStringLiteral("yaw"), tr("%1 °").arg(num(r.pose.yaw_rad * 180 / M_PI, 1)));
    set(QStringLiteral("z"), tr("%1 m").arg(num(r.z_m, 3)));
    set(QStringLiteral("pitch, roll"),
        tr("%1 °, %2 °").arg(num(r.pitch_rad * 180 / M_PI, 1), num(r.roll_rad * 180 / M_PI, 1)));
    set(QStringLiteral("speed"), tr("%1 m/s").arg(num(r.forwardSpeed_m_s, 3)));
}

} // namespace ks::app
