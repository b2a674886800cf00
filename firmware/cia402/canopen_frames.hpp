// The CANopen (CiA 301) frames the drive bus uses, encoded and decoded byte by byte: NMT,
// SYNC, heartbeat, EMCY, the drive's PDOs (CiA 402 objects, fixed mapping below) and SDO
// expedited transfers. Pure functions on hal::CanFrame; no heap, no state.
//
// The drive's default PDO mapping (the master relies on it and does not remap: no dynamic
// mapping, no SDO writes to 0x1600/0x1A00):
//   RPDO1 0x200+node, 4 bytes: controlword 0x6040 (UINT16) | target torque 0x6071 (INT16)
//   TPDO1 0x180+node, 8 bytes: statusword 0x6041 (UINT16) | position actual 0x6064 (INT32)
//                              | torque actual 0x6077 (INT16)
//   TPDO2 0x280+node, 4 bytes: velocity actual 0x606C (INT32)
// All three are synchronous (transmission type 1): the drive acts on the RPDO received before
// a SYNC and sends both TPDOs after every SYNC. Torques are per mille of rated torque 0x6076
// (UINT32, mN·m); positions in increments, velocities in increments/s. Little endian throughout.
#pragma once
#include <cstdint>

#include "hal/can.hpp"

namespace jtf::canopen {

// Function codes of the predefined connection set (CiA 301 7.3.5); a node's COB-ID is the
// function code + node-ID (1..127).
inline constexpr std::uint32_t kCobNmt = 0x000;
inline constexpr std::uint32_t kCobSync = 0x080;
inline constexpr std::uint32_t kCobEmcy = 0x080;       // + node
inline constexpr std::uint32_t kCobTpdo1 = 0x180;      // + node
inline constexpr std::uint32_t kCobRpdo1 = 0x200;      // + node
inline constexpr std::uint32_t kCobTpdo2 = 0x280;      // + node
inline constexpr std::uint32_t kCobSdoTx = 0x580;      // + node: server (drive) -> client
inline constexpr std::uint32_t kCobSdoRx = 0x600;      // + node: client (master) -> server
inline constexpr std::uint32_t kCobHeartbeat = 0x700;  // + node

inline constexpr std::uint8_t kMaxNodeId = 127;

// NMT command specifiers (CiA 301 7.2.8.3.1): frame 0x000, [command, node] (node 0 = all).
enum class NmtCommand : std::uint8_t {
  kStart = 0x01,
  kStop = 0x02,
  kEnterPreOperational = 0x80,
  kResetNode = 0x81,
  kResetCommunication = 0x82,
};

// NMT states as carried by the heartbeat (CiA 301 7.2.8.3.2.1); kBootUp is the boot-up message.
enum class NmtState : std::uint8_t {
  kBootUp = 0x00,
  kStopped = 0x04,
  kOperational = 0x05,
  kPreOperational = 0x7F,
};

// SDO abort codes (CiA 301 7.2.4.3.17) used here.
inline constexpr std::uint32_t kAbortTimeout = 0x05040000;         // SDO protocol timed out
inline constexpr std::uint32_t kAbortBadCommand = 0x05040001;      // command specifier invalid
inline constexpr std::uint32_t kAbortWriteOnly = 0x06010001;       // read of a write-only object
inline constexpr std::uint32_t kAbortReadOnly = 0x06010002;        // write to a read-only object
inline constexpr std::uint32_t kAbortNoObject = 0x06020000;        // object does not exist
inline constexpr std::uint32_t kAbortLengthMismatch = 0x06070010;  // data type / length
inline constexpr std::uint32_t kAbortNoSubindex = 0x06090011;      // sub-index does not exist
inline constexpr std::uint32_t kAbortValueRange = 0x06090030;      // value range exceeded
inline constexpr std::uint32_t kAbortDeviceState = 0x08000022;     // not in this device state

// Object indices (CiA 301 communication profile, CiA 402 drive profile).
inline constexpr std::uint16_t kObjDeviceType = 0x1000;         // UINT32, low word = profile 402
inline constexpr std::uint16_t kObjHeartbeatConsumer = 0x1016;  // ARRAY: sub 0 UINT8 entries,
                                                                // sub n UINT32 (below)
inline constexpr std::uint16_t kObjHeartbeatProducer = 0x1017;  // UINT16, ms (0 = off)
inline constexpr std::uint16_t kObjControlword = 0x6040;        // UINT16
inline constexpr std::uint16_t kObjStatusword = 0x6041;         // UINT16
inline constexpr std::uint16_t kObjModesOfOperation = 0x6060;   // INT8
inline constexpr std::uint16_t kObjModesDisplay = 0x6061;       // INT8
inline constexpr std::uint16_t kObjPositionActual = 0x6064;     // INT32, increments
inline constexpr std::uint16_t kObjVelocityActual = 0x606C;     // INT32, increments/s
inline constexpr std::uint16_t kObjTargetTorque = 0x6071;       // INT16, per mille of 0x6076
inline constexpr std::uint16_t kObjRatedTorque = 0x6076;        // UINT32, mN·m
inline constexpr std::uint16_t kObjTorqueActual = 0x6077;       // INT16, per mille of 0x6076

inline constexpr std::int8_t kModeCyclicSyncTorque = 10;  // CST (CiA 402 0x6060 value)
inline constexpr std::uint16_t kDeviceProfile402 = 402;   // 0x0192

// 0x1016 sub n (CiA 301, consumer heartbeat time): bits 16..23 the producer's node-ID, bits 0..15
// its consumer heartbeat time in ms; node 0 or time 0 turns the entry off.
constexpr std::uint32_t heartbeat_consumer_entry(std::uint8_t node, std::uint16_t time_ms) {
  return (static_cast<std::uint32_t>(node) << 16) | time_ms;
}

// --- NMT, SYNC, heartbeat, EMCY ---------------------------------------------------------------
hal::CanFrame nmt_frame(NmtCommand command, std::uint8_t node);
bool decode_nmt(const hal::CanFrame& f, NmtCommand& command, std::uint8_t& node);

hal::CanFrame sync_frame();  // 0x080, no data (no SYNC counter)
bool is_sync(const hal::CanFrame& f);

hal::CanFrame heartbeat_frame(std::uint8_t node, NmtState state);  // 0x700+node, [state]
bool decode_heartbeat(const hal::CanFrame& f, std::uint8_t node, NmtState& state);

// EMCY 0x080+node, 8 bytes: error code (UINT16), error register 0x1001 (UINT8), 5 bytes
// manufacturer-specific (zero here). Error code 0x0000 = error reset / no error.
hal::CanFrame emcy_frame(std::uint8_t node, std::uint16_t error_code, std::uint8_t error_register);
bool decode_emcy(const hal::CanFrame& f, std::uint8_t node, std::uint16_t& error_code,
                 std::uint8_t& error_register);

// --- PDOs (mapping above) ---------------------------------------------------------------------
struct Rpdo1 {
  std::uint16_t controlword = 0;   // 0x6040
  std::int16_t target_torque = 0;  // 0x6071, per mille
};
struct Tpdo1 {
  std::uint16_t statusword = 0;      // 0x6041
  std::int32_t position_actual = 0;  // 0x6064, increments
  std::int16_t torque_actual = 0;    // 0x6077, per mille
};
struct Tpdo2 {
  std::int32_t velocity_actual = 0;  // 0x606C, increments/s
};

// The data bytes of the cyclic frames (the mapping above), for the bus-load check.
inline constexpr int kSyncBytes = 0, kRpdo1Bytes = 4, kTpdo1Bytes = 8, kTpdo2Bytes = 4;

hal::CanFrame encode_rpdo1(std::uint8_t node, const Rpdo1& pdo);
bool decode_rpdo1(const hal::CanFrame& f, std::uint8_t node, Rpdo1& pdo);
hal::CanFrame encode_tpdo1(std::uint8_t node, const Tpdo1& pdo);
bool decode_tpdo1(const hal::CanFrame& f, std::uint8_t node, Tpdo1& pdo);
hal::CanFrame encode_tpdo2(std::uint8_t node, const Tpdo2& pdo);
bool decode_tpdo2(const hal::CanFrame& f, std::uint8_t node, Tpdo2& pdo);

// Torque in N·m -> per mille of the rated torque, rounded to nearest and clamped to INT16
// (NaN -> 0); and back.
std::int16_t torque_to_per_mille(float tau_Nm, float rated_torque_Nm);
float per_mille_to_torque(std::int16_t per_mille, float rated_torque_Nm);

// --- SDO expedited transfers (CiA 301 7.2.4.3) ------------------------------------------------
// Every SDO frame has 8 bytes: [command, index lo, index hi, subindex, d0, d1, d2, d3].
// Client -> server (0x600+node):
//   download (write) 0x2F / 0x2B / 0x27 / 0x23 with 1 / 2 / 3 / 4 data bytes
//   upload (read)    0x40
// Server -> client (0x580+node):
//   download response 0x60
//   upload response   0x4F / 0x4B / 0x47 / 0x43 with 1 / 2 / 3 / 4 data bytes
// Either direction: abort 0x80 with the abort code (UINT32) in d0..d3.
enum class SdoKind : std::uint8_t {
  kDownload,          // request: write `value` (`size` bytes)
  kUpload,            // request: read
  kDownloadResponse,  // response: written
  kUploadResponse,    // response: `value` (`size` bytes)
  kAbort,             // either: `abort_code`
  kUnsupported,       // a valid SDO frame of another kind (segmented, block): `command`
};

struct SdoMessage {
  SdoKind kind = SdoKind::kUnsupported;
  std::uint8_t command = 0;  // the raw command byte
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  std::uint8_t size = 0;    // 1..4 data bytes for kDownload / kUploadResponse
  std::uint32_t value = 0;  // data, zero-extended
  std::uint32_t abort_code = 0;
};

hal::CanFrame sdo_download_request(std::uint8_t node, std::uint16_t index, std::uint8_t sub,
                                   std::uint32_t value, std::uint8_t size);
hal::CanFrame sdo_upload_request(std::uint8_t node, std::uint16_t index, std::uint8_t sub);
hal::CanFrame sdo_download_response(std::uint8_t node, std::uint16_t index, std::uint8_t sub);
hal::CanFrame sdo_upload_response(std::uint8_t node, std::uint16_t index, std::uint8_t sub,
                                  std::uint32_t value, std::uint8_t size);
// cob_id: kCobSdoRx + node (client aborts) or kCobSdoTx + node (server aborts).
hal::CanFrame sdo_abort(std::uint32_t cob_id, std::uint16_t index, std::uint8_t sub,
                        std::uint32_t abort_code);

// Decodes an SDO frame on `cob_id` (either direction); false if the frame is not on that
// COB-ID or is not 8 bytes. Requests decode as kDownload/kUpload, responses as
// kDownloadResponse/kUploadResponse: the caller knows which direction it listens to.
bool decode_sdo_request(const hal::CanFrame& f, std::uint8_t node, SdoMessage& msg);
bool decode_sdo_response(const hal::CanFrame& f, std::uint8_t node, SdoMessage& msg);

}  // namespace jtf::canopen
