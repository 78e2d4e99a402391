// cli_deploy.cpp - 'deploy' (build, SSH upload/run/stop/log); built with KS_BUILD_DEPLOY. build-robot: cli_build_robot.cpp.
#include "cli.h"
#include "cli_args.h"
#include "cli_build_robot.h"
#include "cli_controller.h"

#include <QFileInfo>
#include <QTemporaryDir>

#include <csignal>
#include <cstdio>
#include <iostream>

#include "ks/deploy/deployer.h"
#include "ks/deploy/known_hosts.h"
#include "ks/deploy/robot_build.h"
#include "ks/deploy/ssh_keys.h"
#include "ks/sim/world.h"

namespace ks::app {
namespace {

using namespace ks::deploy;

volatile std::sig_atomic_t g_interrupted = 0;
void onInterrupt(int) { g_interrupted = 1; }

int usageError(const std::string &cmd, const std::string &msg)
{
    std::cerr << "kobuki-studio " << cmd << ": " << msg << '\n';
    return kExitUsage;
}

} // namespace

int cmdDeploy(const Args &args)
{
    ArgParser p("deploy");
    p.description(
        "Builds CONTROLLER for the myRIO, uploads it over SSH (SFTP), stops the instance started\n"
        "before and starts the new one in the background; its output is streamed here.\n"
        "  first time:   kobuki-studio deploy --generate-key --install-key   (asks the password once)\n"
        "  deploy:       kobuki-studio deploy my_controller.c --follow 10\n"
        "  stop:         kobuki-studio deploy --stop      (SIGTERM: the runtime zeroes the wheels)\n"
        "  e-stop:       kobuki-studio deploy --estop     (SIGKILL, then a zero-speed command)\n"
        "  robot log:    kobuki-studio deploy my_controller.c --log   (records every control period)\n"
        "                kobuki-studio deploy --fetch-log --to logs/  (downloads the newest log)\n"
        "                kobuki-studio replay logs/robot-....kslog my_controller.c\n"
        "An unknown host key is refused with its fingerprint until --accept-new-host-key; a changed\n"
        "one is always refused (see --forget-host-key).");
    p.positional("CONTROLLER", "the .c that defines KobukiNavigationStatechart() or a statechart "
                               "(.scxml; its generated C is built) (not needed for "
                               "--stop, --estop, --list-serial, key options, or with --binary)", 0, 1);
    p.value("--host", "HOST", "target address (default 172.22.11.2, the myRIO over USB)");
    p.value("--port", "PORT", "SSH port (default 22)");
    p.value("--user", "USER", "login (default admin)");
    p.value("--identity", "KEY", "private key file (default ~/.ssh/kobuki_studio_ed25519 or your "
                                 "usual keys, then the password)");
    p.value("--known-hosts", "FILE", "known_hosts file (default ~/.ssh/known_hosts)");
    p.value("--remote-dir", "DIR", "folder on the target (default ~/kobuki-studio, created if missing)");
    p.value("--run-prefix", "CMD", "command put before the program, e.g. \"qemu-arm -cpu cortex-a9\"");
    p.value("--serial", "PATH", "the Kobuki's serial device on the target (see --list-serial)");
    p.value("--binary", "FILE", "deploy this already built program instead of building CONTROLLER");
    p.value("--follow", "SECONDS", "stream the program's output this long after the start "
                                   "(default 3; -1 = until it exits or Ctrl-C)");
    p.value("--timeout", "SECONDS", "connect timeout (default 5)");
    p.flag("--stop", "stop the running program (SIGTERM; the runtime commands zero speed)");
    p.flag("--estop", "emergency stop: SIGKILL, then send zero speed with the program's --stop-only");
    p.flag("--log", "start the program with a robot log (--log logs/robot-<UTC time>.kslog in the "
                    "remote folder; docs/robot-log.md)");
    p.flag("--log-raw", "with --log: also record the raw serial bytes");
    p.flag("--fetch-log", "download the newest robot log of the target over SFTP (see --to)");
    p.value("--to", "DIR", "folder for --fetch-log (default: the current folder)");
    p.flag("--list-serial", "list the target's serial devices (/dev/ttyS*, ttyUSB*, ttyACM*)");
    p.flag("--accept-new-host-key", "trust the target's host key if none is recorded (prints it)");
    p.flag("--forget-host-key", "only when the target's key CHANGED (re-imaged myRIO): drop the old "
                                "entry; confirm the new one with --accept-new-host-key");
    p.flag("--generate-key", "create an ed25519 key pair at --identity (or the default) if missing");
    p.flag("--install-key", "add the --identity public key to the target's authorized_keys");
    p.value("--authorized-keys", "FILE", "remote authorized_keys for --install-key "
                                         "(default .ssh/authorized_keys)");
    p.flag("--allow-ssh-rsa", "accept old SHA-1 ssh-rsa host keys (weaker; very old images only)");
    addToolchainOptions(p);
    if (!p.parse(args))
        return usageError("deploy", p.error());
    if (p.helpRequested()) {
        std::cout << p.help();
        return kExitOk;
    }
    DeployOptions o;
    o.target.host = p.get("--host").value_or(kDefaultMyRioHost);
    long long port = 22;
    double timeout_s = 5, follow_s = 3;
    if (!p.getInt("--port", port) || !p.getDouble("--timeout", timeout_s) ||
        !p.getDouble("--follow", follow_s))
        return usageError("deploy", p.error());
    o.target.port = int(port);
    o.target.user = p.get("--user").value_or("admin");
    o.target.identityFile = p.get("--identity").value_or("");
    o.target.knownHostsFile = p.get("--known-hosts").value_or(defaultKnownHostsFile());
    o.target.connectTimeout_ms = int(timeout_s * 1000);
    o.target.allowSshRsa = p.has("--allow-ssh-rsa");
    if (auto d = p.get("--remote-dir")) {
        o.remoteDir = *d;
        o.createRemoteDir = false;   // a typed folder that is missing is reported, not made
    }
    o.runPrefix = p.get("--run-prefix").value_or("");
    o.robotLog = p.has("--log");
    o.robotLogRaw = p.has("--log-raw");
    if (o.robotLogRaw && !o.robotLog)
        return usageError("deploy", "--log-raw needs --log");
    if (p.has("--to") && !p.has("--fetch-log"))
        return usageError("deploy", "--to DIR goes with --fetch-log");
    o.serialDevice = p.get("--serial").value_or("");
    o.hostKeyPolicy = p.has("--accept-new-host-key") ? HostKeyPolicy::AcceptNew : HostKeyPolicy::Refuse;
    if (std::string bad = validateTarget(o.target); !bad.empty())
        return usageError("deploy", bad);

    if (p.has("--generate-key")) {
        std::string key = o.target.identityFile.empty() ? defaultIdentityFile() : o.target.identityFile;
        if (QFileInfo::exists(QString::fromStdString(key))) {
            std::cout << "using the existing key " << key << '\n';
        } else if (Status st = generateKeyPair(key, "kobuki-studio"); !st) {
            return usageError("deploy", st.describe());
        } else {
            std::cout << "generated " << key << " and " << key << ".pub\n";
        }
        o.target.identityFile = key;
        if (!p.has("--install-key") && p.positionals().empty())
            return kExitOk;
    }

    PromptSecretStore secrets(askOnTerminal, true);
    Deployer d(o, &secrets);
    d.setProgress([](DeployStep step, double fraction, const std::string &msg) {
        if (step == DeployStep::Upload && fraction < 1.0)
            return;
        std::fprintf(stderr, "[%s] %s\n", deployStepName(step), msg.c_str());
    });
    d.setLog([](const std::string &text) {
        std::fwrite(text.data(), 1, text.size(), stdout);
        std::fflush(stdout);
    });
    auto fail = [](const Status &st) {
        std::cerr << "kobuki-studio deploy: " << st.describe() << '\n';
        return kExitUsage;
    };

    if (p.has("--forget-host-key")) {
        SshSession probe(o.target);
        Status st = probe.connect(HostKeyPolicy::Refuse);
        if (st.kind != ErrorKind::HostKeyChanged) {
            std::cerr << "kobuki-studio deploy: not forgetting: the recorded key of " << o.target.host
                      << " has not changed ("
                      << (st.ok() ? "it matches" : st.kind == ErrorKind::HostKeyUnknown ? "none recorded" : st.message)
                      << ")\n";
            return kExitUsage;
        }
        int removed = 0;
        if (Status f = forgetHostKey(o.target.knownHostsFile, o.target.host, o.target.port, &removed); !f)
            return fail(f);
        std::cout << "forgot " << removed << " old key(s) of " << knownHostsPattern(o.target.host, o.target.port)
                  << " in " << o.target.knownHostsFile << " (backup: .old)\n"
                  << "the target now offers " << st.fingerprint << "\n";
        if (o.hostKeyPolicy != HostKeyPolicy::AcceptNew) {
            std::cout << "check it on the target, then run again with --accept-new-host-key\n";
            return kExitOk;
        }
    }
    if (Status st = d.open(); !st) {
        if (st.kind == ErrorKind::HostKeyUnknown)
            std::cerr << "kobuki-studio deploy: " << st.message << "\n  fingerprint: " << st.fingerprint
                      << "\n  if it matches the target's, run again with --accept-new-host-key\n";
        else
            fail(st);
        return kExitUsage;
    }
    if (o.hostKeyPolicy == HostKeyPolicy::AcceptNew && !d.session().fingerprint().empty())
        std::cerr << "[connect] host key " << d.session().fingerprint() << '\n';

    if (p.has("--install-key")) {
        std::string line;
        std::string key = o.target.identityFile.empty() ? defaultIdentityFile() : o.target.identityFile;
        if (Status st = readPublicKeyLine(key, line); !st)
            return fail(st);
        if (Status st = d.installPublicKey(line, p.get("--authorized-keys").value_or(".ssh/authorized_keys")); !st)
            return fail(st);
        std::cout << "installed " << key << ".pub on " << o.target.display() << ": next logins need no password\n";
        return kExitOk;
    }
    if (p.has("--list-serial")) {
        std::vector<std::string> devices;
        if (Status st = d.listSerialDevices(devices); !st)
            return fail(st);
        for (const auto &dev : devices)
            std::cout << dev << '\n';
        if (devices.empty())
            std::cout << "no serial devices on " << o.target.host << '\n';
        return kExitOk;
    }
    if (p.has("--fetch-log")) {
        std::string local;
        const std::string dir = p.get("--to").value_or(".");
        Status st = d.fetchLatestLog(dir, &local, [](uint64_t done, uint64_t total) {
            std::fprintf(stderr, "\r[fetch] %llu / %llu bytes", (unsigned long long)done, (unsigned long long)total);
        });
        std::fprintf(stderr, "\n");
        if (!st)
            return fail(st);
        std::cout << "fetched " << local << " (" << QFileInfo(QString::fromStdString(local)).size()
                  << " bytes)\nsummary: kobuki-studio replay " << local
                  << "\nreplay:  kobuki-studio replay " << local << " CONTROLLER.c\n";
        return kExitOk;
    }
    if (p.has("--stop") || p.has("--estop")) {
        Status st = p.has("--estop") ? d.emergencyStop() : d.stop();
        if (!st)
            return fail(st);
        std::cout << (p.has("--estop") ? "e-stop: program killed and zero speed sent\n"
                                       : "stopped: the runtime commanded zero speed\n");
        return kExitOk;
    }

    std::string binary = p.get("--binary").value_or("");
    QTemporaryDir buildDir;
    if (binary.empty()) {
        if (p.positionals().empty())
            return usageError("deploy", "missing CONTROLLER (or --binary FILE; see --help)");
        binary = (buildDir.path() + "/kobuki-robot").toStdString();
        ks::student_build::RobotProgramBuild r;
        std::fprintf(stderr, "[build] %s\n", p.positionals()[0].c_str());
        if (!buildRobotFromArgs(p, p.positionals()[0], binary, r))
            return kExitUsage;
        std::fprintf(stderr, "[build] %.2f s\n", r.elapsed_s);
    }
    if (Status st = d.deploy(binary); !st)
        return fail(st);
    const auto &tm = d.timings();
    std::fprintf(stderr, "[running] PID %d on %s, %.2f s after the click (connect %.2f, log in %.2f, "
                 "pre-flight %.2f, upload %.2f, start %.2f)\n",
                 d.remotePid(), o.target.host.c_str(), tm.total_s + tm.connect_s + tm.authenticate_s,
                 tm.connect_s, tm.authenticate_s, tm.preflight_s, tm.upload_s, tm.start_s);
    if (!d.remoteLogName().empty())
        std::fprintf(stderr, "[log] recording %s/%s; after the run: kobuki-studio deploy --fetch-log\n",
                     o.remoteDir.c_str(), d.remoteLogName().c_str());
    if (follow_s != 0) {
        g_interrupted = 0;
        auto old = std::signal(SIGINT, onInterrupt);
        Status st = d.followLog(follow_s, [] { return g_interrupted != 0; });
        std::signal(SIGINT, old);
        if (!st)
            return fail(st);
        bool running = false;
        d.isRunning(running);
        if (!running) {
            std::cerr << "[exited] the program ended on the target\n";
            return kExitOk;
        }
    }
    std::cerr << "[running] still running; stop it with: kobuki-studio deploy --stop --host "
              << o.target.host << (o.target.port != 22 ? " --port " + std::to_string(o.target.port) : "")
              << '\n';
    return kExitOk;
}

} // namespace ks::app
