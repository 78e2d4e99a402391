/* robot_runtime.c - kobuki-robot: serial I/O, the controller loop every period, safe shutdown. */
#include "robot_runtime.h"

#include <errno.h>
#include <poll.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

/* No <termios.h> here: it defines B0, the name of the course's Play button field. */
#include "ks/codec.h"
#include "ks/kobuki.h"
#include "myrio_hooks.h"

#define KS_ROBOT_FAULT_LOG_INTERVAL_MS 2000

static const char g_help[] =
    "Usage: kobuki-robot [--serial PATH] [--period-ms N] [--verbose] [--help]\n"
    "\n"
    "Runs a Kobuki controller (KobukiNavigationStatechart) on the myRIO: reads the Kobuki's\n"
    "feedback from the serial port, calls the controller every control period with the course's\n"
    "inputs (robot profile: odometer netDistance, netAngle wrapped to [-180, 180)), and sends the\n"
    "drive command every period (keep-alive). Faults of the controller (outputs not written,\n"
    "speeds beyond 700 mm/s) stop the wheels and are logged; the program keeps running.\n"
    "\n"
    "Options:\n"
    "  --serial PATH    serial device of the Kobuki (default " KS_ROBOT_DEFAULT_SERIAL ", the UART\n"
    "                   NI-VISA calls ASRL2::INSTR, which the course uses); 115200 8N1 raw\n"
    "  --period-ms N    control period in ms, 10..1000 (default 80, as the course's loop)\n"
    "  --verbose        log one line per control period (inputs, outputs, command)\n"
    "  --help           show this text\n"
    "\n"
    "It stops on SIGINT, SIGTERM or SIGHUP, on a serial error, or when no valid feedback\n"
    "packet arrived for more than 0.5 s; in every case it first sends a zero-speed command.\n"
    "\n"
    "Exit codes: 0 stopped by a signal, 2 bad command line, 3 serial device cannot be opened,\n"
    "4 serial error while running, 5 feedback timeout, 6 myRIO hardware hooks failed.\n";

static volatile sig_atomic_t g_signal = 0;

static void on_signal(int sig)
{
    g_signal = sig;
}

static int64_t now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000 + ts.tv_nsec / 1000000;
}

const char *ks_robot_help_text(void)
{
    return g_help;
}

int ks_robot_parse_args(int argc, char **argv, KsRobotOptions *opt, char *err, size_t err_cap)
{
    int i;
    opt->serial_path = KS_ROBOT_DEFAULT_SERIAL;
    opt->period_ms = KS_ROBOT_PERIOD_MS;
    opt->verbose = 0;
    opt->help = 0;
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            opt->help = 1;
        } else if (strcmp(a, "--verbose") == 0 || strcmp(a, "-v") == 0) {
            opt->verbose = 1;
        } else if (strcmp(a, "--serial") == 0 || strncmp(a, "--serial=", 9) == 0) {
            const char *v = a[8] == '=' ? a + 9 : (i + 1 < argc ? argv[++i] : NULL);
            if (v == NULL || *v == '\0') {
                snprintf(err, err_cap, "--serial needs a device path, e.g. --serial /dev/ttyS1");
                return -1;
            }
            opt->serial_path = v;
        } else if (strcmp(a, "--period-ms") == 0 || strncmp(a, "--period-ms=", 12) == 0) {
            const char *v = a[11] == '=' ? a + 12 : (i + 1 < argc ? argv[++i] : NULL);
            char *end = NULL;
            long ms;
            if (v == NULL) {
                snprintf(err, err_cap, "--period-ms needs a number of milliseconds, e.g. --period-ms 80");
                return -1;
            }
            errno = 0;
            ms = strtol(v, &end, 10);
            if (errno != 0 || end == v || *end != '\0' || ms < 10 || ms > 1000) {
                snprintf(err, err_cap, "--period-ms '%s' is not a whole number from 10 to 1000", v);
                return -1;
            }
            opt->period_ms = (int)ms;
        } else {
            snprintf(err, err_cap, "unknown argument '%s'", a);
            return -1;
        }
    }
    return 0;
}

/* What the decoder callback keeps: the latest sensors and when they arrived. */
typedef struct KsRobotRx {
    KobukiSensors_t sensors;
    int have_packet;
    int64_t last_packet_ms;
    uint32_t packets;
} KsRobotRx;

