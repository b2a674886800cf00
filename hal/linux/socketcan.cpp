#include "hal/linux/socketcan.hpp"

#include <fcntl.h>
#include <libsocketcan.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

namespace jtf::hal::linux_can {

SocketCan::~SocketCan() {
  if (fd_ >= 0) ::close(fd_);
}

bool SocketCan::open(const std::string& interface, const CanFilter* filters, int filter_count,
                     std::string& error) {
  const auto fail = [&](const char* what) {
    error = interface + ": " + what + ": " + std::strerror(errno);
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    return false;
  };
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) return fail("socket(PF_CAN) (does this kernel have CAN?)");
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, interface.c_str(), IFNAMSIZ - 1);
  if (::ioctl(fd_, SIOCGIFINDEX, &ifr) < 0) return fail("no such interface");
  if (filter_count > 0) {
    std::vector<can_filter> kernel(static_cast<std::size_t>(filter_count));
    for (int i = 0; i < filter_count; ++i) {
      kernel[static_cast<std::size_t>(i)].can_id = filters[i].id;
      kernel[static_cast<std::size_t>(i)].can_mask = filters[i].mask;
    }
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, kernel.data(),
                     static_cast<socklen_t>(kernel.size() * sizeof(can_filter))) < 0)
      return fail("CAN_RAW_FILTER");
  }
  const can_err_mask_t errors = CAN_ERR_MASK;  // every class of error frame
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &errors, sizeof errors) < 0)
    return fail("CAN_RAW_ERR_FILTER");
  const int on = 1;
  if (::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) < 0)
    return fail("SO_TIMESTAMPNS");
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) return fail("bind");
  interface_ = interface;
  return true;
}

CanStatus SocketCan::send(const CanFrame& frame) {
  // An id that does not fit its format would set the kernel's flag bits (an extended id above
  // 29 bits becomes an error frame) or lose its top bits: refused, as the contract says.
  if (fd_ < 0 || !frame_is_valid(frame)) return CanStatus::kError;
  if (bus_off_) return CanStatus::kBusOff;
  can_frame raw{};
  raw.can_id = frame.id | (frame.extended ? CAN_EFF_FLAG : 0u) | (frame.rtr ? CAN_RTR_FLAG : 0u);
  raw.can_dlc = frame.dlc;
  if (!frame.rtr) std::memcpy(raw.data, frame.data, frame.dlc);  // a remote frame has no data
  const ssize_t n = ::write(fd_, &raw, sizeof raw);
  if (n == static_cast<ssize_t>(sizeof raw)) {
    ++stats_.sent;
    return CanStatus::kOk;
  }
  if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS)) {
    ++stats_.send_full;
    return CanStatus::kFull;
  }
  ++stats_.send_errors;
  return CanStatus::kError;
}

CanStatus SocketCan::receive(CanFrame& frame) {
  if (fd_ < 0) return CanStatus::kError;
  for (int attempt = 0; attempt < 64; ++attempt) {  // skip (bounded) error frames
    can_frame raw{};
    iovec iov{&raw, sizeof raw};
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (n < 0)
      return (errno == EAGAIN || errno == EWOULDBLOCK) ? CanStatus::kEmpty : CanStatus::kError;
    if (n != static_cast<ssize_t>(sizeof raw)) continue;  // not a classic frame
    if (raw.can_id & CAN_ERR_FLAG) {
      ++stats_.error_frames;
      if (raw.can_id & CAN_ERR_BUSOFF) {
        if (!bus_off_) ++stats_.bus_off_events;
        bus_off_ = true;
      }
      if (raw.can_id & CAN_ERR_RESTARTED) {
        bus_off_ = false;
        ++stats_.restarts;
      }
      continue;
    }
    frame = CanFrame{};
    frame.extended = (raw.can_id & CAN_EFF_FLAG) != 0;
    frame.rtr = (raw.can_id & CAN_RTR_FLAG) != 0;
    frame.id = raw.can_id & (frame.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
    frame.dlc = raw.can_dlc > 8 ? 8 : raw.can_dlc;
    if (!frame.rtr) std::memcpy(frame.data, raw.data, frame.dlc);
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMPNS) {
        timespec ts;
        std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
        frame.timestamp_ns = static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ull +
                             static_cast<std::uint64_t>(ts.tv_nsec);
      }
    }
    ++stats_.received;
    return CanStatus::kOk;
  }
  return CanStatus::kEmpty;
}

std::string SocketCan::link_state() const {
  int state = 0;
  if (can_get_state(interface_.c_str(), &state) != 0) return "unknown";
  switch (state) {
    case CAN_STATE_ERROR_ACTIVE: return "error-active";
    case CAN_STATE_ERROR_WARNING: return "error-warning";
    case CAN_STATE_ERROR_PASSIVE: return "error-passive";
    case CAN_STATE_BUS_OFF: return "bus-off";
    case CAN_STATE_STOPPED: return "stopped";
    case CAN_STATE_SLEEPING: return "sleeping";
    default: return "unknown";
  }
}

bool SocketCan::restart() {
  if (can_do_restart(interface_.c_str()) != 0) return false;
  bus_off_ = false;
  ++stats_.restarts;
  return true;
}

}  // namespace jtf::hal::linux_can
