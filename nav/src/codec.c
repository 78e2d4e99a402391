/* codec.c - Kobuki serial protocol: resynchronising frame decoder, sub-payload parsers, encoders. */
#include "ks/codec.h"

#include <string.h>

/* ---- little-endian helpers ---- */

static uint16_t rd_u16(const uint8_t *p)
{
    return (uint16_t)(p[0] | (p[1] << 8));
}

static int16_t rd_i16(const uint8_t *p)
{
    const uint16_t u = rd_u16(p);
    return (int16_t)(u >= 0x8000u ? (int32_t)u - 65536 : (int32_t)u);
}

static uint32_t rd_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

static void wr_u16(uint8_t *p, uint16_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)(v >> 8);
}

static uint8_t xor_bytes(const uint8_t *p, size_t n)
{
    uint8_t cs = 0;
    size_t i;
    for (i = 0; i < n; i++)
        cs ^= p[i];
    return cs;
}

/* ---- decoder ---- */

void ks_decoder_init(KsDecoder *dec)
{
    memset(dec, 0, sizeof(*dec));
}

int ks_payload_is_consistent(const uint8_t *payload, size_t len)
{
    size_t i = 0;
    while (i < len) {
        if (len - i < 2)
            return 0;                  /* an ID without its SIZE byte */
        if ((size_t)payload[i + 1] > len - i - 2)
            return 0;                  /* SIZE runs past LEN */
        i += 2u + payload[i + 1];
    }
    return 1;
}

/* Discards n bytes from the front of the buffer (n <= used); counts one resync per run of drops. */
static void decoder_drop(KsDecoder *dec, size_t n)
{
    if (!dec->dropping) {
        dec->dropping = 1;
        dec->stats.resyncs++;
    }
    dec->stats.bytes_dropped += (uint32_t)n;
    memmove(dec->buf, dec->buf + n, dec->used - n);
    dec->used -= n;
}

/* Rejects the candidate at buf[0]: skips to the next 0xAA after it (or drops everything). */
static void decoder_reject(KsDecoder *dec)
{
    const uint8_t *next = NULL;
    if (dec->used > 1)
        next = (const uint8_t *)memchr(dec->buf + 1, KS_FRAME_HEADER0, dec->used - 1);
    decoder_drop(dec, next ? (size_t)(next - dec->buf) : dec->used);
}

/* Consumes whole frames and garbage from buf; returns when more bytes are needed. */
static size_t decoder_scan(KsDecoder *dec, KsFrameHandler on_frame, void *user)
{
    size_t frames = 0;
    for (;;) {
        size_t len;
        size_t total;
        if (dec->used == 0)
            return frames;
        if (dec->buf[0] != KS_FRAME_HEADER0) {
            decoder_reject(dec);
            continue;
        }
        if (dec->used < 2)
            return frames;
        if (dec->buf[1] != KS_FRAME_HEADER1) {
            decoder_reject(dec);
            continue;
        }
        if (dec->used < 3)
            return frames;
        len = dec->buf[2];
        if (len == 0 || len > KS_FRAME_MAX_PAYLOAD) {
            dec->stats.bad_length++;
            decoder_reject(dec);
            continue;
        }
        total = len + KS_FRAME_OVERHEAD;
        if (dec->used < total)
            return frames;
        if (xor_bytes(dec->buf + 2, len + 1) != dec->buf[len + 3]) {
            dec->stats.checksum_errors++;
            decoder_reject(dec);
            continue;
        }
        if (!ks_payload_is_consistent(dec->buf + 3, len)) {
            dec->stats.malformed++;
            decoder_reject(dec);
            continue;
        }
        dec->stats.frames_ok++;
        dec->dropping = 0;
        frames++;
        if (on_frame)
            on_frame(user, dec->buf + 3, len);
        memmove(dec->buf, dec->buf + total, dec->used - total);
        dec->used -= total;
    }
}

size_t ks_decoder_push(KsDecoder *dec, const uint8_t *data, size_t len, KsFrameHandler on_frame,
                       void *user)
{
    size_t frames = 0;
    size_t off = 0;
    while (off < len) {
        /* scan() only waits for more bytes when the candidate is shorter than the buffer. */
        size_t space = sizeof(dec->buf) - dec->used;
        size_t n = len - off < space ? len - off : space;
        memcpy(dec->buf + dec->used, data + off, n);
        dec->used += n;
        off += n;
        frames += decoder_scan(dec, on_frame, user);
    }
    return frames;
}

