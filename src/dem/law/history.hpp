// A contact's history as the contact law declares it, and the store that keeps it for every contact.
//
// A tangential law declares its history as a list of slots, each a 3-vector (kHistorySlots in the law's
// struct, law/contact_law.hpp): the slot's name (the checkpoint names its columns with it) and what happens to it
// when the pair is stored from the other side (a renumbering that swaps i and j: the history is i's relative
// to j, so a relative displacement changes sign). The law itself rotates its slots into the new tangent
// plane when it evaluates the contact (each slot by its own rule), and every slot is reset to zero when the
// contact opens (LAMMPS GRANULAR: size_history with transfer_history and rotation per sub-model; MercuryDPM:
// the interaction owns its history). Everything outside the law (the batches, the flush, the neighbour
// list's rebuild and renumbering, the checkpoint) loops over the slots the law declares and knows no names.
#pragma once

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "types.hpp"

namespace dem {

// The most history vectors a law may declare: the batches hold this many (step/contact_batch.hpp). A law with more
// fails to compile (static_assert in ContactLaw); raising it costs only the batch's memory, not its speed
// (arrays a law does not use are never touched).
inline constexpr int kMaxHistoryVectors = 3;

// What a renumbering that stores the pair (i, j) as (j, i) does to a slot.
enum class OnSwap {
  Negate,  // a quantity of i relative to j (a relative displacement or rotation): it changes sign
  Keep,    // a quantity symmetric in i and j
};

struct HistorySlot {
  const char* name;  // the checkpoint's name for it (and for people): lower case, no spaces
  OnSwap on_swap;
};

// The slots of one law, in the order the law stores them.
struct HistoryLayout {
  std::vector<HistorySlot> slots;
  int vectors() const { return static_cast<int>(slots.size()); }
  int doubles() const { return 3 * vectors(); }
  std::string names() const {  // "a, b"
    std::string s;
    for (const HistorySlot& slot : slots) s += (s.empty() ? "" : ", ") + std::string(slot.name);
    return s;
  }
  bool operator==(const HistoryLayout& o) const {
    if (o.slots.size() != slots.size()) return false;
    for (std::size_t k = 0; k < slots.size(); ++k)
      if (std::string(o.slots[k].name) != slots[k].name || o.slots[k].on_swap != slots[k].on_swap) return false;
    return true;
  }
};

// The history of one contact as a value, for the scalar callers (tests, the reference stepper): the law's
// slots first, the rest zero.
struct ContactHistory {
  Vec3 slot[kMaxHistoryVectors] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  bool operator==(const ContactHistory& o) const {
    for (int s = 0; s < kMaxHistoryVectors; ++s)
      if (slot[s] != o.slot[s]) return false;
    return true;
  }
};
static_assert(kMaxHistoryVectors == 3, "ContactHistory's initialiser lists kMaxHistoryVectors zeros");

// The histories of a set of contacts (the pairs of a neighbour list, or one wall's slot per particle):
// layout.doubles() consecutive doubles per contact, slot after slot (x, y, z each). For a law of one slot this
// is the layout of a std::vector<Vec3>.
class HistoryStore {
 public:
  HistoryStore() = default;
  explicit HistoryStore(HistoryLayout layout) : layout_(std::move(layout)) {}

  const HistoryLayout& layout() const { return layout_; }
  int doubles_per_contact() const { return layout_.doubles(); }
  // Changes the layout (the law): every history is forgotten.
  void set_layout(HistoryLayout layout) {
    layout_ = std::move(layout);
    values_.clear();
    size_ = 0;
  }

  std::size_t size() const { return size_; }
  // New contacts start with a zero history.
  void resize(std::size_t contacts) {
    size_ = contacts;
    make_room(values_, contacts * static_cast<std::size_t>(layout_.doubles()));
    values_.resize(contacts * static_cast<std::size_t>(layout_.doubles()), 0.0);
  }
  void swap(HistoryStore& other) {
    std::swap(layout_, other.layout_);
    values_.swap(other.values_);
    std::swap(size_, other.size_);
  }

  double* at(std::size_t k) { return values_.data() + k * static_cast<std::size_t>(layout_.doubles()); }
  const double* at(std::size_t k) const { return values_.data() + k * static_cast<std::size_t>(layout_.doubles()); }
  double* data() { return values_.data(); }
  const double* data() const { return values_.data(); }
  const std::vector<double>& values() const { return values_; }

  // Contact k opens: every slot back to zero.
  void reset(std::size_t k) { std::fill_n(at(k), layout_.doubles(), 0.0); }
  // Contact k's history := other's contact m (the same layout).
  void copy_from(std::size_t k, const HistoryStore& other, std::size_t m) {
    std::copy_n(other.at(m), layout_.doubles(), at(k));
  }
  // Contact k is stored from the other side (i and j swapped): each slot as its layout says.
  void swap_sides(std::size_t k) {
    double* h = at(k);
    for (const HistorySlot& slot : layout_.slots) {
      if (slot.on_swap == OnSwap::Negate)
        for (int c = 0; c < 3; ++c) h[c] = -h[c];
      h += 3;
    }
  }

  // Slot s of contact k as a Vec3: a view into the store (reads and writes it).
  Eigen::Map<Vec3> vec(std::size_t k, int s) { return Eigen::Map<Vec3>(at(k) + 3 * s); }
  Eigen::Map<const Vec3> vec(std::size_t k, int s) const { return Eigen::Map<const Vec3>(at(k) + 3 * s); }

  ContactHistory get(std::size_t k) const {
    ContactHistory h;
    const double* v = at(k);
    for (int s = 0; s < layout_.vectors(); ++s) h.slot[s] = Vec3(v[3 * s], v[3 * s + 1], v[3 * s + 2]);
    return h;
  }
  void set(std::size_t k, const ContactHistory& h) {
    double* v = at(k);
    for (int s = 0; s < layout_.vectors(); ++s)
      for (int c = 0; c < 3; ++c) v[3 * s + c] = h.slot[s][c];
  }

  // The whole store from saved values (a checkpoint): `values` must hold doubles_per_contact() per contact.
  void assign_values(std::vector<double> values, std::size_t contacts) {
    if (values.size() != contacts * static_cast<std::size_t>(layout_.doubles()))
      throw std::invalid_argument("HistoryStore: " + std::to_string(values.size()) + " values for " +
                                  std::to_string(contacts) + " contacts of " + std::to_string(layout_.doubles()) +
                                  " doubles each (slots: " + layout_.names() + ")");
    values_ = std::move(values);
    size_ = contacts;
  }

 private:
  HistoryLayout layout_;
  std::vector<double> values_;
  std::size_t size_ = 0;  // the count, also for a law without history (0 doubles per contact)
};

}  // namespace dem
