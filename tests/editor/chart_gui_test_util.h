// chart_gui_test_util.h - the offscreen QApplication and the bundled charts for the chart widget tests.
#pragma once

#include <QApplication>
#include <QString>

namespace ks::editor::test {

/** The test's QApplication (offscreen), made on first use. */
inline QApplication *app()
{
    static int argc = 1;
    static char arg0[] = "ks_chart_test";
    static char *argv[] = {arg0, nullptr};
    if (!qApp) {
        qputenv("QT_QPA_PLATFORM", "offscreen");
        new QApplication(argc, argv);
    }
    return qobject_cast<QApplication *>(qApp);
}

/** A chart of resources/charts/. */
inline QString chartPath(const char *name)
{
    return QStringLiteral(KS_TEST_SOURCE_DIR "/resources/charts/") + QLatin1String(name);
}

} // namespace ks::editor::test
