// task_layouts.h - one dock layout per task (Edit, Run, Debug, Grade), like Qt Creator's modes.
#pragma once

#include <array>
#include <functional>

#include <QByteArray>
#include <QKeySequence>
#include <QObject>
#include <QString>
#include <QStringList>

class QActionGroup;
class QAction;
class QMainWindow;
class QWidget;

namespace ks::app {

/**
 * Each task keeps its own arrangement of the main window's docks. A task's first layout is its
 * preset: the window's as-built arrangement with only the task's docks shown and its tabs in front.
 * What the student changes (a dock closed, moved or resized) is kept for that task: leaving a task
 * saves its state, entering one restores it. Reset puts the current task back to its preset.
 */
class TaskLayouts : public QObject {
    Q_OBJECT
public:
    enum class Task { Edit, Run, Debug, Grade };
    static constexpr int kTaskCount = 4;

    struct Preset {
        QStringList docks;    ///< object names of the docks shown (every other dock is hidden)
        QStringList raised;   ///< docks brought to the front of their tab group, in this order
    };

    explicit TaskLayouts(QMainWindow *window);

    /** Takes the window's docks as they are now as the arrangement every preset starts from. */
    void captureBase();
    void setPreset(Task task, Preset preset) { m_presets[index(task)] = std::move(preset); }
    const Preset &preset(Task task) const { return m_presets[index(task)]; }
    /** Called after a preset was applied (the window sizes its docks for the task). */
    void setSizer(std::function<void(Task)> sizer) { m_sizer = std::move(sizer); }

    Task current() const { return m_current; }
    /** Saves the current task's layout and shows `task`'s (its preset the first time). */
    void switchTo(Task task);
    /** switchTo(task) when automatic switching is on (a run starts, a breakpoint stops, a grade starts). */
    void follow(Task task);
    /** Puts the current task's docks back to its preset and forgets what was changed. */
    void resetCurrent();
    bool automatic() const { return m_automatic; }
    void setAutomatic(bool on);

    /** Restores the saved layouts (QSettings group "layout") and the window state of the current task. */
    bool restore();
    /** Saves every task's layout and the current task to QSettings. */
    void save();

    /** One checkable action per task (Ctrl+1 ... Ctrl+4), exclusive. */
    QActionGroup *actions() const { return m_group; }
    QAction *action(Task task) const;
    /** Buttons for the tasks (for the menu bar's corner). */
    QWidget *createSwitcher(QWidget *parent) const;

    static QString id(Task task);     ///< "edit", "run", "debug", "grade" (settings keys)
    static QString title(Task task);  ///< translated name

signals:
    void taskChanged(ks::app::TaskLayouts::Task task);

private:
    static int index(Task task) { return static_cast<int>(task); }
    void applyPreset(Task task);
    void markCurrent();

    QMainWindow *m_window;
    QByteArray m_base;
    std::array<Preset, kTaskCount> m_presets;
    std::array<QByteArray, kTaskCount> m_states;   ///< what the student made of each task (empty: preset)
    std::function<void(Task)> m_sizer;
    Task m_current = Task::Run;
    bool m_automatic = true;
    QActionGroup *m_group = nullptr;
};

} // namespace ks::app
