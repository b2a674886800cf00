#include "firmware/cia402/canopen_frames.hpp"

#include <cmath>

namespace jtf::canopen {
namespace {

using hal::CanFrame;

CanFrame frame(std::uint32_t id, std::uint8_t dlc) {
  CanFrame f;
  f.id = id;
  f.dlc = dlc;
  return f;
}

// A data frame on a standard identifier (no RTR, no extended ID).
bool plain(const CanFrame& f, std::uint32_t id) { return f.id == id && !f.extended && !f.rtr; }

void put_u16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v & 0xFFu);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void put_u32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xFFu);
}
std::uint16_t get_u16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
std::uint32_t get_u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
// Two's complement reinterpretation (well defined since C++20).
std::int16_t as_i16(std::uint16_t v) { return static_cast<std::int16_t>(v); }
std::int32_t as_i32(std::uint32_t v) { return static_cast<std::int32_t>(v); }

// SDO command bytes (CiA 301 7.2.4.3): ccs/scs in bits 7..5, n (unused bytes) in 3..2,
// e (expedited) bit 1, s (size indicated) bit 0.
constexpr std::uint8_t kCcsDownload = 1u << 5;  // initiate download request
constexpr std::uint8_t kCcsUpload = 2u << 5;    // initiate upload request
constexpr std::uint8_t kScsUpload = 2u << 5;    // initiate upload response
constexpr std::uint8_t kScsDownload = 3u << 5;  // initiate download response
constexpr std::uint8_t kCsAbort = 4u << 5;
constexpr std::uint8_t kExpedited = 0x02;
constexpr std::uint8_t kSizeIndicated = 0x01;

std::uint8_t expedited_command(std::uint8_t cs, std::uint8_t size) {
  const std::uint8_t n = static_cast<std::uint8_t>(4u - size);
  return static_cast<std::uint8_t>(cs | (n << 2) | kExpedited | kSizeIndicated);
}

CanFrame sdo_frame(std::uint32_t cob, std::uint8_t command, std::uint16_t index, std::uint8_t sub) {
  CanFrame f = frame(cob, 8);
  f.data[0] = command;
  put_u16(&f.data[1], index);
  f.data[3] = sub;
  return f;
}

std::uint8_t clamp_size(std::uint8_t size) {
  return size < 1 ? std::uint8_t{1} : (size > 4 ? std::uint8_t{4} : size);
}

std::uint32_t masked(std::uint32_t value, std::uint8_t size) {
  return size >= 4 ? value : value & ((1u << (8u * size)) - 1u);
}

// Common part of both directions; `cs_data` is the specifier of an expedited data transfer
// (download request / upload response), `cs_plain` the one without data (upload request /
// download response).
bool decode_sdo(const CanFrame& f, std::uint32_t cob, std::uint8_t cs_data, std::uint8_t cs_plain,
                SdoKind data_kind, SdoKind plain_kind, SdoMessage& m) {
  if (!plain(f, cob) || f.dlc != 8) return false;
  m = SdoMessage{};
  m.command = f.data[0];
  m.index = get_u16(&f.data[1]);
  m.subindex = f.data[3];
  const std::uint8_t cs = static_cast<std::uint8_t>(m.command & 0xE0u);
  if (cs == kCsAbort) {
    m.kind = SdoKind::kAbort;
    m.abort_code = get_u32(&f.data[4]);
  } else if (cs == cs_data && (m.command & kExpedited) != 0) {
    m.kind = data_kind;
    // Size not indicated (s = 0): all four bytes (CiA 301 allows it).
    m.size = (m.command & kSizeIndicated) != 0
                 ? static_cast<std::uint8_t>(4u - ((m.command >> 2) & 0x03u))
                 : std::uint8_t{4};
    m.value = masked(get_u32(&f.data[4]), m.size);
  } else if (m.command == cs_plain) {
    m.kind = plain_kind;
  } else {
    m.kind = SdoKind::kUnsupported;  // segmented or block transfer
  }
  return true;
}

}  // namespace