static void on_frame(void *user, const uint8_t *payload, size_t len)
{
    KsRobotRx *rx = (KsRobotRx *)user;
    KsFeedback fb;
    if (!ks_feedback_parse(payload, len, &fb) || !(fb.present & KS_FB_BASIC))
        return;                     /* a valid packet carries the basic sensor data */
    ks_feedback_apply(&fb, &rx->sensors);
    rx->have_packet = 1;
    rx->last_packet_ms = now_ms();
    rx->packets++;
}

/* Rate-limited fault log: a new kind of fault at once, a repeated one at most every 2 s. */
typedef struct KsFaultLog {
    int64_t last_ms;
    uint32_t last_faults;
    uint32_t suppressed;
} KsFaultLog;

static void log_faults(KsFaultLog *log, int64_t t_ms, double t_s, const KsTickResult *res)
{
    if (res->faults == 0)
        return;
    if (res->faults == log->last_faults && t_ms - log->last_ms < KS_ROBOT_FAULT_LOG_INTERVAL_MS) {
        log->suppressed++;
        return;
    }
    printf("kobuki-robot: t=%.2f s: %s (left %d, right %d mm/s)", t_s,
           ks_fault_describe(res->faults), res->raw_left_mm_s, res->raw_right_mm_s);
    if (log->suppressed)
        printf(" [%u similar messages suppressed]", (unsigned)log->suppressed);
    printf("\n");
    log->last_ms = t_ms;
    log->last_faults = res->faults;
    log->suppressed = 0;
}

static int send_base_control(int fd, int16_t speed, int16_t radius)
{
    uint8_t frame[16];
    const size_t n = ks_encode_base_control(speed, radius, frame, sizeof(frame));
    return ks_serial_write_all(fd, frame, n, 200);
}

