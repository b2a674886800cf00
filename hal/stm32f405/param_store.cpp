// The parameter store (param_store.hpp): scanning the slots, choosing where a save goes,
// writing it with the CRC word last.
#include "hal/stm32f405/param_store.hpp"

#include <array>

#include "hal/stm32f405/registers/flash.hpp"

namespace jtf::hal::stm32f405 {
namespace {

constexpr std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int bit = 0; bit < 8; ++bit) c = (c & 1u) != 0 ? (c >> 1) ^ 0xEDB88320u : c >> 1;
    table[i] = c;
  }
  return table;
}
constexpr std::array<std::uint32_t, 256> kCrcTable = make_crc_table();

constexpr std::uint32_t kErased = 0xFFFFFFFF;
constexpr std::size_t kChunk = 64;  // bytes read at a time while scanning (stack buffer)

std::uint32_t load_le32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}
void store_le32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

bool newer(std::uint32_t a, std::uint32_t b) { return static_cast<std::int32_t>(a - b) > 0; }

enum class SlotKind : std::uint8_t { kBlank, kValid, kOther };

struct Slot {
  SlotKind kind = SlotKind::kBlank;
  std::uint32_t sequence = 0;
  std::size_t length = 0;
  std::uint32_t crc = 0;
};

struct Header {
  std::uint32_t sequence = 0;
  std::size_t length = 0;
};

bool parse_header(const std::uint8_t* h, Header& header) {
  const auto version = static_cast<std::uint16_t>(h[4] | h[5] << 8);
  header.length = static_cast<std::size_t>(h[6] | h[7] << 8);
  header.sequence = load_le32(h + 8);
  return load_le32(h) == kParamMagic && version == kParamFormatVersion &&
         header.length <= kParamMaxPayload;
}

FlashStatus read_word(FlashDevice& flash, std::uint32_t address, std::uint32_t& word) {
  std::array<std::uint8_t, 4> bytes{};
  const FlashStatus status = flash.read(address, bytes);
  word = load_le32(bytes.data());
  return status;
}

// Reads [address, address + bytes) in chunks, handing each to `use`; bounded by `bytes`.
template <class Use>
FlashStatus read_chunks(FlashDevice& flash, std::uint32_t address, std::size_t bytes, Use use) {
  std::array<std::uint8_t, kChunk> chunk{};
  for (std::size_t done = 0; done < bytes;) {
    const std::size_t n = bytes - done < kChunk ? bytes - done : kChunk;
    const std::span<std::uint8_t> part(chunk.data(), n);
    const FlashStatus status = flash.read(address + static_cast<std::uint32_t>(done), part);
    if (status != FlashStatus::kOk) return status;
    use(std::span<const std::uint8_t>(part));
    done += n;
  }
  return FlashStatus::kOk;
}

FlashStatus classify(FlashDevice& flash, std::uint32_t address, Slot& slot) {
  std::array<std::uint8_t, kParamHeaderBytes> head{};
  FlashStatus status = flash.read(address, head);
  if (status != FlashStatus::kOk) return status;
  Header header;
  if (parse_header(head.data(), header)) {
    Crc32 crc;
    crc.update(head);
    status = read_chunks(flash, address + kParamHeaderBytes, header.length,
                         [&crc](std::span<const std::uint8_t> part) { crc.update(part); });
    if (status != FlashStatus::kOk) return status;
    std::uint32_t stored = 0;
    status = read_word(flash, address + kParamCrcOffset, stored);
    if (status != FlashStatus::kOk) return status;
    const bool valid = stored == crc.value() && stored != kErased;
    slot = {valid ? SlotKind::kValid : SlotKind::kOther, header.sequence, header.length, stored};
    return FlashStatus::kOk;
  }
  bool blank = true;
  status = read_chunks(flash, address, kParamSlotBytes, [&blank](std::span<const std::uint8_t> p) {
    for (const std::uint8_t b : p) blank = blank && b == 0xFF;
  });
  slot = {blank ? SlotKind::kBlank : SlotKind::kOther, 0, 0, 0};
  return status;
}

std::uint32_t slots_in(std::uint32_t sector) {
  return registers::sector(sector).bytes / kParamSlotBytes;
}
std::uint32_t slot_address(std::uint32_t sector, std::uint32_t slot) {
  return registers::sector(sector).address + slot * kParamSlotBytes;
}

}  // namespace

void Crc32::update(std::span<const std::uint8_t> bytes) {
  for (const std::uint8_t b : bytes) state_ = kCrcTable[(state_ ^ b) & 0xFFu] ^ (state_ >> 8);
}

std::uint32_t crc32(std::span<const std::uint8_t> bytes) {
  Crc32 crc;
  crc.update(bytes);
  return crc.value();
}

// What a scan of both sectors found.
struct ParamStore::Scan {
  std::array<std::uint32_t, 2> sector{};     // the chip's sector numbers
  std::array<std::uint32_t, 2> free_slot{};  // first slot after the last non-blank one
  bool any_record = false;                   // some slot is not blank
  bool found = false;                        // a valid record exists; the latest:
  std::uint32_t side = 0;                    //   in sector[side]
  std::uint32_t slot = 0;
  Slot latest;
};

FlashStatus ParamStore::scan(Scan& result) {
  result = Scan{};
  result.sector = {sectors_.first, sectors_.second};
  for (std::uint32_t side = 0; side < 2; ++side) {
    const std::uint32_t sector = result.sector[side];
    const std::uint32_t slots = slots_in(sector);
    for (std::uint32_t i = 0; i < slots; ++i) {
      Slot slot;
      const FlashStatus status = classify(flash_, slot_address(sector, i), slot);
      if (status != FlashStatus::kOk) return status;
      if (slot.kind == SlotKind::kBlank) continue;
      result.any_record = true;
      result.free_slot[side] = i + 1;
      if (slot.kind == SlotKind::kValid &&
          (!result.found || newer(slot.sequence, result.latest.sequence))) {
        result.found = true;
        result.side = side;
        result.slot = i;
        result.latest = slot;
      }
    }
  }
  return FlashStatus::kOk;
}

