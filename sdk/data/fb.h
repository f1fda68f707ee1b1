// The one way lfd includes FlatBuffers. FlatBuffers calls FLATBUFFERS_ASSERT
// (assert by default) on misuse and inside the Verifier; inside a host process
// that must never abort, so it is compiled out here. Every lfd file that
// includes FlatBuffers or a generated schema header includes this file first;
// the #error catches an include in the wrong order.
#ifndef LFD_SDK_DATA_FB_H_
#define LFD_SDK_DATA_FB_H_

#if defined(FLATBUFFERS_ASSERT) && !defined(LFD_FLATBUFFERS_ASSERT_DISABLED)
#error "include data/fb.h before any FlatBuffers header"
#endif

#ifndef LFD_FLATBUFFERS_ASSERT_DISABLED
#define LFD_FLATBUFFERS_ASSERT_DISABLED 1
// sizeof keeps the expression "used" (no unused-variable warnings) without
// evaluating it. Our code checks every size limit before calling FlatBuffers.
#define FLATBUFFERS_ASSERT(x) static_cast<void>(sizeof(!(x)))
#endif

#include <flatbuffers/flatbuffers.h>

#endif  // LFD_SDK_DATA_FB_H_
