#include "tracking/bin_set.h"

namespace gw {

Status BinSet::Init(std::size_t max_keys, Arena& arena) {
  if (max_keys == 0 || max_keys > (std::size_t{1} << 24)) {
    return InvalidArgument("bin set: max_keys must be in [1, 2^24], got %zu", max_keys);
  }
  std::size_t slots = 1;
  while (slots < 2 * max_keys) slots <<= 1;
  std::span<BinKey> keys;
  std::span<std::uint32_t> stamps;
  GW_RETURN_IF_ERROR(arena.Allocate(slots, keys));
  GW_RETURN_IF_ERROR(arena.Allocate(slots, stamps));  // value-initialised: all 0, i.e. empty
  keys_ = keys;
  stamps_ = stamps;
  mask_ = slots - 1;
  max_keys_ = max_keys;
  size_ = 0;
  generation_ = 1;
  return Status::Ok();
}

void BinSet::Clear() {
  size_ = 0;
  ++generation_;
  if (generation_ == 0) {  // wrapped: stale stamps could equal a future generation
    for (std::uint32_t& s : stamps_) s = 0;
    generation_ = 1;
  }
}

BinInsert BinSet::Insert(const BinKey& key) {
  // FNV-1a over the six words, then a murmur3 finaliser to spread neighbouring bins.
  std::uint64_t h = 1469598103934665603ULL;
  for (std::int32_t c : key.c) {
    h ^= static_cast<std::uint32_t>(c);
    h *= 1099511628211ULL;
  }
  h ^= h >> 33u;
  h *= 0xff51afd7ed558ccdULL;
  h ^= h >> 33u;
  std::size_t i = static_cast<std::size_t>(h) & mask_;
  while (stamps_[i] == generation_) {
    if (keys_[i] == key) return BinInsert::kPresent;
    i = (i + 1) & mask_;
  }
  if (size_ == max_keys_) return BinInsert::kFull;
  stamps_[i] = generation_;
  keys_[i] = key;
  ++size_;
  return BinInsert::kNew;
}

}  // namespace gw
