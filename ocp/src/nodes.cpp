#include "marmot/ocp/nodes.hpp"

#include <algorithm>
#include <stdexcept>

namespace marmot::ocp {

NodeSet NodeSet::range(int first, int last) {
  if (first > last)
    throw std::invalid_argument("NodeSet::range: first node " + std::to_string(first) + " is after last node " +
                                std::to_string(last));
  NodeSet s(Kind::Range);
  s.first_ = first;
  s.last_ = last;
  return s;
}

NodeSet NodeSet::list(std::vector<int> nodes) {
  NodeSet s(Kind::List);
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  s.list_ = std::move(nodes);
  return s;
}

std::vector<int> NodeSet::resolve(int N) const {
  std::vector<int> out;
  auto span = [&](int a, int b) {
    for (int k = a; k <= b; ++k) out.push_back(k);
  };
  switch (kind_) {
    case Kind::All: span(0, N); break;
    case Kind::Initial: out = {0}; break;
    case Kind::Final: out = {N}; break;
    case Kind::Inputs: span(0, N - 1); break;
    case Kind::Interior: span(1, N - 1); break;
    case Kind::Range: span(first_, last_); break;
    case Kind::List: out = list_; break;
  }
  for (int k : out)
    if (k < 0 || k > N)
      throw std::out_of_range("node set " + describe() + " holds node " + std::to_string(k) +
                              ", outside 0.." + std::to_string(N));
  return out;
}

std::string NodeSet::describe() const {
  switch (kind_) {
    case Kind::All: return "all";
    case Kind::Initial: return "initial";
    case Kind::Final: return "final";
    case Kind::Inputs: return "inputs";
    case Kind::Interior: return "interior";
    case Kind::Range: return "range(" + std::to_string(first_) + ", " + std::to_string(last_) + ")";
    case Kind::List: {
      std::string s = "list(";
      for (std::size_t i = 0; i < list_.size(); ++i) s += (i ? ", " : "") + std::to_string(list_[i]);
      return s + ")";
    }
  }
  return "?";
}

}  // namespace marmot::ocp
