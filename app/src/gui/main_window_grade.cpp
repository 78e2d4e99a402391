// main_window_grade.cpp - the grade view: live requirement lamps from the grading monitors, the
// Grade button (one profile or both, off the GUI thread), and opening a graded failure at its moment.
//
// Sections: live lamps | grading (startGrade, the session it keeps) | the graded report in the
// panel (lamps with their failing runs, profile differences) | reproducing a failure.
#include "gui/main_window.h"

#include "gui/console_panel.h"
#include "gui/debug_controller.h"
#include "gui/requirements_panel.h"
#include "gui/run_controller.h"
#include "gui/task_layouts.h"
#include "gui/world_document.h"

#include <QComboBox>
#include <QCoreApplication>
#include <QFutureWatcher>
#include <QPointer>
#include <QSpinBox>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QtConcurrent/QtConcurrentRun>

#include "ks/sim/grading/grade.h"
#include "ks/sim/grading/monitors.h"
#include "ks/sim/grading/portability.h"
#include "ks/sim/grading/reports.h"
#include "ks/sim/grading/suite.h"

namespace ks::app {
namespace {

/** The monitors shown live: the course requirements (the course-parity checks need a scenario). */
std::vector<std::string> liveMonitorIds()
{
    std::vector<std::string> ids;
    for (const auto &info : ks::sim::monitorRegistry()) {
        if (info.group == "requirement")
            ids.push_back(info.id);
    }
    return ids;
}

QString titleOf(const std::string &id)
{
    if (const auto *info = ks::sim::findMonitor(id))
        return QString::fromStdString(info->title);
    return QString::fromStdString(id);
}

QString qs(const std::string &s)
{
    return QString::fromStdString(s);
}

/** The profile a report graded `scenario` in ("robot" when the scenario is unknown). */
QString profileOf(const ks::sim::GradeReport &report, const std::string &scenario)
{
    for (const auto &sc : report.scenarios)
        if (sc.name == scenario)
            return QString::fromLatin1(ks::sim::profileName(sc.profile));
    return QStringLiteral("robot");
}

QString evidenceText(const ks::sim::Evidence &e)
{
    return e.detail.empty() ? qs(e.hint) : qs(e.hint + " (" + e.detail + ")");
}

/** Every failing run of requirement `id` in `report`, in the report's run order (scenario, seed). */
QList<GradedRun> failuresOf(const ks::sim::GradeReport &report, const std::string &id)
{
    QList<GradedRun> out;
    for (const auto &run : report.runs) {
        for (const auto &r : run.results) {
            if (r.id != id || r.verdict != ks::sim::Verdict::Fail || !r.failure)
                continue;
            GradedRun g;
            g.requirement = qs(id);
            g.scenario = qs(run.scenario);
            g.seed = run.seed;
            g.profile = profileOf(report, run.scenario);
            g.at_s = r.failure->t_s;
            g.message = evidenceText(*r.failure);
            g.reproduce = qs(ks::sim::reproduceCommand(report, run.scenario, run.seed));
            out.push_back(g);
        }
    }
    return out;
}

} // namespace

// ---- live lamps ----

void MainWindow::restartMonitors()
{
    m_monitors = std::make_shared<ks::sim::MonitorSet>();
    m_monitorFed = 0;
    std::string error;
    for (const auto &id : liveMonitorIds())
        m_monitors->add(id, {}, &error);
    ks::sim::MonitorContext context;
    context.world = &m_worldDoc->world();
    context.goal = m_worldDoc->world().goal;
    context.controlPeriod_s = ks::sim::controlPeriod(simConfig().profile);
    context.duration_s = 1e9;   // an open-ended interactive run
    m_monitors->start(context);
    updateLamps();
}

void MainWindow::feedMonitors()
{
    if (!m_monitors)
        restartMonitors();
    const auto &rows = m_run->rows();
    if (m_monitorFed > rows.size())
        m_monitorFed = 0;
    for (; m_monitorFed < rows.size(); ++m_monitorFed)
        m_monitors->observe(rows[m_monitorFed]);
    updateLamps();
}

void MainWindow::updateLamps()
{
    if (m_gradePinned)   // a graded failure is open: the panel keeps the graded report
        return;
    QList<RequirementLamp> lamps;
    for (const auto &r : m_monitors->results()) {
        RequirementLamp lamp;
        lamp.id = QString::fromStdString(r.id);
        lamp.title = titleOf(r.id);
        if (r.verdict == ks::sim::Verdict::Fail && r.failure) {
            lamp.status = RequirementLamp::Status::Failed;
            lamp.at_s = r.failure->t_s;
            lamp.message = QString::fromStdString(r.failure->hint + " (" + r.failure->detail + ")");
        } else if (r.verdict == ks::sim::Verdict::Pass) {
            lamp.status = RequirementLamp::Status::Passed;
            lamp.message = r.final ? tr("passed") : tr("holds so far");
        } else {
            lamp.message = r.note.empty() ? tr("not exercised yet") : QString::fromStdString(r.note);
        }
        lamps.push_back(lamp);
    }
    m_requirements->setLamps(lamps);
}

// ---- grading ----

/** The last grade: what the panel shows and what a double-click reproduces. */
struct MainWindow::GradeSession {
    ks::sim::SuiteDef suite;                                ///< as resolved (each scenario's own profile)
    ks::sim::GradeReport report;                            ///< the only, or the first profile's, report
    std::optional<ks::sim::PortabilityReport> portability;  ///< with "Both odometry profiles"
    std::unique_ptr<QTemporaryDir> worlds;                  ///< scenario worlds written for reproductions

