// The contact table: for every neighbour pair, in the neighbour list's (i, j) order, whether
// it is bonded and, if so, its contact state. The states are a structure of arrays so that
// the SIMD batch of the contact pass reads and writes those of a chunk of consecutive pairs
// in place (physics::ContactStateArrays) instead of copying them in and out.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "dustagg/physics/contact_law.hpp"
#include "dustagg/physics/contact_step_batch.hpp"

namespace dustagg {

class ContactTable {
 public:
  // `pairs` entries, none bonded.
  void assign(std::size_t pairs) {
    resize(pairs);
    clear(0, pairs);
  }
  std::size_t size() const { return bonded_.size(); }
  // `pairs` entries that keep what they held (new ones none bonded): clear() each range before
  // it is used, on the thread that will step it.
  void resize(std::size_t pairs) {
    bonded_.resize(pairs, 0);
    for (std::vector<double>* a : components()) a->resize(pairs, 0.0);
  }
  // Entries [first, last) none bonded, their states zero.
  void clear(std::size_t first, std::size_t last) {
    std::fill(bonded_.begin() + static_cast<std::ptrdiff_t>(first), bonded_.begin() + static_cast<std::ptrdiff_t>(last), 0);
    for (std::vector<double>* a : components())
      std::fill(a->begin() + static_cast<std::ptrdiff_t>(first), a->begin() + static_cast<std::ptrdiff_t>(last), 0.0);
  }

  bool bonded(std::size_t k) const { return bonded_[k] != 0; }
  void set_bonded(std::size_t k, bool b) { bonded_[k] = b ? 1 : 0; }
  std::size_t bonded_count() const {
    return static_cast<std::size_t>(std::count(bonded_.begin(), bonded_.end(), std::uint8_t{1}));
  }

  physics::ContactState state(std::size_t k) const { return arrays().get(static_cast<std::ptrdiff_t>(k)); }
  void set_state(std::size_t k, const physics::ContactState& s) { arrays().put(static_cast<std::ptrdiff_t>(k), s); }

  // The states of pairs k, k + 1, ...: entry l of the result is pair k + l.
  physics::ContactStateArrays states_from(std::size_t k) { return arrays().offset(static_cast<std::ptrdiff_t>(k)); }

 private:
  // The arrays are only read through a const table; ContactStateArrays holds plain pointers.
  physics::ContactStateArrays arrays() const {
    auto* self = const_cast<ContactTable*>(this);
    return {self->n1x_.data(), self->n1y_.data(), self->n1z_.data(), self->n2x_.data(),
            self->n2y_.data(), self->n2z_.data(), self->twist_.data(), self->x_jkr_.data()};
  }
  std::vector<std::vector<double>*> components() { return {&n1x_, &n1y_, &n1z_, &n2x_, &n2y_, &n2z_, &twist_, &x_jkr_}; }

  std::vector<std::uint8_t> bonded_;
  std::vector<double> n1x_, n1y_, n1z_, n2x_, n2y_, n2z_, twist_, x_jkr_;
};

}  // namespace dustagg
