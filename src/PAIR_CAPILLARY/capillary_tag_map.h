/* -*- c++ -*- ----------------------------------------------------------
   CAPILLARY: wet granular contacts for LAMMPS.

   Atom ID -> local/ghost index, with every periodic image of an ID chained
   (lowest index first, so an owned atom comes before its ghost images).
   An open-addressing hash table (linear probing, power-of-two size, at most
   half full): built in O(n) when the atom indices change (re-neighbouring),
   read in O(1).  Each slot holds its ID beside the head of its chain, so
   that a lookup is one cache line, and a caller that knows its next IDs
   can ask for their slots ahead (prefetch).  Pure C++, unit-tested without
   LAMMPS.
------------------------------------------------------------------------- */

#ifndef CAPILLARY_TAG_MAP_H
#define CAPILLARY_TAG_MAP_H

#include <cstdint>
#include <vector>

namespace Capillary {

template <class Tag> class TagIndexMap {
 public:
  // forget every entry; indices 0 .. nindex-1 may be inserted, at most nkeys distinct IDs
  void reset(int nindex, int nkeys)
  {
    size_t n = 16;
    while (n < 2 * (size_t) (nkeys > 0 ? nkeys : 1)) n <<= 1;
    if (slots.size() != n) {
      slots.assign(n, Slot{0, -1});
    } else {
      // only the slots used last time need clearing
      for (size_t s : used) slots[s].head = -1;
    }
    used.clear();
    mask = n - 1;
    next.assign(nindex, -1);
  }
  // add index idx for ID t (IDs > 0); call with decreasing idx so the chain is ascending
  void insert(Tag t, int idx)
  {
    size_t s = slot(t);
    while (slots[s].head >= 0 && slots[s].key != t) s = (s + 1) & mask;
    if (slots[s].head < 0) {
      slots[s].key = t;
      used.push_back(s);
    }
    next[idx] = slots[s].head;
    slots[s].head = idx;
  }
  // first (lowest) index of ID t, -1 if absent
  int first(Tag t) const
  {
    if (slots.empty()) return -1;
    size_t s = slot(t);
    while (slots[s].head >= 0) {
      if (slots[s].key == t) return slots[s].head;
      s = (s + 1) & mask;
    }
    return -1;
  }
  // ask for the slot of ID t ahead of its lookup (a hint: no effect on any result)
  void prefetch(Tag t) const
  {
    if (!slots.empty()) __builtin_prefetch(&slots[slot(t)]);
  }
  // ask for the chain entry of index idx ahead of next_of(idx)
  void prefetch_next(int idx) const { __builtin_prefetch(next.data() + idx); }
  // the next image of the same ID after index idx, -1 at the end
  int next_of(int idx) const { return next[idx]; }
  size_t size() const { return used.size(); }
  double bytes() const
  {
    return (double) slots.size() * sizeof(Slot) +
        (double) next.size() * sizeof(int) + (double) used.capacity() * sizeof(size_t);
  }

 private:
  struct Slot {
    Tag key;
    int head;    // lowest index of the ID, -1: the slot is free
  };
  std::vector<Slot> slots;
  std::vector<int> next;
  std::vector<size_t> used;
  size_t mask = 0;
  size_t slot(Tag t) const
  {
    // Fibonacci hashing: consecutive IDs spread over the table
    return (size_t) (((uint64_t) t * 0x9E3779B97F4A7C15ULL) >> 20) & mask;
  }
};

}    // namespace Capillary

#endif
