// worker_test_util.h - helpers of the worker tests: the template, edited copies, builds (and TempFolder).
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "ks/sim/isolation/isolated_run.h"
#include "temp_folder.h"

namespace ks::sim::test {

namespace fs = std::filesystem;

inline const fs::path kSource = KS_TEST_SOURCE_DIR;
inline const fs::path kTemplate = kSource / "resources/controllers/template.c";

inline std::string readText(const fs::path &p)
{
    std::ifstream in(p);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

/** `text` with one occurrence of `from` replaced (the test fails if it is not there). */
inline std::string replaced(std::string text, const std::string &from, const std::string &to)
{
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << "the controller should contain '" << from << "'";
    if (at != std::string::npos)
        text.replace(at, from.size(), to);
    return text;
}

/** template.c with one text replaced (the test fails if the text is not there). */
inline std::string templateWith(const std::string &from, const std::string &to)
{
    return replaced(readText(kTemplate), from, to);
}

/** Compiles a controller; the test fails with the diagnostics if it does not build. */
inline ControllerBuild mustBuild(const fs::path &source)
{
    ControllerBuild b = buildController(source.string());
    std::string diags;
    for (const auto &d : b.diagnostics)
        diags += d.format() + "\n";
    EXPECT_TRUE(b.ok) << source << " should compile:\n" << diags << b.compilerOutput;
    return b;
}

} // namespace ks::sim::test
