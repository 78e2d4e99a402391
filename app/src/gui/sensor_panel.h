// sensor_panel.h - every KobukiSensors_t field live, plus wheel commands, net values, accelerometer, state.
#pragma once

#include <QStringList>
#include <QTreeWidget>

#include "ks/sim/trace.h"

namespace ks::app {

/**
 * A two-column tree (field, value) updated from the latest trace row; changed values turn bold.
 * Columns are sized to their content; a cut cell shows its full text in the tooltip.
 */
class SensorPanel : public QTreeWidget {
    Q_OBJECT
public:
    explicit SensorPanel(QWidget *parent = nullptr);

    void setRow(const ks::sim::TraceRow &row);
    /** Names of the controller's states by id (from its enum), to show "DRIVE" instead of 4. */
    void setStateNames(const QStringList &names) { m_stateNames = names; }
    /** The value shown for a field path such as "sensors.bumps_wheelDrops.bumpLeft"; empty if none. */
    QString value(const QString &path) const;

protected:
    void resizeEvent(QResizeEvent *event) override;

private:
    QTreeWidgetItem *group(const QString &title);
    void set(const QString &path, const QString &value);

    QStringList m_stateNames;
    QHash<QString, QTreeWidgetItem *> m_items;
    QTreeWidgetItem *m_group = nullptr;
    int m_nameWidth = 0;    ///< content widths (fitted_columns.h); the value width only grows
    int m_valueWidth = 0;
};

} // namespace ks::app
