#include "firmware/cia402/cia402_master.hpp"

namespace jtf::cia402 {
namespace {

using namespace jtf::canopen;

constexpr std::uint32_t kDrainFrames = 64;  // stale frames discarded before NMT reset node

// The set-up SDOs, in order (see the header). The heartbeat steps' values come from the
// configuration (setup_value()).
struct SetupStep {
  bool upload;
  std::uint16_t index;
  std::uint8_t sub;
  std::uint32_t value;
  std::uint8_t size;
};
constexpr std::uint8_t kStepDeviceType = 0, kStepProducer = 1, kStepConsumer = 2,
                       kStepModeDisplay = 4, kStepRatedTorque = 5;
constexpr SetupStep kSetup[] = {
    {true, kObjDeviceType, 0, 0, 0},          // 0x1000:00 device type (UINT32)
    {false, kObjHeartbeatProducer, 0, 0, 2},  // 0x1017:00 producer heartbeat time (UINT16)
    {false, kObjHeartbeatConsumer, 1, 0, 4},  // 0x1016:01 consumer heartbeat time (UINT32)
    {false, kObjModesOfOperation, 0,          // 0x6060:00 modes of operation (INT8) = CST
     static_cast<std::uint8_t>(kModeCyclicSyncTorque), 1},
    {true, kObjModesDisplay, 0, 0, 0},  // 0x6061:00 modes of operation display
    {true, kObjRatedTorque, 0, 0, 0},   // 0x6076:00 motor rated torque (UINT32 mN·m)
};
constexpr std::uint8_t kSetupSteps = sizeof(kSetup) / sizeof(kSetup[0]);

std::uint32_t setup_value(const MasterConfig& c, std::uint8_t step) {
  if (step == kStepProducer) return c.heartbeat_producer_ms;
  if (step == kStepConsumer) return heartbeat_consumer_entry(c.master_node_id, c.drive_consumer_ms);
  return kSetup[step].value;
}

bool is_fault(PowerState s) {
  return s == PowerState::kFault || s == PowerState::kFaultReactionActive;
}

}  // namespace

const char* to_string(MasterFault fault) {
  switch (fault) {
    case MasterFault::kNone: return "none";
    case MasterFault::kDrive: return "drive fault";
    case MasterFault::kHeartbeat: return "heartbeat timeout";
    case MasterFault::kNmtState: return "drive not operational";
    case MasterFault::kBootTimeout: return "no boot-up";
    case MasterFault::kSdo: return "set-up SDO failed";
    case MasterFault::kMode: return "mode display is not CST";
    case MasterFault::kDevice: return "not a CiA 402 drive / rated torque 0";
    case MasterFault::kStartTimeout: return "no TPDO after NMT start";
    case MasterFault::kEnableTimeout: return "operation enabled not reached";
    case MasterFault::kPdoTimeout: return "TPDO timeout";
    case MasterFault::kBusOff: return "bus-off";
  }
  return "?";
}

const char* to_string(MasterPhase phase) {
  switch (phase) {
    case MasterPhase::kIdle: return "idle";
    case MasterPhase::kReset: return "reset";
    case MasterPhase::kWaitBoot: return "wait boot-up";
    case MasterPhase::kConfigure: return "configure";
    case MasterPhase::kStart: return "start";
    case MasterPhase::kRun: return "run";
    case MasterPhase::kFault: return "fault";
  }
  return "?";
}

Cia402Master::Cia402Master(hal::CanBus& bus, const MasterConfig& config)
    : bus_(bus), config_(config) {
  sdo_.configure(config_.node_id, config_.sdo_timeout_ticks);
  // master_heartbeat_ms in ticks, rounded to nearest, at least 1 (64-bit: no overflow).
  const std::uint64_t ticks =
      (std::uint64_t{config_.master_heartbeat_ms} * config_.tick_rate_Hz + 500u) / 1000u;
  own_heartbeat_period_ticks_ =
      config_.master_heartbeat_ms == 0 ? 0u : static_cast<std::uint32_t>(ticks < 1u ? 1u : ticks);
}

void Cia402Master::start() {
  phase_ = MasterPhase::kReset;
  faults_ = 0;
  wait_ticks_ = 0;
  setup_step_ = 0;
  boot_seen_ = false;
  cyclic_ = false;
  heartbeat_armed_ = false;
  have_tpdo_ = false;
  reset_pending_ = false;
  statusword_ = 0;
  rated_torque_Nm_ = 0.0f;
  drive_nmt_ = NmtState::kBootUp;
  sdo_abort_code_ = 0;
  sdo_abort_index_ = 0;
  sdo_abort_sub_ = 0;
  own_heartbeat_ticks_ = 0;
  sdo_.configure(config_.node_id, config_.sdo_timeout_ticks);
}

// The master's heartbeat (CiA 301 7.2.8.3.2.1): 0x700 + its node-ID [operational], one period
// after start() and every period from then on.
void Cia402Master::produce_heartbeat() {
  if (own_heartbeat_period_ticks_ == 0 || ++own_heartbeat_ticks_ < own_heartbeat_period_ticks_)
    return;
  own_heartbeat_ticks_ = 0;
  send(heartbeat_frame(config_.master_node_id, NmtState::kOperational));
}

void Cia402Master::stop() {
  if (phase_ == MasterPhase::kIdle) return;
  if (cyclic_) {
    Rpdo1 pdo;
    pdo.controlword = kCwShutdown;  // T8 from operation enabled; the torque off first
    pdo.target_torque = 0;
    send(encode_rpdo1(config_.node_id, pdo));
    last_rpdo_ = pdo;
    send(sync_frame());  // the drive acts on the RPDO at this SYNC
  }
  send(nmt_frame(NmtCommand::kStop, config_.node_id));  // NMT 0x000 [0x02, node]
  phase_ = MasterPhase::kIdle;
  cyclic_ = false;
  heartbeat_armed_ = false;
  sdo_.acknowledge();
}

void Cia402Master::fault_reset() {
  if (faults_ == bit(MasterFault::kDrive) && phase_ == MasterPhase::kRun) {
    reset_pending_ = true;
    reset_ticks_ = 0;
  } else if (faults_ != bit(MasterFault::kNone) || phase_ == MasterPhase::kFault) {
    start();
  }
}

bool Cia402Master::available() const {
  return phase_ == MasterPhase::kRun && faults_ == bit(MasterFault::kNone) &&
         request_ == DriveRequest::kOperationEnabled &&
         power_state() == PowerState::kOperationEnabled;
}

hal::MotorStatus Cia402Master::status() const {
  const std::uint16_t lost_bits = bit(MasterFault::kHeartbeat) | bit(MasterFault::kPdoTimeout);
  hal::MotorStatus s;
  s.ready = phase_ == MasterPhase::kRun;
  s.enabled = available();
  s.lost = (faults_ & lost_bits) != 0;
  // A drive fault whose reset is pending (fault_reset()) is not reported: the reset was asked
  // for, and a fault that outlives it is reported again when the reset gives up.
  const std::uint16_t resetting = reset_pending_ ? bit(MasterFault::kDrive) : 0;
  s.fault = (faults_ & ~lost_bits & ~resetting) != 0;
  s.fault_code = last_emcy_code_;
  s.has_torque = phase_ == MasterPhase::kRun;
  s.tau_measured_Nm = s.has_torque ? torque_actual_Nm() : 0.0f;
  return s;
}

float Cia402Master::torque_actual_Nm() const {
  return per_mille_to_torque(torque_actual_pm_, rated_torque_Nm_);
}

void Cia402Master::fail(MasterFault fault) {
  faults_ = static_cast<std::uint16_t>(faults_ | bit(fault));
  if (fault != MasterFault::kDrive) phase_ = MasterPhase::kFault;
}

void Cia402Master::send(const hal::CanFrame& frame) {
  const hal::CanStatus status = bus_.send(frame);
  if (status == hal::CanStatus::kBusOff)
    fail(MasterFault::kBusOff);
  else if (status != hal::CanStatus::kOk)
    ++tx_errors_;
}

void Cia402Master::tick() {
  if (phase_ == MasterPhase::kIdle) return;
  produce_heartbeat();
  if (phase_ == MasterPhase::kReset) {
    hal::CanFrame stale;
    for (std::uint32_t i = 0; i < kDrainFrames && bus_.receive(stale) == hal::CanStatus::kOk; ++i) {
    }
    phase_ = MasterPhase::kWaitBoot;
    wait_ticks_ = 0;
    send(nmt_frame(NmtCommand::kResetNode, config_.node_id));  // NMT 0x000 [0x81, node]
    return;
  }

  hal::CanFrame frame;
  for (std::uint32_t i = 0; i < config_.max_rx_frames_per_tick; ++i) {
    if (bus_.receive(frame) != hal::CanStatus::kOk) break;
    intake(frame);
  }
  sdo_.tick(bus_);
  if (heartbeat_armed_ && ++heartbeat_ticks_ > config_.heartbeat_timeout_ticks) {
    heartbeat_armed_ = false;
    fail(MasterFault::kHeartbeat);
  }

  switch (phase_) {
    case MasterPhase::kWaitBoot:
      if (boot_seen_) {
        phase_ = MasterPhase::kConfigure;
        wait_ticks_ = 0;
        configure_step();
      } else if (++wait_ticks_ > config_.response_timeout_ticks) {
        fail(MasterFault::kBootTimeout);
      }
      break;
    case MasterPhase::kConfigure: configure_step(); break;
    case MasterPhase::kStart:
      if (have_tpdo_) {
        phase_ = MasterPhase::kRun;
        wait_ticks_ = 0;
        tpdo_ticks_ = 0;
        run_step();
      } else if (++wait_ticks_ > config_.response_timeout_ticks) {
        fail(MasterFault::kStartTimeout);
      }
      break;
    case MasterPhase::kRun: run_step(); break;
    default: break;
  }
  // The drive cycle: every cycle_ticks ticks (the torque commanded last goes out then).
  if (cyclic_ && ++cycle_phase_ >= config_.cycle_ticks) {
    cycle_phase_ = 0;
    send_cyclic();
  }
}

void Cia402Master::intake(const hal::CanFrame& frame) {
  const std::uint8_t node = config_.node_id;
  if (sdo_.on_frame(bus_, frame)) return;
  NmtState nmt;
  if (decode_heartbeat(frame, node, nmt)) {
    on_heartbeat(nmt);
    return;
  }
  std::uint16_t emcy_code = 0;
  std::uint8_t error_register = 0;
  if (decode_emcy(frame, node, emcy_code, error_register)) {
    last_emcy_code_ = emcy_code;
    return;
  }
  if (!cyclic_) return;  // PDOs only count after NMT start
  Tpdo1 t1;
  Tpdo2 t2;
  if (decode_tpdo1(frame, node, t1))
    on_tpdo1(t1);
  else if (decode_tpdo2(frame, node, t2))
    velocity_counts_s_ = t2.velocity_actual;
}

void Cia402Master::on_heartbeat(NmtState state) {
  heartbeat_ticks_ = 0;
  drive_nmt_ = state;
  if (state == NmtState::kBootUp) {
    if (phase_ == MasterPhase::kWaitBoot)
      boot_seen_ = true;
    else if (phase_ == MasterPhase::kConfigure || phase_ == MasterPhase::kStart ||
             phase_ == MasterPhase::kRun)
      fail(MasterFault::kNmtState);  // the drive rebooted under us
  } else if (phase_ == MasterPhase::kRun && state != NmtState::kOperational) {
    fail(MasterFault::kNmtState);
  }
}

void Cia402Master::on_tpdo1(const Tpdo1& pdo) {
  statusword_ = pdo.statusword;
  torque_actual_pm_ = pdo.torque_actual;
  if (!have_tpdo_) {
    position_counts_ = pdo.position_actual;
  } else {
    // The INT32 position wraps; the difference modulo 2^32 is the motion since the last TPDO.
    position_counts_ += static_cast<std::int32_t>(static_cast<std::uint32_t>(pdo.position_actual) -
                                                  static_cast<std::uint32_t>(last_position_raw_));
  }
  last_position_raw_ = pdo.position_actual;
  have_tpdo_ = true;
  tpdo_ticks_ = 0;
}

void Cia402Master::configure_step() {
  const SdoStatus status = sdo_.status();
  if (status == SdoStatus::kBusy) return;
  if (status == SdoStatus::kAborted || status == SdoStatus::kTimedOut) {
    sdo_abort_code_ = sdo_.abort_code();
    sdo_abort_index_ = sdo_.index();
    sdo_abort_sub_ = sdo_.subindex();
    sdo_.acknowledge();
    fail(MasterFault::kSdo);
    return;
  }
  if (status == SdoStatus::kDone) {
    const std::uint32_t v = sdo_.value();
    sdo_.acknowledge();
    switch (setup_step_) {
      case kStepDeviceType:
        if ((v & 0xFFFFu) != kDeviceProfile402) return fail(MasterFault::kDevice);
        break;
      case kStepProducer:
        heartbeat_armed_ = config_.heartbeat_producer_ms > 0;
        heartbeat_ticks_ = 0;
        break;
      case kStepModeDisplay:
        if (static_cast<std::int8_t>(v & 0xFFu) != kModeCyclicSyncTorque)
          return fail(MasterFault::kMode);
        break;
      case kStepRatedTorque:
        if (v == 0) return fail(MasterFault::kDevice);
        rated_torque_Nm_ = static_cast<float>(v) * 0.001f;
        break;
      default: break;
    }
    ++setup_step_;
    wait_ticks_ = 0;
  }
  if (setup_step_ == kSetupSteps) {
    send(nmt_frame(NmtCommand::kStart, config_.node_id));  // NMT 0x000 [0x01, node]
    cyclic_ = true;
    phase_ = MasterPhase::kStart;
    wait_ticks_ = 0;
    return;
  }
  const SetupStep& s = kSetup[setup_step_];
  const bool sent =
      s.upload ? sdo_.upload(bus_, s.index, s.sub)
               : sdo_.download(bus_, s.index, s.sub, setup_value(config_, setup_step_), s.size);
  if (!sent && ++wait_ticks_ > config_.sdo_timeout_ticks) {  // the bus keeps refusing it
    sdo_abort_code_ = kAbortTimeout;
    sdo_abort_index_ = s.index;
    sdo_abort_sub_ = s.sub;
    fail(MasterFault::kSdo);
  }
}

void Cia402Master::run_step() {
  const PowerState s = power_state();
  if (is_fault(s)) {
    faults_ = static_cast<std::uint16_t>(faults_ | bit(MasterFault::kDrive));
  } else if ((faults_ & bit(MasterFault::kDrive)) != 0) {
    faults_ = static_cast<std::uint16_t>(faults_ & ~bit(MasterFault::kDrive));  // reset succeeded
    reset_pending_ = false;
  }
  if (++tpdo_ticks_ > config_.pdo_timeout_ticks * config_.cycle_ticks)  // cycles, in ticks
    return fail(MasterFault::kPdoTimeout);
  // A fault that outlives the reset: give up, bit 7 low again (the next reset is a new edge).
  if (reset_pending_ && ++reset_ticks_ > config_.response_timeout_ticks) reset_pending_ = false;
  if (request_ == DriveRequest::kOperationEnabled && s != PowerState::kOperationEnabled &&
      (faults_ & bit(MasterFault::kDrive)) == 0) {
    if (++wait_ticks_ > config_.enable_timeout_ticks) fail(MasterFault::kEnableTimeout);
  } else {
    wait_ticks_ = 0;
  }
}

// RPDO1 (controlword 0x6040, target torque 0x6071) first, then SYNC 0x080: the drive acts on
// the RPDO at this SYNC and answers with TPDO1 and TPDO2.
void Cia402Master::send_cyclic() {
  Rpdo1 pdo;
  if (phase_ == MasterPhase::kRun) {
    const PowerState s = power_state();
    pdo.controlword =
        reset_pending_ && s == PowerState::kFault ? kCwFaultReset : controlword_for(s, request_);
  } else {
    pdo.controlword = kCwDisableVoltage;
  }
  pdo.target_torque =
      available() ? torque_to_per_mille(commanded_Nm_, rated_torque_Nm_) : std::int16_t{0};
  send(encode_rpdo1(config_.node_id, pdo));
  last_rpdo_ = pdo;
  send(sync_frame());
}

}  // namespace jtf::cia402