int ks_robot_run(const KsRobotOptions *opt, KsControllerFn controller)
{
    char err[256];
    char msg[320];
    uint8_t rbuf[512];
    struct sigaction sa;
    KsLoopConfig cfg;
    KsLoop loop;
    KsDecoder dec;
    KsRobotRx rx;
    KsFaultLog flog;
    KsBaseControl cmd;
    int64_t start;
    int64_t next_tick;
    int exit_code = KS_ROBOT_EXIT_STOPPED;
    int fd;

    fd = ks_serial_open(opt->serial_path, err, sizeof(err));
    if (fd < 0) {
        fprintf(stderr, "kobuki-robot: %s\n", err);
        return KS_ROBOT_EXIT_SERIAL_OPEN;
    }
    if (ks_myrio_hooks_open(err, sizeof(err)) != 0) {
        (void)send_base_control(fd, 0, 0);
        close(fd);
        fprintf(stderr, "kobuki-robot: %s\n", err);
        return KS_ROBOT_EXIT_HARDWARE;
    }

    memset(&sa, 0, sizeof(sa));
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;                /* no SA_RESTART: poll() returns EINTR at once */
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGHUP, &sa, NULL);
    signal(SIGPIPE, SIG_IGN);

    printf("kobuki-robot: serial %s at 115200 8N1, control period %d ms, %s\n", opt->serial_path,
           opt->period_ms, ks_myrio_hooks_name());

    ks_loop_config_default(&cfg, KS_PROFILE_ROBOT, false);
    ks_loop_init(&loop, &cfg, controller);
    ks_decoder_init(&dec);
    memset(&rx, 0, sizeof(rx));
    memset(&flog, 0, sizeof(flog));
    cmd.speed_mm_s = 0;
    cmd.radius_mm = 0;
    ks_myrio_leds_write(0);

    start = now_ms();
    rx.last_packet_ms = start;
    next_tick = start + opt->period_ms;
    for (;;) {
        int64_t now;
        int64_t wake;
        struct pollfd p;
        int r;
        if (g_signal) {
            snprintf(msg, sizeof(msg), "stopped by %s",
                     g_signal == SIGINT ? "SIGINT" : g_signal == SIGTERM ? "SIGTERM" : "SIGHUP");
            exit_code = KS_ROBOT_EXIT_STOPPED;
            break;
        }
        now = now_ms();
        if (now - rx.last_packet_ms > KS_ROBOT_FEEDBACK_TIMEOUT_MS) {
            if (rx.have_packet)
                snprintf(msg, sizeof(msg), "no valid feedback packet from the Kobuki on %s for more "
                         "than 0.5 s (cable unplugged or Kobuki switched off?)", opt->serial_path);
            else
                snprintf(msg, sizeof(msg), "no valid feedback packet from the Kobuki on %s within "
                         "0.5 s of start (is the Kobuki on, and is it wired to this UART?)",
                         opt->serial_path);
            exit_code = KS_ROBOT_EXIT_TIMEOUT;
            break;
        }
        if (now >= next_tick) {
            const double t_s = (double)(now - start) / 1000.0;
            if (rx.have_packet) {
                KsTickResult res;
                ks_loop_tick(&loop, &rx.sensors, ks_myrio_accel_read(), &res);
                cmd = res.command;
                log_faults(&flog, now, t_s, &res);
                if (opt->verbose)
                    printf("kobuki-robot: t=%.3f s netDistance=%ld netAngle=%ld B0=%d -> left %d "
                           "right %d mm/s, command speed %d radius %d\n", t_s,
                           (long)res.net_distance, (long)res.net_angle, rx.sensors.buttons.B0 ? 1 : 0,
                           res.left_mm_s, res.right_mm_s, cmd.speed_mm_s, cmd.radius_mm);
            }
            if (send_base_control(fd, cmd.speed_mm_s, cmd.radius_mm) != 0) {
                snprintf(msg, sizeof(msg), "cannot write to %s: %s", opt->serial_path,
                         strerror(errno));
                exit_code = KS_ROBOT_EXIT_SERIAL_IO;
                break;
            }
            next_tick += opt->period_ms;
            if (next_tick <= now)
                next_tick = now + opt->period_ms;   /* overrun: skip, do not burst */
            continue;
        }
        wake = next_tick;
        if (rx.last_packet_ms + KS_ROBOT_FEEDBACK_TIMEOUT_MS + 1 < wake)
            wake = rx.last_packet_ms + KS_ROBOT_FEEDBACK_TIMEOUT_MS + 1;
        p.fd = fd;
        p.events = POLLIN;
        p.revents = 0;
        r = poll(&p, 1, wake > now ? (int)(wake - now) : 0);
        if (r < 0) {
            if (errno == EINTR)
                continue;
            snprintf(msg, sizeof(msg), "poll on %s failed: %s", opt->serial_path, strerror(errno));
            exit_code = KS_ROBOT_EXIT_SERIAL_IO;
            break;
        }
        if (r > 0 && (p.revents & POLLIN)) {
            ssize_t n = read(fd, rbuf, sizeof(rbuf));
            if (n > 0) {
                ks_decoder_push(&dec, rbuf, (size_t)n, on_frame, &rx);
                continue;
            }
            if (n < 0 && (errno == EAGAIN || errno == EINTR))
                continue;
            snprintf(msg, sizeof(msg), "cannot read from %s: %s", opt->serial_path,
                     n < 0 ? strerror(errno) : "end of file");
            exit_code = KS_ROBOT_EXIT_SERIAL_IO;
            break;
        }
        if (r > 0 && (p.revents & (POLLERR | POLLHUP | POLLNVAL))) {
            snprintf(msg, sizeof(msg), "serial device %s hung up or failed", opt->serial_path);
            exit_code = KS_ROBOT_EXIT_SERIAL_IO;
            break;
        }
    }

    /* Whatever ended the loop: the wheels stop before we exit. */
    if (send_base_control(fd, 0, 0) == 0) {
        ks_serial_drain(fd);
        snprintf(err, sizeof(err), "sent a zero-speed command");
    } else {
        snprintf(err, sizeof(err), "could not send the zero-speed command (%s)", strerror(errno));
    }
    ks_myrio_leds_write(0);
    ks_myrio_hooks_close();
    close(fd);
    fprintf(exit_code == KS_ROBOT_EXIT_STOPPED ? stdout : stderr,
            "kobuki-robot: %s; %s; exiting with code %d\n", msg, err, exit_code);
    printf("kobuki-robot: %lu feedback packets, %lu checksum errors, %lu resyncs\n",
           (unsigned long)dec.stats.frames_ok, (unsigned long)dec.stats.checksum_errors,
           (unsigned long)dec.stats.resyncs);
    fflush(stdout);
    return exit_code;
}

int ks_robot_main(int argc, char **argv, KsControllerFn controller)
{
    KsRobotOptions opt;
    char err[256];
    setvbuf(stdout, NULL, _IOLBF, 0);
    if (ks_robot_parse_args(argc, argv, &opt, err, sizeof(err)) != 0) {
        fprintf(stderr, "kobuki-robot: %s (see kobuki-robot --help)\n", err);
        return KS_ROBOT_EXIT_USAGE;
    }
    if (opt.help) {
        fputs(g_help, stdout);
        return 0;
    }
    return ks_robot_run(&opt, controller);
}
