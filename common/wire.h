// The wire format shared by master and worker: one molecube.v1.Envelope per
// ZeroMQ frame, its version, its size limit, and decoding that says what was
// wrong. No ZeroMQ here: the transports (master/dispatch/transport,
// worker/transport) are the only files that touch sockets.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "molecube/v1/sim_config.pb.h"
#include "molecube/v1/wire.pb.h"

namespace molecube {

inline constexpr uint32_t kProtocolVersion = 3;

// The largest frame either side accepts (a task batch of a few hundred
// genomes is ~100 KiB). Larger frames are logged and dropped.
inline constexpr size_t kMaxMessageBytes = 4u << 20;

// The envelope with this build's protocol version, serialized.
std::string EncodeEnvelope(const v1::Envelope& envelope);

// Parses one frame. On failure returns false and sets *error to a short
// reason ("oversized frame of N bytes", "not a molecube.v1.Envelope",
// "no body"). A wrong version parses: callers compare protocol_version.
bool DecodeEnvelope(std::string_view frame, v1::Envelope* envelope, std::string* error);

// The hash that names a simulation config on the wire (XXH3 of its
// deterministic serialization).
uint64_t SimConfigHash(const v1::SimConfig& config);

}  // namespace molecube