/* ---- feedback ---- */

int ks_feedback_parse(const uint8_t *payload, size_t len, KsFeedback *fb)
{
    size_t i = 0;
    memset(fb, 0, sizeof(*fb));
    while (i < len) {
        uint8_t id;
        uint8_t size;
        const uint8_t *d;
        if (len - i < 2 || (size_t)payload[i + 1] > len - i - 2)
            return 0;
        id = payload[i];
        size = payload[i + 1];
        d = payload + i + 2;
        i += 2u + size;
        if (id == KS_FB_ID_BASIC && size == KS_FB_SIZE_BASIC) {
            fb->present |= KS_FB_BASIC;
            fb->basic.timestamp_ms = rd_u16(d + 0);
            fb->basic.bumper = d[2];
            fb->basic.wheel_drop = d[3];
            fb->basic.cliff = d[4];
            fb->basic.left_encoder = rd_u16(d + 5);
            fb->basic.right_encoder = rd_u16(d + 7);
            fb->basic.left_pwm = (int8_t)(d[9] >= 0x80u ? (int)d[9] - 256 : (int)d[9]);
            fb->basic.right_pwm = (int8_t)(d[10] >= 0x80u ? (int)d[10] - 256 : (int)d[10]);
            fb->basic.buttons = d[11];
            fb->basic.charger = d[12];
            fb->basic.battery_dv = d[13];
            fb->basic.over_current = d[14];
        } else if (id == KS_FB_ID_INERTIAL && size == KS_FB_SIZE_INERTIAL) {
            fb->present |= KS_FB_INERTIAL;
            fb->inertial.angle_cdeg = rd_i16(d + 0);
            fb->inertial.angle_rate_cdeg_s = rd_i16(d + 2);
            memcpy(fb->inertial.unused, d + 4, 3);
        } else if (id == KS_FB_ID_CLIFF && size == KS_FB_SIZE_CLIFF) {
            fb->present |= KS_FB_CLIFF;
            fb->cliff.right = rd_u16(d + 0);
            fb->cliff.centre = rd_u16(d + 2);
            fb->cliff.left = rd_u16(d + 4);
        } else if (id == KS_FB_ID_CURRENT && size == KS_FB_SIZE_CURRENT) {
            fb->present |= KS_FB_CURRENT;
            fb->current.left_10ma = d[0];
            fb->current.right_10ma = d[1];
        } else {
            fb->skipped++;             /* unknown ID, or a known ID with a SIZE we do not trust */
        }
    }
    return 1;
}

chargerState_t ks_charger_from_wire(uint8_t code)
{
    int adapter;
    switch (code) {
    case KS_CHARGER_WIRE_DISCHARGING: return DISCHARGING;
    case KS_CHARGER_WIRE_DOCKING_CHARGED: return DOCKING_CHARGED;
    case KS_CHARGER_WIRE_DOCKING_CHARGING: return DOCKING_CHARGING;
    case KS_CHARGER_WIRE_ADAPTER_CHARGED: return ADAPTER_CHARGED;
    case KS_CHARGER_WIRE_ADAPTER_CHARGING: return ADAPTER_CHARGING;
    default: break;
    }
    adapter = (code & 0x10u) != 0;
    if (code & 0x04u)
        return adapter ? ADAPTER_CHARGING : DOCKING_CHARGING;
    if (code & 0x02u)
        return adapter ? ADAPTER_CHARGED : DOCKING_CHARGED;
    return DISCHARGING;
}

uint8_t ks_charger_to_wire(chargerState_t state)
{
    switch (state) {
    case DOCKING_CHARGED: return KS_CHARGER_WIRE_DOCKING_CHARGED;
    case DOCKING_CHARGING: return KS_CHARGER_WIRE_DOCKING_CHARGING;
    case ADAPTER_CHARGED: return KS_CHARGER_WIRE_ADAPTER_CHARGED;
    case ADAPTER_CHARGING: return KS_CHARGER_WIRE_ADAPTER_CHARGING;
    case DISCHARGING:
    default: return KS_CHARGER_WIRE_DISCHARGING;
    }
}

