#include "firmware/cia402/sdo_client.hpp"

namespace jtf::canopen {

const char* to_string(SdoStatus status) {
  switch (status) {
    case SdoStatus::kIdle: return "idle";
    case SdoStatus::kBusy: return "busy";
    case SdoStatus::kDone: return "done";
    case SdoStatus::kAborted: return "aborted";
    case SdoStatus::kTimedOut: return "timed out";
  }
  return "?";
}

void SdoClient::configure(std::uint8_t node, std::uint32_t timeout_ticks) {
  node_ = node;
  timeout_ticks_ = timeout_ticks;
  status_ = SdoStatus::kIdle;
}

bool SdoClient::start(hal::CanBus& bus, const hal::CanFrame& request, bool upload) {
  if (status_ == SdoStatus::kBusy) return false;
  if (bus.send(request) != hal::CanStatus::kOk) return false;
  status_ = SdoStatus::kBusy;
  upload_ = upload;
  index_ = static_cast<std::uint16_t>(request.data[1] | (request.data[2] << 8));
  sub_ = request.data[3];
  elapsed_ = 0;
  value_ = 0;
  size_ = 0;
  abort_code_ = 0;
  return true;
}

bool SdoClient::download(hal::CanBus& bus, std::uint16_t index, std::uint8_t sub,
                         std::uint32_t value, std::uint8_t size) {
  return start(bus, sdo_download_request(node_, index, sub, value, size), false);
}

bool SdoClient::upload(hal::CanBus& bus, std::uint16_t index, std::uint8_t sub) {
  return start(bus, sdo_upload_request(node_, index, sub), true);
}

// The client aborts the transfer itself: the server is told (abort on 0x600+node) and the
// code is kept.
void SdoClient::fail(hal::CanBus& bus, std::uint32_t code) {
  (void)bus.send(sdo_abort(kCobSdoRx + node_, index_, sub_, code));
  abort_code_ = code;
  status_ = code == kAbortTimeout ? SdoStatus::kTimedOut : SdoStatus::kAborted;
}

bool SdoClient::on_frame(hal::CanBus& bus, const hal::CanFrame& frame) {
  SdoMessage m;
  if (!decode_sdo_response(frame, node_, m)) return false;
  if (status_ != SdoStatus::kBusy) return true;  // a late or stray response: dropped
  if (m.kind == SdoKind::kAbort) {
    // An abort names the object it aborts; one for another object is stale.
    if (m.index != index_ || m.subindex != sub_) return true;
    abort_code_ = m.abort_code;
    status_ = SdoStatus::kAborted;
    return true;
  }
  if (m.index != index_ || m.subindex != sub_) return true;  // stale response: ignored
  const SdoKind expected = upload_ ? SdoKind::kUploadResponse : SdoKind::kDownloadResponse;
  if (m.kind != expected) {
    fail(bus, kAbortBadCommand);  // e.g. a segmented upload response: not supported
    return true;
  }
  value_ = m.value;
  size_ = m.size;
  status_ = SdoStatus::kDone;
  return true;
}

void SdoClient::tick(hal::CanBus& bus) {
  if (status_ != SdoStatus::kBusy) return;
  if (++elapsed_ >= timeout_ticks_) fail(bus, kAbortTimeout);
}

}  // namespace jtf::canopen
