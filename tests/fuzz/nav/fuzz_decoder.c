/* fuzz_decoder.c - libFuzzer target: the Kobuki frame decoder, feedback and command parsers. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "ks/codec.h"

/* Every delivered payload must be consistent and must survive parse -> encode -> parse. */
static void check_frame(void *user, const uint8_t *payload, size_t len)
{
    KsFeedback fb;
    KsFeedback again;
    KsCommandList cmds;
    KobukiSensors_t s;
    uint8_t buf[KS_FRAME_MAX_BYTES];
    size_t n;
    (void)user;
    if (len == 0 || len > KS_FRAME_MAX_PAYLOAD || !ks_payload_is_consistent(payload, len))
        abort();
    if (!ks_feedback_parse(payload, len, &fb) || !ks_command_parse(payload, len, &cmds))
        abort();
    memset(&s, 0, sizeof(s));
    ks_feedback_apply(&fb, &s);
    if (fb.present) {
        n = ks_encode_feedback(&fb, buf, sizeof(buf));
        if (n == 0 || !ks_feedback_parse(buf + 3, n - 4, &again) || again.present != fb.present)
            abort();
        again.skipped = fb.skipped;
        if (memcmp(&again, &fb, sizeof(fb)) != 0)
            abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    KsDecoder whole;
    KsDecoder chunked;
    size_t frames_whole;
    size_t frames_chunked = 0;
    size_t off = 0;
    uint8_t step;
    if (size == 0)
        return 0;
    /* First byte: chunk size for the second pass; both passes must find the same frames. */
    step = (uint8_t)(data[0] % 17u + 1u);
    data++;
    size--;
    ks_decoder_init(&whole);
    frames_whole = ks_decoder_push(&whole, data, size, check_frame, NULL);
    ks_decoder_init(&chunked);
    while (off < size) {
        size_t n = size - off < step ? size - off : step;
        frames_chunked += ks_decoder_push(&chunked, data + off, n, check_frame, NULL);
        off += n;
    }
    if (frames_whole != frames_chunked || whole.stats.frames_ok != chunked.stats.frames_ok)
        abort();
    return 0;
}
