// requirements_panel.h - live requirement lamps and the Grade button; fed by the grading monitors.
#pragma once

#include <QList>
#include <QWidget>

class QProgressBar;
class QPushButton;
class QTreeWidget;

namespace ks::app {

/** One lamp: a requirement's live verdict ("R3 pause/resume: failed at 12.4 s"). */
struct RequirementLamp {
    enum class Status { Pending, Passed, Failed };
    QString id;          ///< "R3"
    QString title;       ///< "pause/resume"
    Status status = Status::Pending;
    double at_s = -1.0;  ///< when it passed or failed, -1 if not yet
    QString message;     ///< evidence or hint from the monitor
    bool operator==(const RequirementLamp &) const = default;
};

/**
 * The seam for grading: whoever runs the monitors calls setLamps() (each tick or on change) and
 * setGradeProgress(); the panel shows lamps and emits lampActivated(t) when one is clicked so
 * the window can show that moment, and gradeRequested() for the Grade button.
 */
class RequirementsPanel : public QWidget {
    Q_OBJECT
public:
    explicit RequirementsPanel(QWidget *parent = nullptr);

    void setLamps(const QList<RequirementLamp> &lamps);
    QList<RequirementLamp> lamps() const { return m_lamps; }
    /** Enables the Grade button (when a grader is available) with a tooltip explaining why not. */
    void setGradeAvailable(bool available, const QString &why = QString());
    /** 0..1 while grading; < 0 hides the bar. */
    void setGradeProgress(double fraction);

signals:
    void lampActivated(double t_s);
    void gradeRequested();

private:
    QList<RequirementLamp> m_lamps;
    QTreeWidget *m_tree = nullptr;
    QPushButton *m_grade = nullptr;
    QProgressBar *m_progress = nullptr;
};

} // namespace ks::app