    /** The report that graded in `profile` (the only report when one profile was graded). */
    const ks::sim::GradeReport &reportFor(const QString &profile) const
    {
        if (portability && profile == QLatin1String(ks::sim::profileName(portability->second)))
            return portability->secondReport;
        return portability ? portability->firstReport : report;
    }
};

void MainWindow::setGradeScope(const QStringList &scenarios, int seeds)
{
    m_gradeScenarios = scenarios;
    m_gradeSeeds = std::max(0, seeds);
}

void MainWindow::startGrade()
{
    const auto &build = m_run->lastBuild();
    if (m_grading)
        return;
    // The chart in front is the controller: its C is generated (and so compiled) for the grade.
    std::string source = build.sourcePath;
    if (chartTabIsCurrent()) {
        source = generateChartC(80).toStdString();   // the suite's scenarios run the robot profile
        if (source.empty())
            return;
    } else if (!build.ok) {
        m_console->appendLine(tr("Build the controller (F5) before grading it."), ConsolePanel::Kind::Event);
        return;
    }
    ks::sim::Diagnostics diagnostics;
    auto suite = ks::sim::resolveSuite("navigation", diagnostics);
    if (!suite) {
        for (const auto &d : diagnostics)
            m_console->appendLine(QString::fromStdString(d.format()), ConsolePanel::Kind::Error);
        return;
    }
    const bool both = m_requirements->bothProfiles();
    m_grading = true;
    m_tasks->follow(TaskLayouts::Task::Grade);
    m_requirements->setGradeAvailable(false, tr("Grading..."));
    m_requirements->setGradeProgress(0.0);
    m_console->appendLine(both ? tr("Grading against the '%1' suite in the robot and the CyberSim profile ...")
                                     .arg(QString::fromStdString(suite->name))
                               : tr("Grading against the '%1' suite ...").arg(QString::fromStdString(suite->name)),
                          ConsolePanel::Kind::Event);

    ks::sim::GradeOptions options;
    options.seeds = m_gradeSeeds;
    for (const QString &name : m_gradeScenarios)
        options.onlyScenarios.push_back(name.toStdString());
    size_t total = 0;
    for (const auto &sc : suite->scenarios) {
        if (options.onlyScenarios.empty() ||
            std::find(options.onlyScenarios.begin(), options.onlyScenarios.end(), sc.name) != options.onlyScenarios.end())
            total += size_t(options.seeds > 0 ? options.seeds : std::max(1, sc.seeds));
    }
    if (both)
        total *= 2;
    QPointer<MainWindow> self(this);
    auto done = std::make_shared<size_t>(0);
    options.onRun = [self, done, total](const ks::sim::RunRecord &) {
        const double fraction = total ? std::min(1.0, double(++*done) / double(total)) : 1.0;
        QMetaObject::invokeMethod(QCoreApplication::instance(), [self, fraction] {
            if (self)
                self->m_requirements->setGradeProgress(fraction);
        });
    };
    using Result = std::shared_ptr<GradeSession>;
    auto *watcher = new QFutureWatcher<Result>(this);
    connect(watcher, &QFutureWatcher<Result>::finished, this, [this, watcher] {
        m_gradeSession = watcher->result();
        watcher->deleteLater();
        m_grading = false;
        m_requirements->setGradeProgress(-1.0);
        m_requirements->setGradeAvailable(true);
        showGradeResult();
        emit gradeFinished(m_gradeSession->report.score, m_gradeSession->report.maxScore);
    });
    // The same library calls as `grade` and `grade --profiles robot,cybersim`.
    watcher->setFuture(QtConcurrent::run([source, suite = *suite, options, both]() -> Result {
        auto session = std::make_shared<GradeSession>();
        session->suite = suite;
        if (both) {
            ks::sim::ControllerBuild graded = ks::sim::buildController(source, options.build);
            session->portability =
                ks::sim::compareProfiles(graded, suite, KS_PROFILE_ROBOT, KS_PROFILE_CYBERSIM, options);
            ks::sim::discardBuild(graded);
            session->report = session->portability->firstReport;
        } else {
            session->report = ks::sim::gradeSource(source, suite, options);
        }
        return session;
    }));
}

// ---- the graded report in the panel ----

void MainWindow::showGradeResult()
{
    const GradeSession &session = *m_gradeSession;
    const ks::sim::GradeReport &report = session.report;
    for (const QString &line : QString::fromStdString(ks::sim::formatSummary(report)).split('\n'))
        if (!line.isEmpty())
            m_console->appendLine(line, ConsolePanel::Kind::Event);
    if (session.portability)
        for (const QString &line : qs(ks::sim::formatPortability(*session.portability)).split('\n'))
            if (!line.isEmpty())
                m_console->appendLine(line, ConsolePanel::Kind::Event);

    QList<RequirementLamp> lamps;
    for (const auto &req : report.requirements) {
        RequirementLamp lamp;
        lamp.id = QString::fromStdString(req.id);
        lamp.title = QString::fromStdString(req.title);
        lamp.failures = failuresOf(report, req.id);
        int passed = req.passed;
        if (session.portability) {   // the lamp fails when it fails in either profile
            lamp.failures += failuresOf(session.portability->secondReport, req.id);
            for (const auto &other : session.portability->secondReport.requirements)
                if (other.id == req.id)
                    passed += other.passed;
        }
        if (!lamp.failures.isEmpty()) {
            const GradedRun &first = lamp.failures.front();
            lamp.status = RequirementLamp::Status::Failed;
            lamp.at_s = first.at_s;
            lamp.message = session.portability
                               ? tr("%1 (scenario %2, seed %3, %4 profile)")
                                     .arg(first.message, first.scenario)
                                     .arg(first.seed)
                                     .arg(first.profile)
                               : tr("%1 (scenario %2, seed %3)").arg(first.message, first.scenario).arg(first.seed);
        } else if (passed > 0) {
            lamp.status = RequirementLamp::Status::Passed;
            lamp.message = tr("passed in %1 runs").arg(passed);
        } else {
            lamp.message = tr("not exercised");
        }
        lamps.push_back(lamp);
    }
    m_gradePinned = false;
    m_requirements->setNotice({});
    m_requirements->setLamps(lamps);
    m_gradePinned = true;   // kept until the next Build & Run, through the reproductions it opens

    QList<ProfileDifferenceRow> rows;
    QString summary;
    if (session.portability) {
        const auto &port = *session.portability;
        const QString a = QString::fromLatin1(ks::sim::profileName(port.first));
        const QString b = QString::fromLatin1(ks::sim::profileName(port.second));
        QStringList causes;
        for (const auto &h : port.hints)
            causes << tr("%1:%2 '%3': %4").arg(qs(h.file)).arg(h.line).arg(qs(h.code), qs(h.why));
        for (const auto &d : port.differences) {
            ProfileDifferenceRow row;
            const bool firstFails = d.first == ks::sim::Verdict::Fail;
            const ks::sim::GradeReport &failing = firstFails ? port.firstReport : port.secondReport;
            row.failing.requirement = qs(d.requirement);
            row.failing.scenario = qs(d.scenario);
            row.failing.seed = d.seed;
            row.failing.profile = firstFails ? a : b;
            row.failing.at_s = d.failure ? d.failure->t_s : -1.0;
            row.failing.message = d.failure ? evidenceText(*d.failure) : QString();
            row.failing.reproduce = qs(ks::sim::reproduceCommand(failing, d.scenario, d.seed));
            row.passesIn = firstFails ? b : a;
            const ks::sim::Verdict other = firstFails ? d.second : d.first;
            row.otherVerdict = other == ks::sim::Verdict::Pass ? tr("passes") : tr("is not exercised");
            row.divergedAt_s = d.divergenceChecked ? d.divergedAt_s : -1.0;
            row.cause = causes.isEmpty() ? tr("not seen in the source") : causes.join(QStringLiteral("; "));
            rows.push_back(row);
        }
        summary = tr("Both profiles: %1 %2 / %3, %4 %5 / %6. ")
                      .arg(a)
                      .arg(port.firstReport.score, 0, 'f', 1)
                      .arg(port.firstReport.maxScore, 0, 'f', 1)
                      .arg(b)
                      .arg(port.secondReport.score, 0, 'f', 1)
                      .arg(port.secondReport.maxScore, 0, 'f', 1) +
                  (rows.isEmpty() ? tr("No requirement passes in one profile and fails in the other.")
                                  : tr("%1 requirement run(s) pass in one profile and fail in the other "
                                       "(double-click one to open it):")
                                        .arg(rows.size()));
    }
    m_requirements->setProfileDifferences(rows, summary);
}

// ---- reproducing a failure ----

bool MainWindow::openGradedFailure(const GradedRun &run)
{
    if (!m_gradeSession || m_grading) {
        m_console->appendLine(m_grading ? tr("Wait for the grade to finish, then open its failures.")
                                        : tr("Grade the controller first: then double-click a failed requirement."),
                              ConsolePanel::Kind::Event);
        return false;
    }
    GradeSession &session = *m_gradeSession;
    const ks::sim::GradeReport &report = session.reportFor(run.profile);
    // The scenarios as graded (seed count and profile applied), so the run is the graded one.
    ks::sim::SuiteDef suite = session.suite;
    suite.scenarios = report.scenarios;
    ks::sim::Diagnostics diagnostics;
    auto scenario = ks::sim::scenarioRun(suite, run.scenario.toStdString(), run.seed, diagnostics);
    if (!scenario) {
        for (const auto &d : diagnostics)
            m_console->appendLine(qs(d.format()), ConsolePanel::Kind::Error);
        return false;
    }
    if (!session.worlds)
        session.worlds = std::make_unique<QTemporaryDir>();
    const QString worldPath =
        session.worlds->filePath(QStringLiteral("%1-seed%2-%3.json").arg(run.scenario).arg(run.seed).arg(run.profile));
    std::string error;
    if (!session.worlds->isValid() || !ks::sim::writeScenarioWorld(*scenario, worldPath.toStdString(), &error)) {
        m_console->appendLine(tr("Could not write the scenario's world %1: %2").arg(worldPath, qs(error)),
                              ConsolePanel::Kind::Error);
        return false;
    }
    setWorldEditMode(false);
    if (!openWorldFile(worldPath))
        return false;
    selectProfile(run.profile);
    m_seedBox->setValue(int(std::min<quint64>(run.seed, quint64(m_seedBox->maximum()))));

    const QString reason = tr("%1 failed at t = %2 s in %3 (seed %4, %5 profile): %6")
                               .arg(run.requirement)
                               .arg(run.at_s, 0, 'f', 2)
                               .arg(run.scenario)
                               .arg(run.seed)
                               .arg(run.profile, run.message);
    m_requirements->setNotice(tr("Reproducing %1 in %2 (seed %3, %4 profile) up to t = %5 s ...")
                                  .arg(run.requirement, run.scenario)
                                  .arg(run.seed)
                                  .arg(run.profile)
                                  .arg(run.at_s, 0, 'f', 2));
    statusBar()->showMessage(m_requirements->notice());
    runToMoment(qs(report.sourcePath), scenario->spec.config, run.at_s, reason,
                [this, reason, run] {
                    m_requirements->setNotice(reason + QStringLiteral("\n") +
                                              tr("Reproduce it on the command line: %1").arg(run.reproduce));
                },
                [this, run](double reached) {
                    const QString text = tr("The reproduced run ended at t = %1 s, before %2's failing moment (%3 s): "
                                            "the controller or the world changed since the grade.")
                                             .arg(reached, 0, 'f', 2)
                                             .arg(run.requirement)
                                             .arg(run.at_s, 0, 'f', 2);
                    m_console->appendLine(text, ConsolePanel::Kind::Error);
                    m_requirements->setNotice(text);
                    statusBar()->showMessage(text);
                });
    return true;
}

void MainWindow::runToMoment(const QString &source, const ks::sim::SimConfig &config, double at_s,
                             const QString &reason, std::function<void()> stopped,
                             std::function<void(double reached_s)> endedEarly)
{
    // At full speed up to the moment; the one-shot stop of the debugger halts it there.
    m_debug->stopAtTime(at_s, reason);
    m_run->setSpeed(0.0);
    auto stoppedConn = std::make_shared<QMetaObject::Connection>();
    auto ended = std::make_shared<QMetaObject::Connection>();
    auto finish = [this, stoppedConn, ended] {
        disconnect(*stoppedConn);
        disconnect(*ended);
        m_run->setSpeed(m_speedBox->currentData().toDouble());
    };
    *stoppedConn = connect(m_debug, &DebugController::stopped, this,
                           [this, finish, reason, stopped](uint32_t tick, const QString &text) {
                               if (!text.contains(reason))
                                   return;
                               finish();
                               scrubTo(int(tick));   // the timeline's cursor on the moment (not "live")
                               statusBar()->showMessage(reason);   // stays until the next message
                               if (stopped)
                                   stopped();
                           });
    // The old run ends first (while the source builds): only an end after the start counts.
    auto started = std::make_shared<bool>(false);
    *ended = connect(m_run, &RunController::phaseChanged, this,
                     [this, finish, started, endedEarly](RunController::Phase phase) {
                         if (phase == RunController::Phase::Running)
                             *started = true;
                         if (phase != RunController::Phase::Ended || !*started || !m_debug->stopAtTimePending())
                             return;
                         finish();
                         m_debug->stopAtTime(-1.0, {});
                         if (endedEarly)
                             endedEarly(m_run->rows().empty() ? 0.0 : m_run->rows().back().t_s);
                     });
    m_run->buildAndRun(source, m_worldDoc->world(), config);
    updateRunActions();
}

} // namespace ks::app
