// Benchmark: "one click -> program running" on a loopback sshd; prints each step's time (goal < 3 s).
// With an ARM kobuki-robot as argument it runs under qemu-arm against a virtual Kobuki and also
// reports when the robot program's first command arrived (the robot really runs).
#include <QElapsedTimer>
#include <QFile>

#include <algorithm>
#include <memory>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "ks/deploy/deployer.h"
#include "ks/deploy/robot_build.h"
#include "hil_helpers.h"
#include "loopback_target.h"

using namespace ks::deploy;

int main(int argc, char **argv)
{
    const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
    // The binary to upload: a real robot build when given, else 700 KB of a stand-in script.
    std::string binary = argc > 2 ? argv[2] : std::string();
    const bool arm = !binary.empty();
    QElapsedTimer t;
    t.start();
    const bool heavyRc = std::getenv("KS_BENCH_HEAVY_RC") != nullptr;
    ks::test::LoopbackSshd sshd(!heavyRc);
    if (!sshd.error().empty()) {
        std::fprintf(stderr, "bench_deploy: %s\n", sshd.error().c_str());
        return 1;
    }
    std::printf("loopback sshd up in %.3f s (port %d)%s\n", double(t.elapsed()) / 1000.0, sshd.port(),
                heavyRc ? ", remote commands source the account's ~/.bashrc" : "");
    if (binary.empty()) {
        binary = sshd.dir() + "/robot";
        QFile f(QString::fromStdString(binary));
        f.open(QIODevice::WriteOnly);
        QByteArray script = "#!/bin/sh\ntrap 'exit 0' TERM\nwhile true; do sleep 0.05; done\nexit 0\n";
        script += QByteArray(700 * 1024 - script.size(), '#');
        f.write(script);
    }
    DeployOptions o = ks::test::loopbackDeployOptions(sshd);
    std::printf("%-4s %8s %8s %8s %8s %8s %8s  (s, binary %lld KiB)\n", "run", "connect", "login",
                "preflt", "upload", "start", "total",
                (long long)(QFile(QString::fromStdString(binary)).size() / 1024));
    if (arm) {
        o.runPrefix = "qemu-arm -cpu cortex-a9";
        o.serialDevice = sshd.dir() + "/kobuki";
    }
    std::vector<double> totals, talking;
    for (int i = 0; i < runs; ++i) {
        std::unique_ptr<ks::test::VirtualKobukiThread> vk;
        if (arm) {
            ks::sim::VirtualKobukiConfig cfg;
            ks::sim::Diagnostics diags;
            cfg.world = *ks::sim::resolveWorld("empty", diags);
            cfg.linkPath = o.serialDevice;
            cfg.maxWait_s = 30;
            vk = std::make_unique<ks::test::VirtualKobukiThread>(cfg);
            if (std::string err = vk->start(); !err.empty()) {
                std::fprintf(stderr, "virtual Kobuki: %s\n", err.c_str());
                return 1;
            }
        }
        Deployer d(o);   // a fresh click: new session each time
        QElapsedTimer click;
        click.start();
        Status st = d.deploy(binary);
        const double total = double(click.nsecsElapsed()) * 1e-9;
        if (!st) {
            std::fprintf(stderr, "deploy failed: %s\n", st.describe().c_str());
            return 1;
        }
        const auto &tm = d.timings();
        std::printf("%-4d %8.3f %8.3f %8.3f %8.3f %8.3f %8.3f\n", i + 1, tm.connect_s,
                    tm.authenticate_s, tm.preflight_s, tm.upload_s, tm.start_s, total);
        totals.push_back(total);
        if (vk) {
            ks::test::waitFor([&] { return vk->vk.connected(); }, 20);
            const double first = double(click.nsecsElapsed()) * 1e-9;
            talking.push_back(first);
            std::printf("     first command from the robot on the virtual Kobuki: %.3f s after the click\n",
                        first);
        }
        QElapsedTimer s;
        s.start();
        d.stop();
        if (i == 0)
            std::printf("     stop: %.3f s\n", double(s.elapsed()) / 1000.0);
    }
    std::sort(totals.begin(), totals.end());
    std::printf("one click -> running: median %.3f s, max %.3f s over %d runs (goal < 3 s)\n",
                totals[totals.size() / 2], totals.back(), runs);
    if (!talking.empty()) {
        std::sort(talking.begin(), talking.end());
        std::printf("one click -> robot program talking to the Kobuki: median %.3f s, max %.3f s\n",
                    talking[talking.size() / 2], talking.back());
    }
    return 0;
}
