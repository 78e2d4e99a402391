// controller_fixture.cpp - compiles test controllers with the system C compiler, as students' code is.
#include "controller_fixture.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <unistd.h>

namespace ks::test {

namespace {

// One temp dir per test process, removed when the process exits.
struct TempDir {
    std::filesystem::path path;
    TempDir()
    {
        path = std::filesystem::temp_directory_path() /
               ("ks-test-debug-" + std::to_string(static_cast<long>(getpid())));
        std::filesystem::create_directories(path);
    }
    ~TempDir()
    {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
};

std::filesystem::path tempDir()
{
    static const TempDir dir;
    return dir.path;
}

} // namespace

std::string templateSourcePath() { return std::string(KS_TEST_SOURCE_DIR) + "/resources/controllers/template.c"; }

std::string buildModule(const std::string &sourcePath, const std::string &flags, std::string *log)
{
    // Same text and flags: reuse the earlier build (each load still gets fresh statics).
    static std::map<std::string, std::string> built;
    std::ifstream source(sourcePath);
    std::ostringstream content;
    content << source.rdbuf();
    const std::string key = flags + '\n' + content.str();
    if (auto it = built.find(key); it != built.end()) {
        *log = "(cached build of " + sourcePath + ")";
        return it->second;
    }
    static int counter = 0;
    const std::string out = (tempDir() / ("controller" + std::to_string(++counter) + ".so")).string();
    const char *cc = std::getenv("KS_CC");
    const std::string logPath = out + ".log";
    const std::string command = std::string(cc && *cc ? cc : "cc") + " -shared -fPIC -g " + flags +
                                " -I" + KS_TEST_SOURCE_DIR + "/nav/include -o " + out + " " + sourcePath +
                                " -lm > " + logPath + " 2>&1";
    const int rc = std::system(command.c_str());
    std::ifstream in(logPath);
    std::ostringstream text;
    text << in.rdbuf();
    *log = command + "\n" + text.str();
    if (rc != 0)
        return {};
    built[key] = out;
    return out;
}

std::string writeSource(const std::string &name, const std::string &text)
{
    const std::string path = (tempDir() / name).string();
    std::ofstream(path) << text;
    return path;
}

} // namespace ks::test
