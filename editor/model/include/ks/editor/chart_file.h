// chart_file.h - the .scxml chart file: SCXML-compatible, deterministic, layout in its own ks:layout section.
#pragma once

#include "ks/editor/chart.h"
#include "ks/editor/chart_diagnostic.h"

#include <QByteArray>
#include <QString>

namespace ks::editor {

/** Version written into ks:format; files with a larger number are refused. */
inline constexpr int kChartFormatVersion = 1;
/** The namespace of every Kobuki Studio extension (attributes and elements). */
inline constexpr const char *kChartNamespace = "urn:kobuki-studio:statechart:1";
inline constexpr const char *kScxmlNamespace = "http://www.w3.org/2005/07/scxml";

/** Result of reading a chart file: ok == no errors (warnings may be present). */
struct ChartLoadResult {
    bool ok = false;
    Chart chart;
    Layout layout;
    ChartDiagnostics diagnostics;
};

/** Parses chart XML. fileName is only used in diagnostics. Never throws, never asserts. */
ChartLoadResult parseChart(const QByteArray &xml, const QString &fileName = QString());
/** Reads and parses a file (an unreadable file is one error diagnostic). */
ChartLoadResult loadChartFile(const QString &path);
/** Serialises deterministically: same chart and layout give the same bytes. */
QByteArray serializeChart(const Chart &chart, const Layout &layout);
/** Writes atomically (QSaveFile); false with *error set. */
bool saveChartFile(const QString &path, const Chart &chart, const Layout &layout,
                   QString *error = nullptr);

} // namespace ks::editor
