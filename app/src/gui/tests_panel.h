// tests_panel.h - the Tests dock: the workspace's scenario files (and the bundled ones for the
// template), their expectations with pass/fail, the failing moment, and the coverage line.
#pragma once

#include <QList>
#include <QWidget>

class QLabel;
class QPushButton;
class QTreeWidget;
class QTreeWidgetItem;

namespace ks::app {

/** One `expect` step of a scenario file as the last run judged it. */
struct TestExpectationRow {
    enum class Status { NotRun, Passed, Failed, Skipped };
    int step = -1;          ///< index into the scenario's steps
    QString id;             ///< the step's id ("turns-right" or "step 4")
    QString does;           ///< "expect state == TURN within 500 ms"
    int line = 0;           ///< where the step starts in its file
    Status status = Status::NotRun;
    QString message;        ///< what happened, one sentence
    double failTime_s = -1.0;
    QString state;          ///< failed: the controller's state at that tick
    QString values;         ///< failed: "netAngle = 12.5, state = DRIVE"
};

/** One scenario file in the panel. */
struct TestFileRow {
    enum class Status { NotRun, Running, Passed, Failed, Error };
    QString path;
    QString name;           ///< the file's stem ("template-square")
    QString title;          ///< the file's "title" (tooltip)
    bool bundled = false;   ///< shipped with Kobuki Studio (for the template)
    Status status = Status::NotRun;
    QString error;          ///< Error: the loader's or the build's messages (file:line:column: error: ... [field])
    QString summary;        ///< "3 of 3 expectations held (robot, seed 1)"
    QList<TestExpectationRow> expectations;
};

/**
 * The seam for scenario tests: the window lists the files (setFiles), runs them and reports each
 * result (setFile); the panel emits runAllRequested() (its Run all button), runRequested(path)
 * (the context menu's Run this scenario, or Enter on a file), reloadRequested() and
 * failureActivated(path, step) for a double-click on a failed expectation.
 */
class TestsPanel : public QWidget {
    Q_OBJECT
public:
    explicit TestsPanel(QWidget *parent = nullptr);

    void setFiles(const QList<TestFileRow> &files);
    /** Replaces the row of `file.path` (adds it when new). */
    void setFile(const TestFileRow &file);
    QList<TestFileRow> files() const { return m_files; }
    /** Enables Run all / Run (off while a run is going) with a tooltip saying why not. */
    void setRunAvailable(bool available, const QString &why = QString());
    /** The coverage line under the list ("States entered: 6 of 6 ..."); empty hides it. */
    void setCoverage(const QString &text);
    QString coverage() const;
    /** A line above the list ("Running 3 scenarios ...", "Reproducing ..."); empty hides it. */
    void setNotice(const QString &text);
    QString notice() const;

    // ---- for tests ----
    QTreeWidget *tree() const { return m_tree; }
    QPushButton *runAllButton() const { return m_runAll; }
    /** The tree item of expectation `step` of `path`, or of the file itself (step < 0). */
    QTreeWidgetItem *itemFor(const QString &path, int step = -1) const;

signals:
    void runAllRequested();
    void runRequested(const QString &path);
    void reloadRequested();
    void failureActivated(const QString &path, int step);

private:
    void rebuild();
    void fillFile(QTreeWidgetItem *item, const TestFileRow &file);
    void onActivated(QTreeWidgetItem *item);
    void showContextMenu(const QPoint &pos);

    QList<TestFileRow> m_files;
    QLabel *m_notice;
    QTreeWidget *m_tree;
    QLabel *m_coverage;
    QPushButton *m_runAll;
    QPushButton *m_reload;
};

} // namespace ks::app
