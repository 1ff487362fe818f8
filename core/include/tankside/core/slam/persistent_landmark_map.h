#pragma once
// A persistent (immutable, structurally shared) array of values indexed by slot, as a complete
// binary tree of std::shared_ptr<const Node> (Montemerlo's log-N FastSLAM map).
//
// Copying a map copies one root pointer. set() and erase() copy only the nodes on the path from
// the root to the slot (depth + 1 nodes, depth = ceil(log2 capacity)) and share every other
// subtree with the copies it was made from, so a thousand particles that descend from one
// ancestor hold one map plus the few paths each of them changed. Nodes are never modified
// after construction, which also makes concurrent reads and copies from several threads safe
// (shared_ptr's reference counts are atomic).
//
// Absent sorted_slots cost nothing: an empty subtree is a null pointer.

#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

namespace tankside::core {

template <typename T>
class PersistentLandmarkMap {
 public:
  PersistentLandmarkMap() = default;

  int size() const { return size_; }  // sorted_slots holding a value
  bool empty() const { return size_ == 0; }
  int depth() const { return depth_; }
  long long capacity() const { return 1LL << depth_; }

  // The value in `slot`, or nullptr when the slot is empty. O(depth).
  const T* find(int slot) const {
    if (slot < 0 || slot >= capacity()) return nullptr;
    const Node* node = root_.get();
    for (int level = depth_ - 1; level >= 0 && node != nullptr; --level) {
      node = node->child[(slot >> level) & 1].get();
    }
    return node == nullptr ? nullptr : &static_cast<const Leaf*>(node)->value;
  }
  bool contains(int slot) const { return find(slot) != nullptr; }

  // find() for each of `sorted_slots` (ascending, no repeats), in one descent that shares the path
  // down to where the sorted_slots part: f(i, value) for every sorted_slots[i] present.
  template <typename F>
  void findSorted(const int* sorted_slots, std::size_t count, F&& f) const {
    std::size_t begin = 0;
    while (begin < count && sorted_slots[begin] < 0) ++begin;
    std::size_t end = begin;
    while (end < count && sorted_slots[end] < capacity()) ++end;
    if (begin < end) findRange(root_.get(), depth_, 0, sorted_slots, begin, end, f);
  }

  // Stores `value` in `slot` (inserting or replacing); grows the tree when the slot is beyond
  // its capacity. Returns the number of nodes it allocated (the copied path).
  int set(int slot, T value) {
    requireSlot(slot);
    while (slot >= capacity()) {
      if (root_ != nullptr) {
        auto grown = std::make_shared<Node>();
        grown->child[0] = std::move(root_);
        root_ = std::move(grown);
      }
      ++depth_;
    }
    int allocated = 0;
    bool inserted = false;
    root_ = withValue(root_.get(), depth_, slot, std::move(value), allocated, inserted);
    if (inserted) ++size_;
    return allocated;
  }

  // Empties `slot`; returns false when it was already empty.
  bool erase(int slot) {
    if (!contains(slot)) return false;
    root_ = without(root_.get(), depth_, slot);
    --size_;
    return true;
  }

  // Calls f(slot, value) for every value, in slot order.
  template <typename F>
  void forEach(F&& f) const {
    visit(root_.get(), depth_, 0, f);
  }

  // True when both maps hold the very same tree (not merely equal values).
  bool sharesRootWith(const PersistentLandmarkMap& other) const { return root_ == other.root_; }

 private:
  struct Node {
    std::shared_ptr<const Node> child[2];
  };
  struct Leaf : Node {
    explicit Leaf(T v) : value(std::move(v)) {}
    T value;
  };

  static void requireSlot(int slot) {
    if (slot < 0 || slot > (1 << 30)) {
      throw std::invalid_argument("persistent map slot " + std::to_string(slot) + " is out of range");
    }
  }

  // A copy of `node`'s subtree (height `level`) with `value` at `slot`.
  static std::shared_ptr<const Node> withValue(const Node* node, int level, int slot, T&& value,
                                               int& allocated, bool& inserted) {
    ++allocated;
    if (level == 0) {
      inserted = node == nullptr;
      return std::make_shared<const Leaf>(std::move(value));
    }
    auto copy = std::make_shared<Node>();
    if (node != nullptr) {
      copy->child[0] = node->child[0];
      copy->child[1] = node->child[1];
    }
    const int side = (slot >> (level - 1)) & 1;
    copy->child[side] = withValue(copy->child[side].get(), level - 1, slot, std::move(value), allocated, inserted);
    return copy;
  }

  // A copy of `node`'s subtree without `slot`; null when nothing is left in it.
  static std::shared_ptr<const Node> without(const Node* node, int level, int slot) {
    if (level == 0) return nullptr;
    const int side = (slot >> (level - 1)) & 1;
    std::shared_ptr<const Node> rest = without(node->child[side].get(), level - 1, slot);
    const std::shared_ptr<const Node>& other = node->child[1 - side];
    if (rest == nullptr && other == nullptr) return nullptr;
    auto copy = std::make_shared<Node>();
    copy->child[side] = std::move(rest);
    copy->child[1 - side] = other;
    return copy;
  }

  template <typename F>
  static void findRange(const Node* node, int level, int first_slot, const int* sorted_slots, std::size_t begin,
                        std::size_t end, F& f) {
    if (node == nullptr) return;
    if (level == 0) {
      f(begin, static_cast<const Leaf*>(node)->value);
      return;
    }
    const int middle = first_slot + (1 << (level - 1));
    std::size_t split = begin;
    while (split < end && sorted_slots[split] < middle) ++split;
    if (begin < split) findRange(node->child[0].get(), level - 1, first_slot, sorted_slots, begin, split, f);
    if (split < end) findRange(node->child[1].get(), level - 1, middle, sorted_slots, split, end, f);
  }

  template <typename F>
  static void visit(const Node* node, int level, int first_slot, F& f) {
    if (node == nullptr) return;
    if (level == 0) {
      f(first_slot, static_cast<const Leaf*>(node)->value);
      return;
    }
    visit(node->child[0].get(), level - 1, first_slot, f);
    visit(node->child[1].get(), level - 1, first_slot + (1 << (level - 1)), f);
  }

  std::shared_ptr<const Node> root_;
  int depth_ = 0;  // capacity 2^depth_; a map of depth 0 holds at most slot 0 (the root a leaf)
  int size_ = 0;
};

}  // namespace tankside::core