// NMT module control (CiA 301 7.2.8.3.1): COB-ID 0x000, 2 bytes [command specifier, node-ID].
CanFrame nmt_frame(NmtCommand command, std::uint8_t node) {
  CanFrame f = frame(kCobNmt, 2);
  f.data[0] = static_cast<std::uint8_t>(command);
  f.data[1] = node;
  return f;
}

bool decode_nmt(const CanFrame& f, NmtCommand& command, std::uint8_t& node) {
  if (!plain(f, kCobNmt) || f.dlc != 2) return false;
  switch (f.data[0]) {
    case 0x01:
    case 0x02:
    case 0x80:
    case 0x81:
    case 0x82:
      command = static_cast<NmtCommand>(f.data[0]);
      node = f.data[1];
      return true;
    default: return false;
  }
}

// SYNC (CiA 301 7.2.5): COB-ID 0x080, no data.
CanFrame sync_frame() { return frame(kCobSync, kSyncBytes); }
bool is_sync(const CanFrame& f) { return plain(f, kCobSync) && f.dlc <= 1; }

// Heartbeat / boot-up (CiA 301 7.2.8.3.2): COB-ID 0x700+node, 1 byte NMT state.
CanFrame heartbeat_frame(std::uint8_t node, NmtState state) {
  CanFrame f = frame(kCobHeartbeat + node, 1);
  f.data[0] = static_cast<std::uint8_t>(state);
  return f;
}

bool decode_heartbeat(const CanFrame& f, std::uint8_t node, NmtState& state) {
  if (!plain(f, kCobHeartbeat + node) || f.dlc != 1) return false;
  const std::uint8_t s = f.data[0] & 0x7Fu;  // bit 7: toggle bit of node guarding, unused
  if (s != 0x00 && s != 0x04 && s != 0x05 && s != 0x7F) return false;
  state = static_cast<NmtState>(s);
  return true;
}

// EMCY (CiA 301 7.2.7): COB-ID 0x080+node, [error code lo, hi, error register, 5 x 0].
CanFrame emcy_frame(std::uint8_t node, std::uint16_t error_code, std::uint8_t error_register) {
  CanFrame f = frame(kCobEmcy + node, 8);
  put_u16(&f.data[0], error_code);
  f.data[2] = error_register;
  return f;
}

bool decode_emcy(const CanFrame& f, std::uint8_t node, std::uint16_t& error_code,
                 std::uint8_t& error_register) {
  if (node == 0 || !plain(f, kCobEmcy + node) || f.dlc < 3) return false;
  error_code = get_u16(&f.data[0]);
  error_register = f.data[2];
  return true;
}

// RPDO1 0x200+node: controlword 0x6040 | target torque 0x6071.
CanFrame encode_rpdo1(std::uint8_t node, const Rpdo1& pdo) {
  CanFrame f = frame(kCobRpdo1 + node, kRpdo1Bytes);
  put_u16(&f.data[0], pdo.controlword);
  put_u16(&f.data[2], static_cast<std::uint16_t>(pdo.target_torque));
  return f;
}

bool decode_rpdo1(const CanFrame& f, std::uint8_t node, Rpdo1& pdo) {
  if (!plain(f, kCobRpdo1 + node) || f.dlc != 4) return false;  // CiA 301: length must match
  pdo.controlword = get_u16(&f.data[0]);
  pdo.target_torque = as_i16(get_u16(&f.data[2]));
  return true;
}

// TPDO1 0x180+node: statusword 0x6041 | position actual 0x6064 | torque actual 0x6077.
CanFrame encode_tpdo1(std::uint8_t node, const Tpdo1& pdo) {
  CanFrame f = frame(kCobTpdo1 + node, kTpdo1Bytes);
  put_u16(&f.data[0], pdo.statusword);
  put_u32(&f.data[2], static_cast<std::uint32_t>(pdo.position_actual));
  put_u16(&f.data[6], static_cast<std::uint16_t>(pdo.torque_actual));
  return f;
}

