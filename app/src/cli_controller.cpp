// cli_controller.cpp - accept a statechart wherever a controller .c is accepted (generate, then proceed).
#include "cli_controller.h"

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "ks/codegen/chart_to_c.h"

namespace fs = std::filesystem;

namespace ks::app {

ControllerSource::~ControllerSource()
{
    if (!m_tempDir.empty()) {
        std::error_code ec;
        fs::remove_all(m_tempDir, ec);
    }
}

bool ControllerSource::prepare(const std::string &path, KsProfile profile, std::string *error)
{
    m_cPath = path;
    if (!ks::codegen::isChartPath(path))
        return true;
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) {
        *error = path + ": error: no such statechart file";
        return false;
    }
    std::string pattern = (fs::temp_directory_path(ec) / "ks-chart-XXXXXX").string();
    if (!mkdtemp(pattern.data())) {
        *error = path + ": error: cannot create a temporary folder for the generated C";
        return false;
    }
    m_tempDir = pattern;
    const std::string out = (fs::path(pattern) / "kobukiNavigationStatechart.c").string();
    const int period = profile == KS_PROFILE_CYBERSIM ? 50 : 80;
    if (!ks::codegen::chartToC(path, out, error, period))
        return false;
    m_cPath = out;
    return true;
}

} // namespace ks::app