void ks_feedback_apply(const KsFeedback *fb, KobukiSensors_t *s)
{
    if (fb->present & KS_FB_BASIC) {
        const uint8_t bump = fb->basic.bumper;
        const uint8_t drop = fb->basic.wheel_drop;
        const uint8_t cliff = fb->basic.cliff;
        s->TimeStamp = fb->basic.timestamp_ms;
        s->bumps_wheelDrops.bumpRight = (bump & KS_BUMPER_RIGHT) != 0;
        s->bumps_wheelDrops.bumpCenter = (bump & KS_BUMPER_CENTRE) != 0;
        s->bumps_wheelDrops.bumpLeft = (bump & KS_BUMPER_LEFT) != 0;
        s->bumps_wheelDrops.wheeldropRight = (drop & KS_WHEEL_DROP_RIGHT) != 0;
        s->bumps_wheelDrops.wheeldropLeft = (drop & KS_WHEEL_DROP_LEFT) != 0;
        s->cliffRight = (cliff & KS_CLIFF_RIGHT) != 0;
        s->cliffCenter = (cliff & KS_CLIFF_CENTRE) != 0;
        s->cliffLeft = (cliff & KS_CLIFF_LEFT) != 0;
        s->LeftWheelEncoder = fb->basic.left_encoder;
        s->RightWheelEncoder = fb->basic.right_encoder;
        s->LeftWheelPWM = fb->basic.left_pwm;
        s->RightWheelPWM = fb->basic.right_pwm;
        s->buttons.B0 = (fb->basic.buttons & KS_BUTTON_B0) != 0;
        s->buttons.B1 = (fb->basic.buttons & KS_BUTTON_B1) != 0;
        s->buttons.B2 = (fb->basic.buttons & KS_BUTTON_B2) != 0;
        s->chargingState = ks_charger_from_wire(fb->basic.charger);
        s->BatteryVoltage = fb->basic.battery_dv;
        s->LeftWheelOverCurrent = (fb->basic.over_current & KS_OVER_CURRENT_LEFT) != 0;
        s->RightWheelOverCurrent = (fb->basic.over_current & KS_OVER_CURRENT_RIGHT) != 0;
    }
    if (fb->present & KS_FB_INERTIAL) {
        s->Angle = fb->inertial.angle_cdeg;
        s->AngleRate = fb->inertial.angle_rate_cdeg_s;
    }
    if (fb->present & KS_FB_CLIFF) {
        s->cliffRightSignal = fb->cliff.right;
        s->cliffCenterSignal = fb->cliff.centre;
        s->cliffLeftSignal = fb->cliff.left;
    }
    if (fb->present & KS_FB_CURRENT) {
        s->LeftWheelCurrent = fb->current.left_10ma;
        s->RightWheelCurrent = fb->current.right_10ma;
    }
}

static uint8_t clamp_u8(int v)
{
    return (uint8_t)(v < 0 ? 0 : v > 255 ? 255 : v);
}

void ks_feedback_from_sensors(const KobukiSensors_t *s, KsFeedback *fb)
{
    memset(fb, 0, sizeof(*fb));
    fb->present = KS_FB_BASIC | KS_FB_INERTIAL | KS_FB_CLIFF | KS_FB_CURRENT;
    fb->basic.timestamp_ms = s->TimeStamp;
    fb->basic.bumper = (uint8_t)((s->bumps_wheelDrops.bumpRight ? KS_BUMPER_RIGHT : 0) |
                                 (s->bumps_wheelDrops.bumpCenter ? KS_BUMPER_CENTRE : 0) |
                                 (s->bumps_wheelDrops.bumpLeft ? KS_BUMPER_LEFT : 0));
    fb->basic.wheel_drop = (uint8_t)((s->bumps_wheelDrops.wheeldropRight ? KS_WHEEL_DROP_RIGHT : 0) |
                                     (s->bumps_wheelDrops.wheeldropLeft ? KS_WHEEL_DROP_LEFT : 0));
    fb->basic.cliff = (uint8_t)((s->cliffRight ? KS_CLIFF_RIGHT : 0) |
                                (s->cliffCenter ? KS_CLIFF_CENTRE : 0) |
                                (s->cliffLeft ? KS_CLIFF_LEFT : 0));
    fb->basic.left_encoder = s->LeftWheelEncoder;
    fb->basic.right_encoder = s->RightWheelEncoder;
    fb->basic.left_pwm = s->LeftWheelPWM;
    fb->basic.right_pwm = s->RightWheelPWM;
    fb->basic.buttons = (uint8_t)((s->buttons.B0 ? KS_BUTTON_B0 : 0) |
                                  (s->buttons.B1 ? KS_BUTTON_B1 : 0) |
                                  (s->buttons.B2 ? KS_BUTTON_B2 : 0));
    fb->basic.charger = ks_charger_to_wire(s->chargingState);
    fb->basic.battery_dv = s->BatteryVoltage;
    fb->basic.over_current = (uint8_t)((s->LeftWheelOverCurrent ? KS_OVER_CURRENT_LEFT : 0) |
                                       (s->RightWheelOverCurrent ? KS_OVER_CURRENT_RIGHT : 0));
    fb->inertial.angle_cdeg = s->Angle;
    fb->inertial.angle_rate_cdeg_s = s->AngleRate;
    fb->cliff.right = s->cliffRightSignal;
    fb->cliff.centre = s->cliffCenterSignal;
    fb->cliff.left = s->cliffLeftSignal;
    fb->current.left_10ma = clamp_u8(s->LeftWheelCurrent);
    fb->current.right_10ma = clamp_u8(s->RightWheelCurrent);
}

