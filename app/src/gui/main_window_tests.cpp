// main_window_tests.cpp - the Tests dock: the workspace's scenario files, running them in the
// isolated worker off the GUI thread (like `kobuki-studio test`), opening a failed expectation at
// its moment, and the coverage of the last run or test run on the chart.
//
// Sections: the dock and its actions | listing | running | showing the results | opening a
// failure | coverage on the chart.
#include "gui/main_window.h"

#include "gui/console_panel.h"
#include "gui/run_controller.h"
#include "gui/tests_panel.h"
#include "gui/world_document.h"
#include "gui/workspace.h"

#include "chart_editor.h"
#include "chart_scene.h"
#include "code/code_editor.h"
#include "ks/codegen/chart_to_c.h"
#include "ks/editor/chart_document.h"
#include "ks/sim/debug/state_probe.h"
#include "ks/sim/grading/portability.h"
#include "ks/sim/scenario_test.h"

#include <QCoreApplication>
#include <QDir>
#include <QDockWidget>
#include <QFileInfo>
#include <QFutureWatcher>
#include <QMenu>
#include <QSaveFile>
#include <QSet>
#include <QSpinBox>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QtConcurrent/QtConcurrentRun>

#include <algorithm>
#include <map>

namespace ks::app {
namespace {

QString qs(const std::string &s)
{
    return QString::fromStdString(s);
}

QString formatDiagnostics(const ks::sim::Diagnostics &d)
{
    QStringList lines;
    for (const auto &x : d)
        lines << qs(x.format());
    return lines.join(QLatin1Char('\n'));
}

/** One scenario file to run (already loaded). */
struct TestJob {
    QString path;
    ks::sim::TestScenario scenario;
};

/** What the worker thread hands back: per job a result or an error, and the coverage of the set. */
struct TestBatch {
    struct One {
        QString path;
        QString error;   ///< the build, a condition or the worker failed
        std::optional<ks::sim::TestRunResult> result;
    };
    std::vector<One> results;
    ks::sim::Coverage coverage;
    std::optional<ks::sim::ChartModel> chart;
};

/** Runs `jobs` with the controller compiled from cPaths[profile] (the same library calls as `test`). */
TestBatch runTestBatch(const std::vector<TestJob> &jobs, const std::map<KsProfile, std::string> &cPaths, bool chart)
{
    struct Built {
        ks::sim::ControllerBuild build;
        ks::sim::debug::ExprOptions names;
        int32_t initialState = -1;
        QString error;
    };
    TestBatch out;
    std::map<KsProfile, Built> builds;
    for (const auto &[profile, cPath] : cPaths) {
        Built &b = builds[profile];
        b.build = ks::sim::buildController(cPath);
        if (!b.build.ok) {
            b.error = QCoreApplication::translate("ks::app::MainWindow", "%1 did not compile:\n%2")
                          .arg(qs(cPath), formatDiagnostics(b.build.diagnostics));
            continue;
        }
        b.names.stateNames = ks::sim::debug::stateNamesOfFile(cPath);
        std::string why;
        b.names.variables = ks::sim::debug::declaredVariables(b.build.sourcePath, b.build.modulePath, &why);
        if (b.names.variables.size() > ks::sim::kMaxRowVariables)
            b.names.variables.resize(ks::sim::kMaxRowVariables);
        b.initialState = ks::sim::initialStateOf(cPath, b.names.stateNames);
        if (chart && !out.chart)
            out.chart = ks::sim::chartModelOfGeneratedC(cPath, b.names.stateNames);
    }
    for (const TestJob &job : jobs) {
        TestBatch::One one;
        one.path = job.path;
        Built &b = builds[job.scenario.profile];
        if (!b.error.isEmpty()) {
            one.error = b.error;
            out.results.push_back(std::move(one));
            continue;
        }
        ks::sim::Diagnostics d;
        auto conditions = ks::sim::checkConditions(job.scenario, b.names, d);
        if (!conditions) {
            one.error = formatDiagnostics(d);
            out.results.push_back(std::move(one));
            continue;
        }
        ks::sim::TestRunOptions options;
        options.exprOptions = b.names;
        options.initialState = b.initialState;
        ks::sim::TestRunResult result = ks::sim::runTestScenario(b.build, job.scenario, *conditions, options);
        if (!result.error.empty())
            one.error = qs(result.error);
        else
            out.coverage.merge(result.coverage);
        one.result = std::move(result);
        out.results.push_back(std::move(one));
    }
    for (auto &[profile, b] : builds)
        ks::sim::discardBuild(b.build);
    return out;
}

int periodMs(KsProfile profile)
{
    return int(std::lround(ks::sim::controlPeriod(profile) * 1000.0));
}

} // namespace

/** The listed files, the last test run's results, and the coverage shown on the chart. */
struct MainWindow::TestSession {
    struct File {
        QString path;
        bool bundled = false;
        std::optional<ks::sim::TestScenario> scenario;   ///< empty: it did not load (error)
        QString error;
        std::optional<ks::sim::TestRunResult> result;    ///< the last run of it
    };
    std::vector<File> files;
    bool chart = false;                  ///< the last test run ran the chart in front (its generated C)
    std::unique_ptr<QTemporaryDir> generated;   ///< the chart's C per profile for the test run
    ks::sim::Coverage coverage;          ///< of the last run or test run shown on the chart
    std::optional<ks::sim::ChartModel> chartModel;
    QString coverageOf;                  ///< "the tests" / "the last run"