namespace {
bool sectors_ok(ParamSectors s) {
  return s.first != s.second && slots_in(s.first) > 0 && slots_in(s.second) > 0;
}
}  // namespace

LoadResult ParamStore::load(std::span<std::uint8_t> payload) {
  LoadResult result;
  if (!sectors_ok(sectors_)) return {StoreStatus::kBadSectors, FlashStatus::kOk, 0, 0};
  Scan found;
  result.flash = scan(found);
  if (result.flash != FlashStatus::kOk) return {StoreStatus::kFlashError, result.flash, 0, 0};
  if (!found.found) {
    result.status = found.any_record ? StoreStatus::kNoValidRecord : StoreStatus::kEmpty;
    return result;
  }
  result.length = found.latest.length;
  result.sequence = found.latest.sequence;
  if (payload.size() < result.length) {
    result.status = StoreStatus::kBufferTooSmall;
    return result;
  }
  // Copy the payload and check it against the CRC once more: what is returned is what matched.
  const std::uint32_t address = slot_address(found.sector[found.side], found.slot);
  std::array<std::uint8_t, kParamHeaderBytes> head{};
  const std::span<std::uint8_t> out = payload.first(result.length);
  result.flash = flash_.read(address, head);
  if (result.flash == FlashStatus::kOk)
    result.flash = flash_.read(address + kParamHeaderBytes, out);
  if (result.flash != FlashStatus::kOk) {
    result.status = StoreStatus::kFlashError;
    return result;
  }
  Crc32 crc;
  crc.update(head);
  crc.update(out);
  result.status = crc.value() == found.latest.crc ? StoreStatus::kOk : StoreStatus::kVerifyError;
  return result;
}

SaveResult ParamStore::save(std::span<const std::uint8_t> payload) {
  SaveResult result;
  if (payload.size() > kParamMaxPayload) {
    result.status = StoreStatus::kPayloadTooLarge;
    return result;
  }
  if (!sectors_ok(sectors_)) {
    result.status = StoreStatus::kBadSectors;
    return result;
  }
  auto fail = [&result](FlashStatus status) {
    result.status = StoreStatus::kFlashError;
    result.flash = status;
    return result;
  };
  Scan found;
  FlashStatus status = scan(found);
  if (status != FlashStatus::kOk) return fail(status);

  // Where: after the latest record in its sector, else slot 0 of the other sector, erased.
  const std::uint32_t side = found.found ? found.side : 0;
  if (found.free_slot[side] < slots_in(found.sector[side])) {
    result.sector = found.sector[side];
    result.slot = found.free_slot[side];
  } else {
    result.sector = found.sector[1 - side];
    result.slot = 0;
    result.erased = true;
    status = flash_.erase_sector(result.sector);
    if (status != FlashStatus::kOk) return fail(status);
  }
  const std::uint32_t address = slot_address(result.sector, result.slot);
  Slot target;
  status = classify(flash_, address, target);
  if (status != FlashStatus::kOk) return fail(status);
  if (target.kind != SlotKind::kBlank) {
    result.status = StoreStatus::kVerifyError;  // the erase did not leave it blank
    return result;
  }

  // The record: header and payload; the CRC over both. Skip a sequence number whose CRC would
  // read as an erased word (the next one's CRC differs: at most 2 tries).
  std::array<std::uint8_t, kParamHeaderBytes> head{};
  store_le32(head.data(), kParamMagic);
  head[4] = static_cast<std::uint8_t>(kParamFormatVersion & 0xFFu);
  head[5] = static_cast<std::uint8_t>(kParamFormatVersion >> 8);
  head[6] = static_cast<std::uint8_t>(payload.size() & 0xFFu);
  head[7] = static_cast<std::uint8_t>(payload.size() >> 8);
  std::uint32_t sequence = found.found ? found.latest.sequence + 1 : 1;
  std::uint32_t crc_value = kErased;
  for (int attempt = 0; attempt < 2 && crc_value == kErased; ++attempt, ++sequence) {
    store_le32(head.data() + 8, sequence);
    Crc32 crc;
    crc.update(head);
    crc.update(payload);
    crc_value = crc.value();
    result.sequence = sequence;
  }

  // Header, payload (the last word padded with erased bytes), the CRC word last.
  for (std::uint32_t i = 0; i < kParamHeaderBytes; i += 4) {
    status = flash_.program_word(address + i, load_le32(head.data() + i));
    if (status != FlashStatus::kOk) return fail(status);
  }
  for (std::size_t i = 0; i < payload.size(); i += 4) {
    std::array<std::uint8_t, 4> word{0xFF, 0xFF, 0xFF, 0xFF};
    for (std::size_t j = 0; j < 4 && i + j < payload.size(); ++j) word[j] = payload[i + j];
    status = flash_.program_word(address + kParamHeaderBytes + static_cast<std::uint32_t>(i),
                                 load_le32(word.data()));
    if (status != FlashStatus::kOk) return fail(status);
  }
  status = flash_.program_word(address + kParamCrcOffset, crc_value);
  if (status != FlashStatus::kOk) return fail(status);

  status = classify(flash_, address, target);
  if (status != FlashStatus::kOk) return fail(status);
  const bool written = target.kind == SlotKind::kValid && target.sequence == result.sequence &&
                       target.length == payload.size();
  result.status = written ? StoreStatus::kOk : StoreStatus::kVerifyError;
  return result;
}

}  // namespace jtf::hal::stm32f405