/* ---- frame writer and encoders ---- */

void ks_frame_begin(KsFrameWriter *w, uint8_t *buf, size_t cap)
{
    w->buf = buf;
    w->cap = cap;
    w->used = 3;                   /* AA 55 LEN */
    w->failed = cap < KS_FRAME_OVERHEAD;
}

void ks_frame_add(KsFrameWriter *w, uint8_t id, const uint8_t *data, uint8_t size)
{
    const size_t need = 2u + size;
    if (w->failed)
        return;
    /* Keep one byte for CS and stay within one LEN byte's worth of payload. */
    if (w->used + need + 1 > w->cap || w->used - 3 + need > KS_FRAME_MAX_PAYLOAD) {
        w->failed = 1;
        return;
    }
    w->buf[w->used] = id;
    w->buf[w->used + 1] = size;
    if (size)
        memcpy(w->buf + w->used + 2, data, size);
    w->used += need;
}

size_t ks_frame_end(KsFrameWriter *w)
{
    size_t len;
    if (w->failed || w->used <= 3)
        return 0;
    len = w->used - 3;
    w->buf[0] = KS_FRAME_HEADER0;
    w->buf[1] = KS_FRAME_HEADER1;
    w->buf[2] = (uint8_t)len;
    w->buf[w->used] = xor_bytes(w->buf + 2, len + 1);
    return w->used + 1;
}

size_t ks_encode_feedback(const KsFeedback *fb, uint8_t *buf, size_t cap)
{
    KsFrameWriter w;
    uint8_t d[KS_FB_SIZE_BASIC];
    ks_frame_begin(&w, buf, cap);
    if (fb->present & KS_FB_BASIC) {
        wr_u16(d + 0, fb->basic.timestamp_ms);
        d[2] = fb->basic.bumper;
        d[3] = fb->basic.wheel_drop;
        d[4] = fb->basic.cliff;
        wr_u16(d + 5, fb->basic.left_encoder);
        wr_u16(d + 7, fb->basic.right_encoder);
        d[9] = (uint8_t)fb->basic.left_pwm;
        d[10] = (uint8_t)fb->basic.right_pwm;
        d[11] = fb->basic.buttons;
        d[12] = fb->basic.charger;
        d[13] = fb->basic.battery_dv;
        d[14] = fb->basic.over_current;
        ks_frame_add(&w, KS_FB_ID_BASIC, d, KS_FB_SIZE_BASIC);
    }
    if (fb->present & KS_FB_INERTIAL) {
        wr_u16(d + 0, (uint16_t)fb->inertial.angle_cdeg);
        wr_u16(d + 2, (uint16_t)fb->inertial.angle_rate_cdeg_s);
        memcpy(d + 4, fb->inertial.unused, 3);
        ks_frame_add(&w, KS_FB_ID_INERTIAL, d, KS_FB_SIZE_INERTIAL);
    }
    if (fb->present & KS_FB_CLIFF) {
        wr_u16(d + 0, fb->cliff.right);
        wr_u16(d + 2, fb->cliff.centre);
        wr_u16(d + 4, fb->cliff.left);
        ks_frame_add(&w, KS_FB_ID_CLIFF, d, KS_FB_SIZE_CLIFF);
    }
    if (fb->present & KS_FB_CURRENT) {
        d[0] = fb->current.left_10ma;
        d[1] = fb->current.right_10ma;
        ks_frame_add(&w, KS_FB_ID_CURRENT, d, KS_FB_SIZE_CURRENT);
    }
    return ks_frame_end(&w);
}