    File *find(const QString &path)
    {
        for (auto &f : files)
            if (f.path == path)
                return &f;
        return nullptr;
    }
};

// ---- the dock and its actions ----

void MainWindow::createTests()
{
    m_testSession = std::make_shared<TestSession>();
    m_tests = new TestsPanel(this);
    auto *dock = new QDockWidget(tr("Tests"), this);
    dock->setObjectName(QStringLiteral("testsDock"));
    dock->setWidget(m_tests);
    addDockWidget(Qt::RightDockWidgetArea, dock);
    if (auto *reqs = findChild<QDockWidget *>(QStringLiteral("requirementsDock")))
        tabifyDockWidget(reqs, dock);
    if (auto *sensors = findChild<QDockWidget *>(QStringLiteral("sensorsDock")))
        sensors->raise();
    if (m_viewMenu) {
        m_viewMenu->addAction(dock->toggleViewAction());
        m_coverageAction = m_viewMenu->addAction(tr("Show &coverage on the chart"));
        m_coverageAction->setObjectName(QStringLiteral("coverageAction"));
        m_coverageAction->setCheckable(true);
        m_coverageAction->setChecked(true);
        m_coverageAction->setToolTip(tr("After a run or a test run, states never entered are dimmed and transitions "
                                        "never taken drawn thin and dashed"));
        connect(m_coverageAction, &QAction::toggled, this, &MainWindow::setCoverageShown);
    }
    auto *runAll = new QAction(tr("Run all &tests"), this);
    runAll->setObjectName(QStringLiteral("runTestsAction"));
    runAll->setShortcut(QKeySequence(tr("Ctrl+F6")));
    runAll->setToolTip(tr("Run every scenario file of the Tests panel against the controller (Ctrl+F6)"));
    connect(runAll, &QAction::triggered, this, [this, dock] {
        dock->show();
        dock->raise();
        runTests();
    });
    if (auto *runMenu = qobject_cast<QMenu *>(m_runAction->parent()))
        runMenu->insertAction(m_gradeAction, runAll);
    else
        addAction(runAll);
    auto *record = new QAction(tr("Record &scenario..."), this);
    record->setObjectName(QStringLiteral("recordScenarioAction"));
    record->setToolTip(tr("Write the last run's presses (B0..B2) with their times, its world, profile and seed into a "
                          "new scenario file, with an expectation for the state it ended in"));
    connect(record, &QAction::triggered, this, [this] {
        const QString folder = m_workspace->isOpen() ? m_workspace->folder()
                               : !chartPath().isEmpty() ? QFileInfo(chartPath()).absolutePath()
                                                        : QDir::homePath();
        QString path = m_chooseSaveFile(tr("Record scenario"), QDir(folder).filePath(QStringLiteral("recorded.scenario.json")),
                                        tr("Scenario files (*.scenario.json)"));
        if (path.isEmpty())
            return;
        if (!path.endsWith(QLatin1String(".scenario.json"))) {
            if (path.endsWith(QLatin1String(".json")))
                path.chop(5);
            path += QStringLiteral(".scenario.json");
        }
        recordScenario(path);
    });
    if (auto *runMenu = qobject_cast<QMenu *>(m_runAction->parent()))
        runMenu->insertAction(m_gradeAction, record);
    else
        addAction(record);
    connect(m_tests, &TestsPanel::runAllRequested, this, [this] { runTests(); });
    connect(m_tests, &TestsPanel::runRequested, this, [this](const QString &path) { runTests({path}); });
    connect(m_tests, &TestsPanel::reloadRequested, this, &MainWindow::reloadTests);
    connect(m_tests, &TestsPanel::failureActivated, this, &MainWindow::openTestFailure);
    // Coverage of a normal run: when it ends or pauses, the chart shows what it reached.
    connect(m_run, &RunController::phaseChanged, this, [this](RunController::Phase phase) {
        if (phase == RunController::Phase::Ended || phase == RunController::Phase::Paused)
            coverageOfLastRun();
    });
    // The list is read again whenever the dock comes into view (and when a workspace opens).
    connect(dock, &QDockWidget::visibilityChanged, this, [this](bool visible) {
        if (visible)
            reloadTests();
    });
    reloadTests();
}

// ---- listing ----

void MainWindow::reloadTests()
{
    if (m_testing)
        return;
    TestSession &session = *m_testSession;
    std::vector<TestSession::File> files;
    QStringList folders;
    if (m_workspace->isOpen())
        folders << m_workspace->folder();
    if (m_chart && !chartPath().isEmpty())
        folders << QFileInfo(chartPath()).absolutePath();
    QSet<QString> seen;
    for (const QString &folder : folders) {
        for (const QString &sub : {QString(), QStringLiteral("scenarios"), QStringLiteral("tests")}) {
            const QDir dir(sub.isEmpty() ? folder : QDir(folder).filePath(sub));
            for (const QFileInfo &fi : dir.entryInfoList({QStringLiteral("*.scenario.json")}, QDir::Files, QDir::Name)) {
                const QString path = fi.absoluteFilePath();
                if (seen.contains(path))
                    continue;
                seen.insert(path);
                files.push_back({path, false, {}, {}, {}});
            }
        }
    }
    // The bundled examples for the controller in front (template.c / template.scxml: template-*).
    QString stem = chartTabIsCurrent() && !chartPath().isEmpty() ? QFileInfo(chartPath()).completeBaseName()
                   : m_workspace->isOpen()                        ? QFileInfo(m_workspace->controllerPath()).completeBaseName()
                                                                  : QString();
    stem.replace(QLatin1Char('_'), QLatin1Char('-'));
    const auto bundled = ks::sim::bundledTestScenarios();
    auto matching = [&](const QString &prefix) {
        std::vector<TestSession::File> out;
        for (const auto &e : bundled)
            if (!prefix.isEmpty() && qs(e.name).startsWith(prefix + QLatin1Char('-')))
                out.push_back({QFileInfo(qs(e.path)).absoluteFilePath(), true, {}, {}, {}});
        return out;
    };
    auto extra = matching(stem);
    if (extra.empty())
        extra = matching(QStringLiteral("template"));
    files.insert(files.end(), extra.begin(), extra.end());

    QList<TestFileRow> rows;
    for (auto &f : files) {
        ks::sim::Diagnostics d;
        f.scenario = ks::sim::loadTestScenario(f.path.toStdString(), d);
        if (!f.scenario)
            f.error = formatDiagnostics(d);
        if (TestSession::File *old = session.find(f.path); old && old->result && f.scenario)
            f.result = old->result;   // a reload keeps the last verdicts until the next run
        TestFileRow row;
        row.path = f.path;
        row.name = QFileInfo(f.path).fileName().remove(QStringLiteral(".scenario.json"));
        row.bundled = f.bundled;
        if (f.scenario) {
            row.title = qs(f.scenario->title);
            for (size_t i = 0; i < f.scenario->steps.size(); ++i) {
                const auto &s = f.scenario->steps[i];
                if (s.kind == ks::sim::StepKind::Expect)
                    row.expectations.push_back({int(i), qs(s.id), qs(ks::sim::describeStep(s)), s.line, {}, {}, -1.0, {}, {}});
            }
        } else {
            row.status = TestFileRow::Status::Error;
            row.error = f.error;
            row.summary = tr("the file cannot be read");
        }
        rows.push_back(row);
    }
    session.files = std::move(files);
    m_tests->setFiles(rows);
    if (std::any_of(session.files.begin(), session.files.end(), [](const auto &f) { return f.result.has_value(); }))
        onTestsFinished();   // the verdicts kept over the reload
}

// ---- running ----

void MainWindow::runTests(const QStringList &paths)
{
    if (m_testing)
        return;
    reloadTests();   // files edited since the last listing are read again
    TestSession &session = *m_testSession;
    std::vector<TestJob> jobs;
    for (auto &f : session.files) {
        if (!paths.isEmpty() && !paths.contains(f.path))
            continue;
        if (f.scenario)
            jobs.push_back({f.path, *f.scenario});
    }
    if (jobs.empty()) {
        m_tests->setNotice(session.files.empty() ? tr("There are no scenario files to run.")
                                                 : tr("No scenario file to run could be read; the list says why."));
        return;
    }
    // The controller: the chart in front (its C generated per profile) or the workspace's .c, saved.
    std::map<KsProfile, std::string> cPaths;
    const bool chart = chartTabIsCurrent();
    if (chart) {
        if (!saveChart())
            return;
        session.generated = std::make_unique<QTemporaryDir>();
        for (const TestJob &job : jobs) {
            const KsProfile profile = job.scenario.profile;
            if (cPaths.count(profile))
                continue;
            const QString dir = session.generated->filePath(QLatin1String(ks::sim::profileName(profile)));
            QDir().mkpath(dir);
            const QString out = QDir(dir).filePath(QStringLiteral("kobukiNavigationStatechart.c"));
            std::string error;
            if (!ks::codegen::chartToC(chartPath().toStdString(), out.toStdString(), &error, periodMs(profile))) {
                m_tests->setNotice(tr("The statechart has errors; no test was run:\n%1").arg(qs(error)));
                return;
            }
            cPaths[profile] = out.toStdString();
        }
    } else {
        const QString source = savedControllerSource(tr("Run tests"), 0);
        if (source.isEmpty())
            return;
        for (const TestJob &job : jobs)
            cPaths[job.scenario.profile] = source.toStdString();
    }
    session.chart = chart;
    m_testing = true;
    m_tests->setRunAvailable(false, tr("The tests are running ..."));
    for (const TestJob &job : jobs) {
        for (TestFileRow row : m_tests->files()) {
            if (row.path != job.path)
                continue;
            row.status = TestFileRow::Status::Running;
            row.summary.clear();
            for (auto &e : row.expectations)
                e.status = TestExpectationRow::Status::NotRun;
            m_tests->setFile(row);
        }
    }
    m_tests->setNotice(tr("Running %n scenario(s) in the isolated worker ...", nullptr, int(jobs.size())));
    statusBar()->showMessage(m_tests->notice());
    auto *watcher = new QFutureWatcher<TestBatch>(this);
    connect(watcher, &QFutureWatcher<TestBatch>::finished, this, [this, watcher] {
        TestBatch batch = watcher->result();
        watcher->deleteLater();
        m_testing = false;
        m_tests->setRunAvailable(true);
        TestSession &s = *m_testSession;
        int passed = 0, failed = 0, errors = 0;   // of this run (other files keep their last verdicts)
        for (auto &one : batch.results) {
            if (!one.error.isEmpty())
                ++errors;
            else if (one.result) {
                passed += one.result->passed;
                failed += one.result->failed + one.result->skipped;
            }
            TestSession::File *f = s.find(one.path);
            if (!f)
                continue;
            f->result = std::move(one.result);
            f->error = one.error;
        }
        s.coverage = batch.coverage;
        s.chartModel = batch.chart;
        s.coverageOf = batch.results.size() == 1 ? QFileInfo(batch.results.front().path).fileName() : tr("the tests");
        onTestsFinished();
        const QString text = tr("%1 expectation(s) held, %2 failed or not checked, %3 file(s) could not run "
                                "(%n scenario(s) run).", nullptr, int(batch.results.size()))
                                 .arg(passed)
                                 .arg(failed)
                                 .arg(errors);
        m_tests->setNotice(text + (failed ? QStringLiteral(" ") + tr("Double-click a failure to open its moment.")
                                          : QString()));
        statusBar()->showMessage(text);
        emit testsFinished(passed, failed, errors);
    });
    watcher->setFuture(QtConcurrent::run([jobs, cPaths, chart] { return runTestBatch(jobs, cPaths, chart); }));
}

// ---- showing the results ----

void MainWindow::onTestsFinished()
{
    TestSession &session = *m_testSession;
    for (const auto &f : session.files) {
        TestFileRow row;
        for (const TestFileRow &r : m_tests->files())
            if (r.path == f.path)
                row = r;
        if (row.path.isEmpty() || !f.scenario)
            continue;
        if (!f.error.isEmpty()) {
            row.status = TestFileRow::Status::Error;
            row.error = f.error;
            row.summary = tr("could not run");
            m_tests->setFile(row);
            continue;
        }
        row.error.clear();
        if (!f.result) {
            if (row.status == TestFileRow::Status::Running)
                row.status = TestFileRow::Status::NotRun;
            m_tests->setFile(row);
            continue;
        }
        const ks::sim::TestRunResult &res = *f.result;
        for (auto &e : row.expectations) {
            if (e.step < 0 || size_t(e.step) >= res.steps.size())
                continue;
            const ks::sim::StepOutcome &o = res.steps[size_t(e.step)];
            e.status = o.status == ks::sim::StepStatus::Passed   ? TestExpectationRow::Status::Passed
                       : o.status == ks::sim::StepStatus::Failed ? TestExpectationRow::Status::Failed
                                                                 : TestExpectationRow::Status::Skipped;
            e.message = qs(o.message);
            e.failTime_s = o.status == ks::sim::StepStatus::Failed ? o.failTime_s : -1.0;
            e.state = qs(o.state);
            QStringList values;
            for (const auto &b : o.values)
                values << qs(b.name + " = " + b.value);
            e.values = values.join(QStringLiteral(", "));
        }
        row.status = res.ok() ? TestFileRow::Status::Passed : TestFileRow::Status::Failed;
        row.summary = tr("%1 of %2 held (%3 profile, seed %4, %5 s simulated)")
                          .arg(res.passed)
                          .arg(f.scenario->expectations())
                          .arg(QLatin1String(ks::sim::profileName(f.scenario->profile)))
                          .arg(res.seed)
                          .arg(res.outcome.endTime_s, 0, 'f', 1);
        if (res.outcome.end != ks::sim::RunEnd::Completed)
            row.summary += QStringLiteral("; ") + qs(res.outcome.message);
        m_tests->setFile(row);
    }
    updateChartCoverage();
}

// ---- opening a failure ----

bool MainWindow::openTestFailure(const QString &path, int step)
{
    TestSession::File *f = m_testing ? nullptr : m_testSession->find(path);
    const ks::sim::StepOutcome *o = nullptr;
    if (f && f->scenario && f->result && step >= 0 && size_t(step) < f->result->steps.size())
        o = &f->result->steps[size_t(step)];
    if (!o || o->status != ks::sim::StepStatus::Failed || o->failTime_s < 0) {
        m_console->appendLine(m_testing ? tr("Wait for the tests to finish, then open a failure.")
                                        : tr("Run the tests first: then double-click a failed expectation."),
                              ConsolePanel::Kind::Event);
        return false;
    }
    const ks::sim::TestScenario &scenario = *f->scenario;
    const ks::sim::TestRunResult &result = *f->result;
    const ks::sim::TestStep &s = scenario.steps[size_t(step)];
    // The controller as tested: the chart's C generated for the scenario's profile, or the .c.
    QString source;
    if (m_testSession->chart) {
        if (!m_chart || chartPath().isEmpty()) {
            m_console->appendLine(tr("The statechart that was tested is no longer open."), ConsolePanel::Kind::Error);
            return false;
        }
        source = generateChartC(periodMs(scenario.profile));
    } else if (m_workspace->isOpen()) {
        if (m_editor->isModified() && !save())
            return false;
        source = m_workspace->controllerPath();
    }
    if (source.isEmpty())
        return false;
    setWorldEditMode(false);
    const QString world = qs(scenario.world);
    const bool named = !world.contains(QLatin1Char('/')) && !world.endsWith(QLatin1String(".json"));
    if (!(named ? selectWorld(world) : openWorldFile(qs(result.spec.worldPath))))
        return false;
    selectProfile(QLatin1String(ks::sim::profileName(scenario.profile)));
    m_seedBox->setValue(int(std::min<quint64>(result.seed, quint64(m_seedBox->maximum()))));
    const QString name = QFileInfo(path).fileName().remove(QStringLiteral(".scenario.json"));
    const QString reason = tr("%1: step '%2' (%3) failed at t = %4 s in state %5: %6")
                               .arg(name, qs(s.id), qs(ks::sim::describeStep(s)))
                               .arg(o->failTime_s, 0, 'f', 2)
                               .arg(qs(o->state), qs(o->message));
    m_tests->setNotice(tr("Reproducing %1 (seed %2, %3 profile) up to t = %4 s ...")
                           .arg(name)
                           .arg(result.seed)
                           .arg(QLatin1String(ks::sim::profileName(scenario.profile)))
                           .arg(o->failTime_s, 0, 'f', 2));
    statusBar()->showMessage(m_tests->notice());
    const double at = o->failTime_s;
    runToMoment(source, result.spec.config, at, reason, [this, reason] { m_tests->setNotice(reason); },
                [this, at, name](double reached) {
                    const QString text = tr("The reproduced run ended at t = %1 s, before %2's failing moment (%3 s): "
                                            "the controller or the world changed since the test run.")
                                             .arg(reached, 0, 'f', 2)
                                             .arg(name)
                                             .arg(at, 0, 'f', 2);
                    m_console->appendLine(text, ConsolePanel::Kind::Error);
                    m_tests->setNotice(text);
                    statusBar()->showMessage(text);
                });
    return true;
}

// ---- coverage on the chart ----

void MainWindow::coverageOfLastRun()
{
    const auto &build = m_run->lastBuild();
    const QString generated = generatedChartCPath();
    if (m_testing || m_run->isReplay() || !build.ok || generated.isEmpty() ||
        QFileInfo(qs(build.sourcePath)).absoluteFilePath() != QFileInfo(generated).absoluteFilePath())
        return;   // only a run of the open chart's generated C says something about the chart
    TestSession &session = *m_testSession;
    const std::string cPath = generated.toStdString();
    session.coverage = {};
    session.coverage.stateNames = ks::sim::debug::stateNamesOfFile(cPath);
    session.coverage.initialState = ks::sim::initialStateOf(cPath, session.coverage.stateNames);
    session.coverage.add(m_run->rows());
    session.chartModel = ks::sim::chartModelOfGeneratedC(cPath, session.coverage.stateNames);
    session.coverageOf = tr("the last run");
    updateChartCoverage();
}

void MainWindow::setCoverageShown(bool on)
{
    if (m_coverageAction && m_coverageAction->isChecked() != on)
        m_coverageAction->setChecked(on);   // toggled() calls back here
    else
        updateChartCoverage();
}

void MainWindow::updateChartCoverage()
{
    const TestSession &session = *m_testSession;
    const ks::sim::Coverage &c = session.coverage;
    const ks::sim::ChartModel *model = session.chartModel ? &*session.chartModel : nullptr;
    // The panel's line: states, and for a chart its superstates and transitions.
    QString text;
    if (m_chart && c.statesDeclared() == 0)
        m_chart->scene()->setUncovered({});
    if (c.statesDeclared() > 0) {
        QStringList never;
        for (const auto &n : c.neverEntered())
            never << qs(n);
        size_t entered = c.statesEntered(), declared = c.statesDeclared();
        QSet<QString> dim(never.begin(), never.end());
        if (model) {
            for (const auto &sup : model->superstates) {
                const bool in = std::any_of(sup.leaves.begin(), sup.leaves.end(),
                                            [&](int32_t id) { return c.entered.count(id) > 0; });
                ++declared;
                entered += in;
                if (!in) {
                    never << qs(sup.name);
                    dim.insert(qs(sup.name));
                }
            }
        }
        text = tr("Coverage of %1: states entered %2 of %3").arg(session.coverageOf).arg(entered).arg(declared);
        if (!never.isEmpty())
            text += tr(" (never: %1)").arg(never.join(QStringLiteral(", ")));
        QStringList untaken;
        if (model) {
            const ks::sim::TransitionCoverage t = ks::sim::transitionCoverage(c, *model);
            for (size_t i = 0; i < t.taken.size(); ++i)
                if (!t.taken[i])
                    untaken << qs(model->transitions[i].id);
            text += tr("; chart transitions taken %1 of %2").arg(t.takenCount()).arg(model->transitions.size());
            if (!untaken.isEmpty())
                text += tr(" (never: %1)").arg(untaken.join(QStringLiteral(", ")));
            text += QStringLiteral(". ") + tr("On the chart: dimmed = never entered, thin dashed = never taken.");
        } else {
            text += QStringLiteral(".");
        }
        // Chart ids: states by their name (the generated C's enum), transitions by their id.
        QSet<QString> ids;
        if (m_chart && model) {
            const auto &chart = m_chart->document()->chart();
            for (const auto &n : chart.nodes)
                if (n.kind == ks::editor::NodeKind::State && dim.contains(n.name))
                    ids.insert(n.id);
            for (const QString &t : untaken)
                if (chart.transition(t))
                    ids.insert(t);
        }
        const bool shown = !m_coverageAction || m_coverageAction->isChecked();
        if (m_chart)
            m_chart->scene()->setUncovered(shown ? ids : QSet<QString>());
    }
    m_tests->setCoverage(text);
}

// ---- recording a scenario from a run ----

namespace {

/** A JSON string literal. */
QString jsonText(const QString &s)
{
    QString out = QStringLiteral("\"");
    for (const QChar c : s) {
        if (c == QLatin1Char('"') || c == QLatin1Char('\\'))
            out += QLatin1Char('\\') + QString(c);
        else if (c.unicode() < 0x20)
            out += QStringLiteral("\\u%1").arg(int(c.unicode()), 4, 16, QLatin1Char('0'));
        else
            out += c;
    }
    return out + QLatin1Char('"');
}

} // namespace

bool MainWindow::recordScenario(const QString &path)
{
    const auto &rows = m_run->rows();
    const auto phase = m_run->phase();
    if (rows.empty() || m_run->isReplay() || phase == RunController::Phase::Building ||
        phase == RunController::Phase::Idle) {
        m_warn(tr("Record scenario"), tr("Run the controller first (F5), press its buttons, then record the run."));
        return false;
    }
    if (m_worldDoc->isModified()) {
        m_warn(tr("Record scenario"), tr("The world has unsaved edits: save it (Save world as...) so the scenario can "
                                         "name it, then record."));
        return false;
    }
    const QFileInfo target(path);
    if (!target.fileName().endsWith(QLatin1String(".scenario.json"))) {
        m_warn(tr("Record scenario"), tr("A scenario file's name ends in .scenario.json (the Tests panel lists those): %1")
                                         .arg(QDir::toNativeSeparators(path)));
        return false;
    }
    if (target.exists() && !m_ask(tr("Record scenario"), tr("%1 exists. Replace it with the recorded scenario?")
                                                           .arg(QDir::toNativeSeparators(path))))
        return false;
    const ks::sim::SimConfig &config = m_run->runSpec().config;
    const double period = ks::sim::controlPeriod(config.profile);
    // The presses as the controller saw them (each row holds the packet of its call): down from
    // half a period before the first call that saw it, up half a period before the first that did
    // not - scripted presses are read with each sensor packet, so the same calls see them.
    auto ms = [](double s) { return qint64(std::llround(s * 1000.0)); };
    auto isDown = [](const ks::sim::TraceRow &r, int b) {
        return b == 0 ? bool(r.sensors.buttons.B0) : b == 1 ? bool(r.sensors.buttons.B1) : bool(r.sensors.buttons.B2);
    };
    struct Press {
        qint64 at_ms, hold_ms;   // hold < 0: still down at the end
        int button;
    };
    std::vector<Press> pressList;
    for (int b = 0; b < 3; ++b) {
        qint64 start = -1;
        for (const auto &r : rows) {
            const bool down = isDown(r, b);
            if (down && start < 0)
                start = ms(r.t_s - period / 2.0);
            else if (!down && start >= 0) {
                pressList.push_back({start, ms(r.t_s - period / 2.0) - start, b});
                start = -1;
            }
        }
        if (start >= 0)
            pressList.push_back({start, -1, b});
    }
    std::sort(pressList.begin(), pressList.end(), [](const Press &a, const Press &b) { return a.at_ms < b.at_ms; });
    QStringList steps;
    int presses = 0;
    for (const Press &p : pressList) {
        QString step = QStringLiteral("    {\"id\": \"press-%1\", \"press\": \"B%2\", \"at_ms\": %3")
                           .arg(++presses)
                           .arg(p.button)
                           .arg(std::max<qint64>(0, p.at_ms));
        if (p.hold_ms >= 0)
            step += QStringLiteral(", \"hold_ms\": %1").arg(p.hold_ms);
        steps << step + QStringLiteral("}");
    }
    // The skeleton to edit: the state the run ended in, on its last tick.
    const auto names = ks::sim::debug::stateNamesOfFile(m_run->lastBuild().sourcePath);
    const auto &last = rows.back();
    const qint64 lastMs = ms(last.t_s);
    const qint64 periodMs = ms(period);
    if (last.state >= 0 && size_t(last.state) < names.size())
        steps << QStringLiteral("    {\"id\": \"final-state\", \"at_ms\": %1, \"expect\": %2, \"within_ms\": %3}")
                     .arg(std::max<qint64>(0, lastMs - periodMs))
                     .arg(jsonText(QStringLiteral("state == ") + QString::fromStdString(names[size_t(last.state)])))
                     .arg(periodMs * 2);
    // The world: a bundled name, or the file relative to the scenario.
    QString world = m_worldKey;
    if (QFileInfo(world).isAbsolute())
        world = target.absoluteDir().relativeFilePath(world);
    const QString name = target.fileName().remove(QStringLiteral(".scenario.json"));
    QString text;
    text += QStringLiteral("{\n  \"format\": \"kobuki-studio-scenario\",\n  \"version\": 1,\n");
    text += QStringLiteral("  \"name\": %1,\n").arg(jsonText(name));
    text += QStringLiteral("  \"title\": %1,\n")
                .arg(jsonText(tr("Recorded from a run of %1 s: %n press(es); edit the expectations", nullptr, presses)
                                  .arg(last.t_s, 0, 'f', 2)));
    text += QStringLiteral("  \"world\": %1,\n").arg(jsonText(world));
    text += QStringLiteral("  \"profile\": \"%1\",\n").arg(QLatin1String(ks::sim::profileName(config.profile)));
    text += QStringLiteral("  \"duration_s\": %1,\n").arg(double(lastMs + periodMs / 2) / 1000.0, 0, 'f', 3);
    text += QStringLiteral("  \"seed\": %1,\n").arg(config.seed);
    text += QStringLiteral("  \"noise\": %1,\n").arg(config.noise ? QStringLiteral("true") : QStringLiteral("false"));
    text += QStringLiteral("  \"steps\": [\n") + steps.join(QStringLiteral(",\n")) + QStringLiteral("\n  ]\n}\n");
    QSaveFile file(path);   // atomic: the old file stays whole until the new one is complete
    if (!file.open(QIODevice::WriteOnly) || file.write(text.toUtf8()) < 0 || !file.commit()) {
        m_warn(tr("Record scenario"), tr("Could not write %1: %2").arg(QDir::toNativeSeparators(path), file.errorString()));
        return false;
    }
    m_console->appendLine(tr("Recorded the run (%n press(es), %1 s) into %2", nullptr, presses)
                              .arg(last.t_s, 0, 'f', 2)
                              .arg(QDir::toNativeSeparators(path)),
                          ConsolePanel::Kind::Event);
    reloadTests();
    return true;
}

} // namespace ks::app