bool decode_tpdo1(const CanFrame& f, std::uint8_t node, Tpdo1& pdo) {
  if (!plain(f, kCobTpdo1 + node) || f.dlc != 8) return false;
  pdo.statusword = get_u16(&f.data[0]);
  pdo.position_actual = as_i32(get_u32(&f.data[2]));
  pdo.torque_actual = as_i16(get_u16(&f.data[6]));
  return true;
}

// TPDO2 0x280+node: velocity actual 0x606C.
CanFrame encode_tpdo2(std::uint8_t node, const Tpdo2& pdo) {
  CanFrame f = frame(kCobTpdo2 + node, kTpdo2Bytes);
  put_u32(&f.data[0], static_cast<std::uint32_t>(pdo.velocity_actual));
  return f;
}

bool decode_tpdo2(const CanFrame& f, std::uint8_t node, Tpdo2& pdo) {
  if (!plain(f, kCobTpdo2 + node) || f.dlc != 4) return false;
  pdo.velocity_actual = as_i32(get_u32(&f.data[0]));
  return true;
}

std::int16_t torque_to_per_mille(float tau_Nm, float rated_torque_Nm) {
  if (!(rated_torque_Nm > 0.0f) || std::isnan(tau_Nm)) return 0;
  float pm = tau_Nm * (1000.0f / rated_torque_Nm);
  if (pm > 32767.0f) pm = 32767.0f;  // also catches +Inf
  if (pm < -32768.0f) pm = -32768.0f;
  return static_cast<std::int16_t>(std::lround(pm));
}

float per_mille_to_torque(std::int16_t per_mille, float rated_torque_Nm) {
  return static_cast<float>(per_mille) * (rated_torque_Nm / 1000.0f);
}

CanFrame sdo_download_request(std::uint8_t node, std::uint16_t index, std::uint8_t sub,
                              std::uint32_t value, std::uint8_t size) {
  size = clamp_size(size);
  CanFrame f = sdo_frame(kCobSdoRx + node, expedited_command(kCcsDownload, size), index, sub);
  put_u32(&f.data[4], masked(value, size));
  return f;
}

CanFrame sdo_upload_request(std::uint8_t node, std::uint16_t index, std::uint8_t sub) {
  return sdo_frame(kCobSdoRx + node, kCcsUpload, index, sub);
}

CanFrame sdo_download_response(std::uint8_t node, std::uint16_t index, std::uint8_t sub) {
  return sdo_frame(kCobSdoTx + node, kScsDownload, index, sub);
}

CanFrame sdo_upload_response(std::uint8_t node, std::uint16_t index, std::uint8_t sub,
                             std::uint32_t value, std::uint8_t size) {
  size = clamp_size(size);
  CanFrame f = sdo_frame(kCobSdoTx + node, expedited_command(kScsUpload, size), index, sub);
  put_u32(&f.data[4], masked(value, size));
  return f;
}

CanFrame sdo_abort(std::uint32_t cob_id, std::uint16_t index, std::uint8_t sub,
                   std::uint32_t abort_code) {
  CanFrame f = sdo_frame(cob_id, kCsAbort, index, sub);
  put_u32(&f.data[4], abort_code);
  return f;
}

bool decode_sdo_request(const CanFrame& f, std::uint8_t node, SdoMessage& msg) {
  return decode_sdo(f, kCobSdoRx + node, kCcsDownload, kCcsUpload, SdoKind::kDownload,
                    SdoKind::kUpload, msg);
}

bool decode_sdo_response(const CanFrame& f, std::uint8_t node, SdoMessage& msg) {
  return decode_sdo(f, kCobSdoTx + node, kScsUpload, kScsDownload, SdoKind::kUploadResponse,
                    SdoKind::kDownloadResponse, msg);
}

}  // namespace jtf::canopen
