#pragma once
// Sets of nodes a term, bound or guess applies to. A problem with N intervals has nodes 0..N;
// states live on every node, inputs on 0..N-1.

#include <string>
#include <vector>

namespace marmot::ocp {

class NodeSet {
 public:
  static NodeSet all() { return NodeSet(Kind::All); }                 ///< 0..N
  static NodeSet initial() { return NodeSet(Kind::Initial); }         ///< {0}
  static NodeSet final() { return NodeSet(Kind::Final); }             ///< {N}
  static NodeSet inputs() { return NodeSet(Kind::Inputs); }           ///< 0..N-1 (nodes with inputs)
  static NodeSet interior() { return NodeSet(Kind::Interior); }       ///< 1..N-1
  static NodeSet range(int first, int last);                          ///< first..last, inclusive
  static NodeSet list(std::vector<int> nodes);

  /// The concrete, sorted node indices for a problem with N intervals; throws std::out_of_range if a
  /// node is outside 0..N (the message gives the set and N).
  std::vector<int> resolve(int N) const;
  std::string describe() const;

 private:
  enum class Kind { All, Initial, Final, Inputs, Interior, Range, List };
  explicit NodeSet(Kind k) : kind_(k) {}
  Kind kind_;
  int first_ = 0, last_ = 0;
  std::vector<int> list_;
};

}  // namespace marmot::ocp