static size_t encode_one(uint8_t id, const uint8_t *data, uint8_t size, uint8_t *buf, size_t cap)
{
    KsFrameWriter w;
    ks_frame_begin(&w, buf, cap);
    ks_frame_add(&w, id, data, size);
    return ks_frame_end(&w);
}

size_t ks_encode_base_control(int16_t speed_mm_s, int16_t radius_mm, uint8_t *buf, size_t cap)
{
    uint8_t d[4];
    wr_u16(d + 0, (uint16_t)speed_mm_s);
    wr_u16(d + 2, (uint16_t)radius_mm);
    return encode_one(KS_CMD_BASE_CONTROL, d, 4, buf, cap);
}

size_t ks_encode_sound(uint16_t note, uint8_t duration_ms, uint8_t *buf, size_t cap)
{
    uint8_t d[3];
    wr_u16(d, note);
    d[2] = duration_ms;
    return encode_one(KS_CMD_SOUND, d, 3, buf, cap);
}

size_t ks_encode_sound_sequence(uint8_t sequence, uint8_t *buf, size_t cap)
{
    return encode_one(KS_CMD_SOUND_SEQUENCE, &sequence, 1, buf, cap);
}

size_t ks_encode_gp_output(uint16_t flags, uint8_t *buf, size_t cap)
{
    uint8_t d[2];
    wr_u16(d, flags);
    return encode_one(KS_CMD_GP_OUTPUT, d, 2, buf, cap);
}

size_t ks_encode_request_extra(uint16_t flags, uint8_t *buf, size_t cap)
{
    uint8_t d[2];
    wr_u16(d, flags);
    return encode_one(KS_CMD_REQUEST_EXTRA, d, 2, buf, cap);
}

/* ---- command parser (the robot side) ---- */

int ks_command_parse(const uint8_t *payload, size_t len, KsCommandList *list)
{
    size_t i = 0;
    memset(list, 0, sizeof(*list));
    while (i < len) {
        KsCommand c;
        const uint8_t *d;
        if (len - i < 2 || (size_t)payload[i + 1] > len - i - 2)
            return 0;
        memset(&c, 0, sizeof(c));
        c.id = payload[i];
        c.size = payload[i + 1];
        d = payload + i + 2;
        i += 2u + c.size;
        switch (c.id) {
        case KS_CMD_BASE_CONTROL:
            if (c.size == 4) {
                c.known = 1;
                c.u.base.speed_mm_s = rd_i16(d);
                c.u.base.radius_mm = rd_i16(d + 2);
            }
            break;
        case KS_CMD_SOUND:
            if (c.size == 3) {
                c.known = 1;
                c.u.sound.note = rd_u16(d);
                c.u.sound.duration_ms = d[2];
            }
            break;
        case KS_CMD_SOUND_SEQUENCE:
            if (c.size == 1) {
                c.known = 1;
                c.u.sequence = d[0];
            }
            break;
        case KS_CMD_REQUEST_EXTRA:
        case KS_CMD_GP_OUTPUT:
            if (c.size == 2) {
                c.known = 1;
                c.u.flags = rd_u16(d);
            }
            break;
        case KS_CMD_SET_GAIN:
            if (c.size == 13) {
                c.known = 1;
                c.u.gain.type = d[0];
                c.u.gain.kp = rd_u32(d + 1);
                c.u.gain.ki = rd_u32(d + 5);
                c.u.gain.kd = rd_u32(d + 9);
            }
            break;
        case KS_CMD_GET_GAIN:
            c.known = c.size == 1;
            break;
        default:
            break;
        }
        if (list->count < KS_COMMANDS_MAX)
            list->cmd[list->count++] = c;
        else
            list->dropped++;
    }
    return 1;
}
