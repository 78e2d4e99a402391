/* ks/codec.h - Kobuki serial protocol: streaming frame decoder, feedback/command parsers, encoders. */
#ifndef KS_CODEC_H
#define KS_CODEC_H

#include <stddef.h>
#include <stdint.h>

#include "../KobukiSensorType.h"

#ifdef __cplusplus
extern "C" {
#endif

/*
 * Frame: 0xAA 0x55 | LEN | payload (LEN bytes, concatenated sub-payloads ID SIZE DATA) | CS,
 * CS = XOR of LEN and every payload byte. Multi-byte values are little-endian.
 */
#define KS_FRAME_HEADER0        0xAAu
#define KS_FRAME_HEADER1        0x55u
#define KS_FRAME_MAX_PAYLOAD    200u  /**< larger LEN values are treated as noise (a real feedback frame is < 120) */
#define KS_FRAME_OVERHEAD       4u    /**< AA 55 LEN ... CS */
#define KS_FRAME_MAX_BYTES      (KS_FRAME_MAX_PAYLOAD + KS_FRAME_OVERHEAD)

/* ---------------------------------------------------------------------------------------------- */
/* Streaming frame decoder                                                                         */

/** Counters of a decoder since ks_decoder_init. */
typedef struct KsDecoderStats {
    uint32_t frames_ok;         /**< frames with a valid checksum and consistent sub-payloads */
    uint32_t checksum_errors;   /**< candidate frames whose XOR checksum did not match */
    uint32_t bad_length;        /**< headers followed by LEN 0 or LEN > KS_FRAME_MAX_PAYLOAD */
    uint32_t malformed;         /**< checksum fine but a sub-payload SIZE runs past LEN */
    uint32_t resyncs;           /**< times the decoder dropped bytes to search for the next header */
    uint32_t bytes_dropped;     /**< bytes discarded while searching for a header */
} KsDecoderStats;

/** Decoder state: zero-initialise or call ks_decoder_init. Holds at most one frame's bytes. */
typedef struct KsDecoder {
    uint8_t buf[KS_FRAME_MAX_BYTES]; /**< the current candidate frame, from its 0xAA */
    size_t used;                /**< bytes of the current candidate frame in buf */
    int dropping;               /**< 1 while inside a run of discarded bytes (one resync per run) */
    KsDecoderStats stats;
} KsDecoder;

/** Called for every valid frame, in stream order; payload is LEN bytes (sub-payloads). */
typedef void (*KsFrameHandler)(void *user, const uint8_t *payload, size_t len);

/** Empties the decoder and zeroes its counters. */
void ks_decoder_init(KsDecoder *dec);

/**
 * Feeds len bytes (any chunking: one byte or many frames at once) and calls on_frame for every
 * complete valid frame. After garbage, a bad LEN, a bad checksum or an inconsistent sub-payload
 * the decoder rescans from the byte after the rejected header, so a real frame hidden inside a
 * false candidate is still found. Returns the number of frames delivered by this call.
 * on_frame may be NULL (frames are only counted) and must not push into the same decoder.
 */
size_t ks_decoder_push(KsDecoder *dec, const uint8_t *data, size_t len, KsFrameHandler on_frame,
                       void *user);

/**
 * Checks that payload is a sequence of ID SIZE DATA sub-payloads ending exactly at len.
 * Returns 1 when consistent, 0 otherwise.
 */
int ks_payload_is_consistent(const uint8_t *payload, size_t len);

/* ---------------------------------------------------------------------------------------------- */
/* Feedback (robot -> host)                                                                        */

enum {
    KS_FB_ID_BASIC = 0x01,      /**< basic sensor data, SIZE 15 */
    KS_FB_ID_DOCK_IR = 0x03,    /**< docking IR, SIZE 3 (skipped) */
    KS_FB_ID_INERTIAL = 0x04,   /**< inertial sensor, SIZE 7 */
    KS_FB_ID_CLIFF = 0x05,      /**< cliff ADC, SIZE 6 */
    KS_FB_ID_CURRENT = 0x06     /**< wheel currents, SIZE 2 */
};
#define KS_FB_SIZE_BASIC     15u
#define KS_FB_SIZE_INERTIAL  7u
#define KS_FB_SIZE_CLIFF     6u
#define KS_FB_SIZE_CURRENT   2u

/** Presence bits of KsFeedback.present. */
enum {
    KS_FB_BASIC = 1u << 0,
    KS_FB_INERTIAL = 1u << 1,
    KS_FB_CLIFF = 1u << 2,
    KS_FB_CURRENT = 1u << 3
};

/** Bits of the basic sensor data bytes (kobuki-protocol.md). */
enum {
    KS_BUMPER_RIGHT = 0x01, KS_BUMPER_CENTRE = 0x02, KS_BUMPER_LEFT = 0x04,
    KS_WHEEL_DROP_RIGHT = 0x01, KS_WHEEL_DROP_LEFT = 0x02,
    KS_CLIFF_RIGHT = 0x01, KS_CLIFF_CENTRE = 0x02, KS_CLIFF_LEFT = 0x04,
    KS_BUTTON_B0 = 0x01, KS_BUTTON_B1 = 0x02, KS_BUTTON_B2 = 0x04,
    KS_OVER_CURRENT_LEFT = 0x01, KS_OVER_CURRENT_RIGHT = 0x02
};

/** Charger wire codes (basic sensor data byte 12). */
enum {
    KS_CHARGER_WIRE_DISCHARGING = 0,
    KS_CHARGER_WIRE_DOCKING_CHARGED = 2,
    KS_CHARGER_WIRE_DOCKING_CHARGING = 6,
    KS_CHARGER_WIRE_ADAPTER_CHARGED = 18,
    KS_CHARGER_WIRE_ADAPTER_CHARGING = 22
};

/** One feedback frame in wire units; only the parts flagged in present are meaningful. */
typedef struct KsFeedback {
    uint32_t present;             /**< KS_FB_* bits */
    uint32_t skipped;             /**< sub-payloads skipped: unknown IDs or known IDs with a wrong SIZE */
    struct {
        uint16_t timestamp_ms;
        uint8_t bumper;           /**< KS_BUMPER_* */
        uint8_t wheel_drop;       /**< KS_WHEEL_DROP_* */
        uint8_t cliff;            /**< KS_CLIFF_* */
        uint16_t left_encoder;
        uint16_t right_encoder;
        int8_t left_pwm;
        int8_t right_pwm;
        uint8_t buttons;          /**< KS_BUTTON_* */
        uint8_t charger;          /**< KS_CHARGER_WIRE_* */
        uint8_t battery_dv;       /**< 0.1 V units */
        uint8_t over_current;     /**< KS_OVER_CURRENT_* */
    } basic;
    struct {
        int16_t angle_cdeg;       /**< 0.01 degree, relative to power-on */
        int16_t angle_rate_cdeg_s;
        uint8_t unused[3];
    } inertial;
    struct {
        uint16_t right;           /**< raw 12-bit ADC */
        uint16_t centre;
        uint16_t left;
    } cliff;
    struct {
        uint8_t left_10ma;
        uint8_t right_10ma;
    } current;
} KsFeedback;

/**
 * Parses a frame payload into fb (zeroed first). Unknown IDs and known IDs with an unexpected
 * SIZE are skipped by SIZE and counted in fb->skipped. Returns 1 if the payload is consistent
 * (see ks_payload_is_consistent), 0 otherwise (fb then holds the parts before the fault).
 */
int ks_feedback_parse(const uint8_t *payload, size_t len, KsFeedback *fb);

/**
 * Copies the present parts of fb into sensors (fields of absent parts keep their values):
 * basic -> bumps, wheel drops, cliff flags, encoders, PWM, buttons, charger (wire code -> enum),
 * battery, over-current, timestamp; inertial -> Angle, AngleRate; cliff -> the three signals;
 * current -> the wheel currents.
 */
void ks_feedback_apply(const KsFeedback *fb, KobukiSensors_t *sensors);

/** The course's chargerState_t for a wire code; unknown codes are decoded bit-wise (0x10 adapter, 0x04 charging, 0x02 charged). */
chargerState_t ks_charger_from_wire(uint8_t code);

/** The wire code of a course charger state (inverse of ks_charger_from_wire on the five codes). */
uint8_t ks_charger_to_wire(chargerState_t state);

/** Fills the wire-unit feedback of a sensor struct (all four parts present); inverse of apply. */
void ks_feedback_from_sensors(const KobukiSensors_t *sensors, KsFeedback *fb);

/**
 * Encodes the present parts of fb as one frame (order 0x01, 0x04, 0x05, 0x06).
 * Returns the frame length in bytes, or 0 if cap is too small or nothing is present.
 */
size_t ks_encode_feedback(const KsFeedback *fb, uint8_t *buf, size_t cap);

/* ---------------------------------------------------------------------------------------------- */
/* Commands (host -> robot)                                                                        */

enum {
    KS_CMD_BASE_CONTROL = 0x01,   /**< SIZE 4: int16 speed mm/s, int16 radius mm */
    KS_CMD_SOUND = 0x03,          /**< SIZE 3: u16 note (1 / (f * 0.00000275)), u8 duration ms */
    KS_CMD_SOUND_SEQUENCE = 0x04, /**< SIZE 1: sequence 0 (on) .. 6 (cleaning end) */
    KS_CMD_REQUEST_EXTRA = 0x09,  /**< SIZE 2: u16 flags (0x01 HW version, 0x02 FW version, 0x08 UDID) */
    KS_CMD_GP_OUTPUT = 0x0C,      /**< SIZE 2: u16 digital outs, external power, LEDs */
    KS_CMD_SET_GAIN = 0x0D,       /**< SIZE 13: u8 type, u32 Kp, Ki, Kd (x1000) */
    KS_CMD_GET_GAIN = 0x0E        /**< SIZE 1: unused byte */
};

/** Bits of the general-purpose output command. */
enum {
    KS_GPO_DIGITAL_MASK = 0x000F,
    KS_GPO_POWER_3V3 = 0x0010, KS_GPO_POWER_5V = 0x0020,
    KS_GPO_POWER_12V5A = 0x0040, KS_GPO_POWER_12V1A5 = 0x0080,
    KS_GPO_LED1_RED = 0x0100, KS_GPO_LED1_GREEN = 0x0200,
    KS_GPO_LED2_RED = 0x0400, KS_GPO_LED2_GREEN = 0x0800
};

/** Sound sequences of command 0x04. */
enum {
    KS_SOUND_ON = 0, KS_SOUND_OFF = 1, KS_SOUND_RECHARGE = 2, KS_SOUND_BUTTON = 3,
    KS_SOUND_ERROR = 4, KS_SOUND_CLEANING_START = 5, KS_SOUND_CLEANING_END = 6
};

/** One parsed host -> robot sub-payload. */
typedef struct KsCommand {
    uint8_t id;                   /**< KS_CMD_* or the unknown ID as received */
    uint8_t known;                /**< 1 if id is known and SIZE matched; else only id/size are valid */
    uint8_t size;
    union {
        struct { int16_t speed_mm_s; int16_t radius_mm; } base;
        struct { uint16_t note; uint8_t duration_ms; } sound;
        uint8_t sequence;
        uint16_t flags;           /**< request extra, general-purpose output */
        struct { uint8_t type; uint32_t kp, ki, kd; } gain;
    } u;
} KsCommand;

#define KS_COMMANDS_MAX 16u

/** The sub-payloads of one host -> robot frame. */
typedef struct KsCommandList {
    size_t count;                 /**< entries in cmd (at most KS_COMMANDS_MAX) */
    size_t dropped;               /**< sub-payloads beyond KS_COMMANDS_MAX */
    KsCommand cmd[KS_COMMANDS_MAX];
} KsCommandList;

/** Parses a host -> robot payload. Returns 1 if consistent, 0 otherwise (list holds what came before). */
int ks_command_parse(const uint8_t *payload, size_t len, KsCommandList *list);

/** Frame writer for frames with several sub-payloads (LEN always covers all of them). */
typedef struct KsFrameWriter {
    uint8_t *buf;                 /**< the caller's buffer */
    size_t cap;                   /**< its size */
    size_t used;                  /**< bytes written so far, header included */
    int failed;                   /**< 1 once something did not fit */
} KsFrameWriter;

/** Starts a frame in buf (cap bytes); nothing is valid in buf until ks_frame_end. */
void ks_frame_begin(KsFrameWriter *w, uint8_t *buf, size_t cap);
/** Appends one sub-payload ID SIZE DATA; marks the writer failed if it does not fit. */
void ks_frame_add(KsFrameWriter *w, uint8_t id, const uint8_t *data, uint8_t size);
/** Writes LEN and CS; returns the frame length, or 0 if anything failed or the frame is empty. */
size_t ks_frame_end(KsFrameWriter *w);

/** Base control frame (10 bytes). Returns the length, or 0 if cap < 10. */
size_t ks_encode_base_control(int16_t speed_mm_s, int16_t radius_mm, uint8_t *buf, size_t cap);
/** Sound frame (note = 1 / (f * 0.00000275 s), duration in ms; 9 bytes). */
size_t ks_encode_sound(uint16_t note, uint8_t duration_ms, uint8_t *buf, size_t cap);
/** Sound sequence frame (KS_SOUND_*, 7 bytes). */
size_t ks_encode_sound_sequence(uint8_t sequence, uint8_t *buf, size_t cap);
/** General-purpose output frame (KS_GPO_* bits, 8 bytes). */
size_t ks_encode_gp_output(uint16_t flags, uint8_t *buf, size_t cap);
/** Request-extra frame (HW/FW version, UDID flags, 8 bytes). */
size_t ks_encode_request_extra(uint16_t flags, uint8_t *buf, size_t cap);

#ifdef __cplusplus
}
#endif

#endif /* KS_CODEC_H */
