// The parameter store: the last saved configuration, kept in two flash sectors so that a reset
// at any moment of a save never loses it. The configuration is an opaque byte blob (the caller
// serialises it); the store only keeps it whole.
//
// Layout. Each sector is a row of 1 KiB slots, one record per slot, all little-endian:
//   offset 0     u32  magic 0x5046544A (the bytes "JTFP")
//   offset 4     u16  format version, 1
//   offset 6     u16  payload length, 0..kParamMaxPayload (1008)
//   offset 8     u32  sequence number
//   offset 12    the payload; the rest of the slot up to offset 1020 is left erased (0xFF)
//   offset 1020  u32  CRC-32 (IEEE 802.3, reflected, crc32() below) of bytes [0, 12 + length)
// A slot is valid when its header is well formed and its last word holds that CRC. 0xFFFFFFFF,
// the erased word, is never a valid CRC: a save whose CRC would be 0xFFFFFFFF takes the next
// sequence number instead (its CRC then differs, CRC-32 detects every burst of <= 32 bits).
//
// A save programs the header, then the payload, then the CRC word: the CRC is the commit (until
// it is programmed the slot ends in an erased word, never valid; a record missing any other word
// does not match its CRC either, but for a 2^-32 chance). The new record goes into the first slot
// after the last non-blank slot of the sector holding the latest record; when that sector is full,
// into slot 0 of the other sector, erased first. So a save never touches the words of the latest
// valid record: cut anywhere, a restart finds the old record (the new one has no matching CRC yet)
// or the new one (complete, with a higher sequence number). The older sector is left as it is,
// outdated by the sequence number, until a save needs it again. A slot is only ever written when it
// is blank (checked before), so nothing is programmed over data: a partial record left by a cut is
// skipped, not reused. Flash wear: one erase per 16 saves of a 16 KB sector (16 slots).
//
// load() and save() scan both sectors each time (no cached state: every call is a restart);
// every loop is bounded by the sector size. Sequence numbers are 32-bit and compared in serial
// number arithmetic (RFC 1982: a is newer than b when int32(a - b) > 0), so they may wrap: all
// records present are at most 2 x 128 saves apart, far inside the 2^31 window.
//
// Saving erases flash: only while the servo is disabled (see flash_controller.hpp).
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/stm32f405/flash_device.hpp"

namespace jtf::hal::stm32f405 {

inline constexpr std::uint32_t kParamSlotBytes = 1024;
inline constexpr std::uint32_t kParamHeaderBytes = 12;
inline constexpr std::uint32_t kParamCrcOffset = kParamSlotBytes - 4;
inline constexpr std::size_t kParamMaxPayload = kParamCrcOffset - kParamHeaderBytes;  // 1008
inline constexpr std::uint32_t kParamMagic = 0x5046544A;
inline constexpr std::uint16_t kParamFormatVersion = 1;

// CRC-32 of IEEE 802.3 (zlib, PNG): polynomial 0xEDB88320 reflected, initial value and final
// XOR 0xFFFFFFFF. crc32("123456789") == 0xCBF43926.
class Crc32 {
 public:
  void update(std::span<const std::uint8_t> bytes);
  std::uint32_t value() const { return ~state_; }

 private:
  std::uint32_t state_ = 0xFFFFFFFF;
};
std::uint32_t crc32(std::span<const std::uint8_t> bytes);

// Which two sectors hold the store. The board uses sectors 2 and 3 (16 KB each, 0x08008000 to
// 0x0800FFFF): small, so an erase is short, and clear of sectors 0-1 where the vector table and
// the start of the code live. The firmware's linker script must leave them out of the image.
struct ParamSectors {
  std::uint32_t first = 2;
  std::uint32_t second = 3;
};

enum class StoreStatus : std::uint8_t {
  kOk,
  kEmpty,            // load: both sectors are blank, nothing was ever saved
  kNoValidRecord,    // load: there are records (or garbage), none complete with its CRC
  kPayloadTooLarge,  // save: more than kParamMaxPayload bytes
  kBufferTooSmall,   // load: the latest payload does not fit; `length` says how long it is
  kBadSectors,       // the sectors are not two distinct sectors of the chip
  kFlashError,       // the device answered `flash`
  kVerifyError,      // what was read back is not what was written
};

struct LoadResult {
  StoreStatus status = StoreStatus::kOk;
  FlashStatus flash = FlashStatus::kOk;
  std::size_t length = 0;      // payload bytes (kOk, kBufferTooSmall)
  std::uint32_t sequence = 0;  // of the record loaded
};

struct SaveResult {
  StoreStatus status = StoreStatus::kOk;
  FlashStatus flash = FlashStatus::kOk;
  std::uint32_t sequence = 0;  // of the record written
  std::uint32_t sector = 0;    // the chip's sector number it went to
  std::uint32_t slot = 0;      // its slot in that sector
  bool erased = false;         // the save erased that sector first
};

class ParamStore {
 public:
  explicit ParamStore(FlashDevice& flash, ParamSectors sectors = {})
      : flash_(flash), sectors_(sectors) {}

  // The payload of the valid record with the highest sequence number, copied to the front of
  // `payload`.
  LoadResult load(std::span<std::uint8_t> payload);
  // Writes `payload` as a new record (sequence number: the latest + 1, or 1 on empty flash).
  SaveResult save(std::span<const std::uint8_t> payload);

 private:
  struct Scan;
  FlashStatus scan(Scan& result);

  FlashDevice& flash_;
  ParamSectors sectors_;
};

}  // namespace jtf::hal::stm32f405
