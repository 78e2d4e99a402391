// codec_test.cpp - Kobuki serial codec: byte-exact vectors from kobuki-protocol.md, decoder recovery.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "ks/codec.h"

namespace {

using Bytes = std::vector<uint8_t>;

// The frames a decoder delivered, as payloads.
struct Collected {
    std::vector<Bytes> payloads;
    static void onFrame(void *user, const uint8_t *payload, size_t len)
    {
        static_cast<Collected *>(user)->payloads.emplace_back(payload, payload + len);
    }
};

std::vector<Bytes> decodeAll(const Bytes &stream, KsDecoderStats *stats = nullptr)
{
    KsDecoder dec;
    ks_decoder_init(&dec);
    Collected c;
    ks_decoder_push(&dec, stream.data(), stream.size(), Collected::onFrame, &c);
    if (stats)
        *stats = dec.stats;
    return c.payloads;
}

Bytes payloadOf(const Bytes &frame)
{
    return Bytes(frame.begin() + 3, frame.end() - 1);
}

Bytes cat(std::initializer_list<Bytes> parts)
{
    Bytes out;
    for (const Bytes &p : parts)
        out.insert(out.end(), p.begin(), p.end());
    return out;
}

// Base control, speed 100 mm/s (0x0064), radius 0: LEN 6 = ID + SIZE + 4 data bytes.
// CS = 06^01^04^64^00^00^00^00 = 0x67.
const Bytes kStraight100 = {0xAA, 0x55, 0x06, 0x01, 0x04, 0x64, 0x00, 0x00, 0x00, 0x67};
// Base control, speed -100 (0xFF9C), radius 1: CS = 06^01^04^9C^FF^01^00 = 0x61.
const Bytes kSpinCw100 = {0xAA, 0x55, 0x06, 0x01, 0x04, 0x9C, 0xFF, 0x01, 0x00, 0x61};
// Base control 0/0: CS = 06^01^04 = 0x03.
const Bytes kStop = {0xAA, 0x55, 0x06, 0x01, 0x04, 0x00, 0x00, 0x00, 0x00, 0x03};

// Basic sensor data: timestamp 0x1234, bumper 0x05 (right + left), wheel drop 0x02 (left),
// cliff 0x02 (centre), left encoder 0xFFFE, right 0x0102, PWM -5 (0xFB) / +7, buttons 0x01 (B0),
// charger 6 (docking charging), battery 0xA5 (16.5 V), over-current 0x02 (right).
const Bytes kBasicSub = {0x01, 0x0F, 0x34, 0x12, 0x05, 0x02, 0x02, 0xFE, 0xFF, 0x02, 0x01,
                         0xFB, 0x07, 0x01, 0x06, 0xA5, 0x02};
// LEN 17 (0x11); CS = 11^01^0F^34^12^05^02^02^FE^FF^02^01^FB^07^01^06^A5^02 = 0x62.
const Bytes kBasicFrame = cat({{0xAA, 0x55, 0x11}, kBasicSub, {0x62}});
// Inertial: angle -9000 (0xDCD8, -90.00 deg), rate 150 (1.50 deg/s), 3 unused bytes.
const Bytes kInertialSub = {0x04, 0x07, 0xD8, 0xDC, 0x96, 0x00, 0x00, 0x00, 0x00};
// Cliff ADC: right 750 (0x02EE), centre 4095 (0x0FFF), left 2.
const Bytes kCliffSub = {0x05, 0x06, 0xEE, 0x02, 0xFF, 0x0F, 0x02, 0x00};
// Currents: left 12 (120 mA), right 200 (0xC8, 2 A).
const Bytes kCurrentSub = {0x06, 0x02, 0x0C, 0xC8};
// All four: LEN 17 + 9 + 8 + 4 = 38 (0x26). XOR of the sub-payloads: basic 0x73, inertial 0x91,
// cliff 0x1D, current 0xC0; CS = 26^73^91^1D^C0 = 0x19.
const Bytes kFullFrame = cat({{0xAA, 0x55, 0x26}, kBasicSub, kInertialSub, kCliffSub, kCurrentSub,
                              {0x19}});

KsFeedback fullFeedback()
{
    KsFeedback fb;
    std::memset(&fb, 0, sizeof(fb));
    fb.present = KS_FB_BASIC | KS_FB_INERTIAL | KS_FB_CLIFF | KS_FB_CURRENT;
    fb.basic.timestamp_ms = 0x1234;
    fb.basic.bumper = 0x05;
    fb.basic.wheel_drop = 0x02;
    fb.basic.cliff = 0x02;
    fb.basic.left_encoder = 0xFFFE;
    fb.basic.right_encoder = 0x0102;
    fb.basic.left_pwm = -5;
    fb.basic.right_pwm = 7;
    fb.basic.buttons = 0x01;
    fb.basic.charger = 6;
    fb.basic.battery_dv = 165;
    fb.basic.over_current = 0x02;
    fb.inertial.angle_cdeg = -9000;
    fb.inertial.angle_rate_cdeg_s = 150;
    fb.cliff.right = 750;
    fb.cliff.centre = 4095;
    fb.cliff.left = 2;
    fb.current.left_10ma = 12;
    fb.current.right_10ma = 200;
    return fb;
}

Bytes encodeBase(int16_t speed, int16_t radius)
{
    uint8_t buf[32];
    size_t n = ks_encode_base_control(speed, radius, buf, sizeof(buf));
    return Bytes(buf, buf + n);
}

TEST(navCodec, BaseControlFramesAreByteExact)
{
    EXPECT_EQ(encodeBase(100, 0), kStraight100) << "straight 100 mm/s must encode as in the spec";
    EXPECT_EQ(encodeBase(-100, 1), kSpinCw100) << "clockwise spin must encode speed -100, radius 1";
    EXPECT_EQ(encodeBase(0, 0), kStop) << "the stop command must encode as all-zero data";
    uint8_t small[9];
    EXPECT_EQ(ks_encode_base_control(100, 0, small, sizeof(small)), 0u)
        << "a 10-byte frame must not be written into a 9-byte buffer";
}

TEST(navCodec, OtherCommandsAreByteExact)
{
    uint8_t buf[32];
    // Sound sequence 3 (button): LEN 3, CS = 03^04^01^03 = 0x05.
    size_t n = ks_encode_sound_sequence(KS_SOUND_BUTTON, buf, sizeof(buf));
    EXPECT_EQ(Bytes(buf, buf + n), (Bytes{0xAA, 0x55, 0x03, 0x04, 0x01, 0x03, 0x05}));
    // General-purpose output LED1 green | LED2 red = 0x0600: CS = 04^0C^02^00^06 = 0x0C.
    n = ks_encode_gp_output(KS_GPO_LED1_GREEN | KS_GPO_LED2_RED, buf, sizeof(buf));
    EXPECT_EQ(Bytes(buf, buf + n), (Bytes{0xAA, 0x55, 0x04, 0x0C, 0x02, 0x00, 0x06, 0x0C}));
    // Sound note 0x1234 for 100 ms: CS = 05^03^03^34^12^64 = 0x47.
    n = ks_encode_sound(0x1234, 100, buf, sizeof(buf));
    EXPECT_EQ(Bytes(buf, buf + n), (Bytes{0xAA, 0x55, 0x05, 0x03, 0x03, 0x34, 0x12, 0x64, 0x47}));
}

TEST(navCodec, FeedbackEncodesByteExact)
{
    KsFeedback fb = fullFeedback();
    uint8_t buf[64];
    size_t n = ks_encode_feedback(&fb, buf, sizeof(buf));
    EXPECT_EQ(Bytes(buf, buf + n), kFullFrame) << "a full feedback frame must match the spec bytes";
    fb.present = KS_FB_BASIC;
    n = ks_encode_feedback(&fb, buf, sizeof(buf));
    EXPECT_EQ(Bytes(buf, buf + n), kBasicFrame) << "a basic-only frame must match the spec bytes";
}

TEST(navCodec, FeedbackFillsEverySensorField)
{
    std::vector<Bytes> frames = decodeAll(kFullFrame);
    ASSERT_EQ(frames.size(), 1u) << "the spec's full feedback frame must decode";
    KsFeedback fb;
    ASSERT_EQ(ks_feedback_parse(frames[0].data(), frames[0].size(), &fb), 1);
    EXPECT_EQ(fb.present, unsigned(KS_FB_BASIC | KS_FB_INERTIAL | KS_FB_CLIFF | KS_FB_CURRENT));
    KobukiSensors_t s;
    std::memset(&s, 0xEE, sizeof(s));   // garbage: every field must be overwritten
    ks_feedback_apply(&fb, &s);
    EXPECT_EQ(s.TimeStamp, 0x1234);
    EXPECT_TRUE(s.bumps_wheelDrops.bumpRight) << "bumper bit 0x01 is the right bumper";
    EXPECT_FALSE(s.bumps_wheelDrops.bumpCenter);
    EXPECT_TRUE(s.bumps_wheelDrops.bumpLeft) << "bumper bit 0x04 is the left bumper";
    EXPECT_TRUE(s.bumps_wheelDrops.wheeldropLeft) << "wheel-drop bit 0x02 is the left wheel";
    EXPECT_FALSE(s.bumps_wheelDrops.wheeldropRight);
    EXPECT_FALSE(s.cliffLeft);
    EXPECT_TRUE(s.cliffCenter) << "cliff bit 0x02 is the centre sensor";
    EXPECT_FALSE(s.cliffRight);
    EXPECT_EQ(s.LeftWheelEncoder, 0xFFFE);
    EXPECT_EQ(s.RightWheelEncoder, 0x0102);
    EXPECT_EQ(s.LeftWheelPWM, -5) << "PWM is signed";
    EXPECT_EQ(s.RightWheelPWM, 7);
    EXPECT_TRUE(s.buttons.B0);
    EXPECT_FALSE(s.buttons.B1);
    EXPECT_FALSE(s.buttons.B2);
    EXPECT_EQ(s.chargingState, DOCKING_CHARGING) << "wire code 6 is docking-charging (enum 2)";
    EXPECT_EQ(s.BatteryVoltage, 165);
    EXPECT_FALSE(s.LeftWheelOverCurrent);
    EXPECT_TRUE(s.RightWheelOverCurrent)
        << "over-current comes from byte 14 (0x02 right), not from the battery byte";
    EXPECT_EQ(s.Angle, -9000);
    EXPECT_EQ(s.AngleRate, 150);
    EXPECT_EQ(s.cliffRightSignal, 750);
    EXPECT_EQ(s.cliffCenterSignal, 4095);
    EXPECT_EQ(s.cliffLeftSignal, 2);
    EXPECT_EQ(s.LeftWheelCurrent, 12);
    EXPECT_EQ(s.RightWheelCurrent, 200);
}

TEST(navCodec, ChargerWireCodesMapToTheCourseEnum)
{
    EXPECT_EQ(ks_charger_from_wire(0), DISCHARGING);
    EXPECT_EQ(ks_charger_from_wire(2), DOCKING_CHARGED);
    EXPECT_EQ(ks_charger_from_wire(6), DOCKING_CHARGING);
    EXPECT_EQ(ks_charger_from_wire(18), ADAPTER_CHARGED);
    EXPECT_EQ(ks_charger_from_wire(22), ADAPTER_CHARGING);
    for (int st = DISCHARGING; st <= ADAPTER_CHARGING; st++)
        EXPECT_EQ(ks_charger_from_wire(ks_charger_to_wire(chargerState_t(st))), st)
            << "charger state " << st << " must survive the wire round trip";
}

TEST(navCodec, AbsentPartsLeaveFieldsUntouched)
{
    KsFeedback fb = fullFeedback();
    fb.present = KS_FB_CLIFF;
    KobukiSensors_t s;
    std::memset(&s, 0, sizeof(s));
    s.LeftWheelEncoder = 4242;
    ks_feedback_apply(&fb, &s);
    EXPECT_EQ(s.LeftWheelEncoder, 4242) << "a cliff-only frame must not reset the encoders";
    EXPECT_EQ(s.cliffCenterSignal, 4095);
}

TEST(navCodec, SensorsRoundTripThroughTheWire)
{
    std::mt19937 rng(7);
    for (int i = 0; i < 200; i++) {
        KobukiSensors_t in;
        std::memset(&in, 0, sizeof(in));
        auto bit = [&] { return (rng() & 1u) != 0; };
        in.bumps_wheelDrops = {bit(), bit(), bit(), bit(), bit()};
        in.cliffLeft = bit();
        in.cliffCenter = bit();
        in.cliffRight = bit();
        in.cliffLeftSignal = uint16_t(rng() % 4096);
        in.cliffCenterSignal = uint16_t(rng() % 4096);
        in.cliffRightSignal = uint16_t(rng() % 4096);
        in.buttons = {bit(), bit(), bit()};
        in.LeftWheelEncoder = uint16_t(rng());
        in.RightWheelEncoder = uint16_t(rng());
        in.LeftWheelCurrent = int16_t(rng() % 256);
        in.RightWheelCurrent = int16_t(rng() % 256);
        in.LeftWheelPWM = int8_t(int(rng() % 256) - 128);
        in.RightWheelPWM = int8_t(int(rng() % 256) - 128);
        in.LeftWheelOverCurrent = bit();
        in.RightWheelOverCurrent = bit();
        in.TimeStamp = uint16_t(rng());
        in.BatteryVoltage = uint8_t(rng());
        in.chargingState = chargerState_t(rng() % 5);
        in.Angle = int16_t(rng());
        in.AngleRate = int16_t(rng());

        KsFeedback fb;
        ks_feedback_from_sensors(&in, &fb);
        uint8_t buf[KS_FRAME_MAX_BYTES];
        size_t n = ks_encode_feedback(&fb, buf, sizeof(buf));
        std::vector<Bytes> frames = decodeAll(Bytes(buf, buf + n));
        ASSERT_EQ(frames.size(), 1u);
        KsFeedback back;
        ASSERT_EQ(ks_feedback_parse(frames[0].data(), frames[0].size(), &back), 1);
        KobukiSensors_t out;
        std::memset(&out, 0, sizeof(out));
        ks_feedback_apply(&back, &out);
        ASSERT_EQ(std::memcmp(&in, &out, sizeof(in)), 0) << "sensor packet " << i
                                                          << " changed on the way through the wire";
    }
}

// A stream of garbage and three frames, used by the chunking tests.
Bytes mixedStream()
{
    return cat({{0x00, 0xAA, 0x13, 0x55, 0xAA}, kBasicFrame, {0xFF, 0xAA, 0xAA}, kFullFrame, kStop});
}

TEST(navCodec, EverySplitIntoUpToThreeChunksGivesTheSameFrames)
{
    const Bytes stream = mixedStream();
    const std::vector<Bytes> expected = {payloadOf(kBasicFrame), payloadOf(kFullFrame),
                                         payloadOf(kStop)};
    ASSERT_EQ(decodeAll(stream), expected) << "the whole stream at once must give three frames";
    for (size_t i = 0; i <= stream.size(); i++) {
        for (size_t j = i; j <= stream.size(); j++) {
            KsDecoder dec;
            ks_decoder_init(&dec);
            Collected c;
            ks_decoder_push(&dec, stream.data(), i, Collected::onFrame, &c);
            ks_decoder_push(&dec, stream.data() + i, j - i, Collected::onFrame, &c);
            ks_decoder_push(&dec, stream.data() + j, stream.size() - j, Collected::onFrame, &c);
            ASSERT_EQ(c.payloads, expected) << "chunks split at " << i << " and " << j;
        }
    }
}

TEST(navCodec, ByteByByteAndRandomChunksGiveTheSameFrames)
{
    const Bytes stream = cat({mixedStream(), mixedStream(), mixedStream()});
    const std::vector<Bytes> expected = decodeAll(stream);
    ASSERT_EQ(expected.size(), 9u);
    std::mt19937 rng(11);
    for (int round = 0; round < 300; round++) {
        KsDecoder dec;
        ks_decoder_init(&dec);
        Collected c;
        size_t off = 0;
        while (off < stream.size()) {
            size_t n = round == 0 ? 1 : 1 + rng() % 40;
            n = std::min(n, stream.size() - off);
            ks_decoder_push(&dec, stream.data() + off, n, Collected::onFrame, &c);
            off += n;
        }
        ASSERT_EQ(c.payloads, expected) << "chunking round " << round;
        EXPECT_EQ(dec.stats.frames_ok, 9u);
    }
}

TEST(navCodec, BadChecksumIsRejectedAndTheNextFrameFound)
{
    Bytes bad = kBasicFrame;
    bad.back() ^= 0x01;
    KsDecoderStats st;
    std::vector<Bytes> frames = decodeAll(cat({bad, kStop}), &st);
    ASSERT_EQ(frames.size(), 1u) << "only the intact frame may be delivered";
    EXPECT_EQ(frames[0], payloadOf(kStop));
    EXPECT_EQ(st.checksum_errors, 1u);
    EXPECT_GE(st.resyncs, 1u);
}

TEST(navCodec, BadLengthIsRejected)
{
    KsDecoderStats st;
    // LEN 0, then LEN 250 (> KS_FRAME_MAX_PAYLOAD), then a good frame.
    std::vector<Bytes> frames = decodeAll(cat({{0xAA, 0x55, 0x00}, {0xAA, 0x55, 250}, kStop}), &st);
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_EQ(frames[0], payloadOf(kStop));
    EXPECT_EQ(st.bad_length, 2u) << "both bad LEN bytes must be counted";
}

TEST(navCodec, TruncatedFrameDoesNotSwallowTheNextOne)
{
    // A frame cut off after 6 of its 17 payload bytes; the next frame's header lies inside the
    // window the cut frame's LEN claims, so the decoder must rescan after rejecting it.
    Bytes cut(kBasicFrame.begin(), kBasicFrame.begin() + 9);
    KsDecoderStats st;
    std::vector<Bytes> frames = decodeAll(cat({cut, kStraight100, kStop, kStop}), &st);
    ASSERT_GE(frames.size(), 2u);
    EXPECT_EQ(frames[0], payloadOf(kStraight100)) << "the frame after the cut one must survive";
    EXPECT_EQ(frames.back(), payloadOf(kStop));
    EXPECT_EQ(st.checksum_errors, 1u);
}

TEST(navCodec, SubPayloadRunningPastLenIsMalformed)
{
    // Checksum fine, but SIZE 9 claims more bytes than LEN 6 leaves: CS = 06^01^09^64 = 0x6A.
    const Bytes oversized = {0xAA, 0x55, 0x06, 0x01, 0x09, 0x64, 0x00, 0x00, 0x00, 0x6A};
    KsDecoderStats st;
    std::vector<Bytes> frames = decodeAll(cat({oversized, kStop}), &st);
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_EQ(frames[0], payloadOf(kStop));
    EXPECT_EQ(st.malformed, 1u);
    // A lone ID byte at the end of a payload is inconsistent too.
    const uint8_t lone[] = {0x01, 0x00, 0x42};
    EXPECT_EQ(ks_payload_is_consistent(lone, sizeof(lone)), 0);
    KsFeedback fb;
    EXPECT_EQ(ks_feedback_parse(lone, sizeof(lone), &fb), 0);
}

TEST(navCodec, UnknownAndMisSizedSubPayloadsAreSkippedBySize)
{
    // basic, docking IR (0x03, SIZE 3), an unknown 0x42 (SIZE 5), a basic with SIZE 14, cliff.
    Bytes payload = cat({kBasicSub, {0x03, 0x03, 1, 2, 3}, {0x42, 0x05, 9, 9, 9, 9, 9},
                         {0x01, 0x0E, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}, kCliffSub});
    KsFeedback fb;
    ASSERT_EQ(ks_feedback_parse(payload.data(), payload.size(), &fb), 1);
    EXPECT_EQ(fb.present, unsigned(KS_FB_BASIC | KS_FB_CLIFF));
    EXPECT_EQ(fb.skipped, 3u) << "dock IR, the unknown ID and the 14-byte basic are skipped";
    EXPECT_EQ(fb.basic.left_encoder, 0xFFFE) << "the mis-sized basic must not overwrite the good one";
    EXPECT_EQ(fb.cliff.centre, 4095) << "parsing must continue after skipped sub-payloads";
}

TEST(navCodec, CommandFrameWithSeveralSubPayloadsParses)
{
    uint8_t buf[64];
    KsFrameWriter w;
    ks_frame_begin(&w, buf, sizeof(buf));
    const uint8_t base[4] = {0x9C, 0xFF, 0x01, 0x00};
    const uint8_t gain[13] = {0, 100000 & 0xFF, (100000 >> 8) & 0xFF, 100000 >> 16, 0,
                              100, 0, 0, 0, 0xD0, 0x07, 0, 0};
    const uint8_t seq[1] = {KS_SOUND_ERROR};
    ks_frame_add(&w, KS_CMD_BASE_CONTROL, base, 4);
    ks_frame_add(&w, KS_CMD_SET_GAIN, gain, 13);
    ks_frame_add(&w, KS_CMD_SOUND_SEQUENCE, seq, 1);
    ks_frame_add(&w, 0x77, seq, 1);
    size_t n = ks_frame_end(&w);
    ASSERT_EQ(n, 4u + 6 + 15 + 3 + 3);
    EXPECT_EQ(buf[2], 27) << "LEN must cover every sub-payload (the course driver's gain bug)";

    std::vector<Bytes> frames = decodeAll(Bytes(buf, buf + n));
    ASSERT_EQ(frames.size(), 1u);
    KsCommandList list;
    ASSERT_EQ(ks_command_parse(frames[0].data(), frames[0].size(), &list), 1);
    ASSERT_EQ(list.count, 4u);
    EXPECT_EQ(list.cmd[0].id, KS_CMD_BASE_CONTROL);
    EXPECT_EQ(list.cmd[0].u.base.speed_mm_s, -100);
    EXPECT_EQ(list.cmd[0].u.base.radius_mm, 1);
    EXPECT_EQ(list.cmd[1].id, KS_CMD_SET_GAIN);
    EXPECT_EQ(list.cmd[1].u.gain.kp, 100000u);
    EXPECT_EQ(list.cmd[1].u.gain.ki, 100u);
    EXPECT_EQ(list.cmd[1].u.gain.kd, 2000u);
    EXPECT_EQ(list.cmd[2].u.sequence, KS_SOUND_ERROR);
    EXPECT_EQ(list.cmd[3].known, 0) << "an unknown command ID is reported, not guessed";
}

TEST(navCodec, FrameWriterRefusesWhatDoesNotFit)
{
    uint8_t buf[12];
    KsFrameWriter w;
    ks_frame_begin(&w, buf, sizeof(buf));
    const uint8_t data[8] = {};
    ks_frame_add(&w, 0x01, data, 4);
    ks_frame_add(&w, 0x02, data, 4);   // 3 + 6 + 6 + 1 > 12
    EXPECT_EQ(ks_frame_end(&w), 0u) << "a frame that does not fit must not be half-written";
}

}  // namespace
