// Ceres cost functions for the depth-difference terms (optimization_terms.h: eqs. 5 and 6), whose number of
// 1-parameter blocks depends on the joints' paths in the tree. Paths of up to kMaxFixedBlocks blocks get a
// fixed-size AutoDiffCostFunction or NumericDiffCostFunction (derivatives on the stack); longer ones the Dynamic*
// cost functions, which allocate on every evaluation. Profiled on 1000 keyframes of `human`, the dynamic autodiff
// of these terms was 9% of the solve. Private to src/solve.
#pragma once

#include <ceres/ceres.h>

#include <tuple>
#include <utility>
#include <vector>

namespace keysketch::optimization {

inline constexpr int kMaxFixedBlocks = 12;  // human's longest path (eq. 5, wrist to wrist) has 10

// A depth-difference functor (operator()(T const* const* x, T* r)) called as Ceres calls a fixed-size one:
// operator()(x0, x1, …, x_{n−1}, r).
template <class Term>
struct FixedArity {
  Term term;
  template <typename... Args>
  bool operator()(Args... args) const {
    constexpr size_t n = sizeof...(Args) - 1;
    using T = std::remove_pointer_t<std::tuple_element_t<n, std::tuple<Args...>>>;
    const T* all[] = {args...};  // the n blocks, then the residual
    return term(all, const_cast<T*>(all[n]));
  }
};

// n blocks of size 1, for I = 0 … n−1.
template <class Term, int... I>
ceres::CostFunction* FixedDepthCost(bool numeric, const Term& term, std::integer_sequence<int, I...>) {
  using Functor = FixedArity<Term>;
  if (numeric) {
    return new ceres::NumericDiffCostFunction<Functor, ceres::CENTRAL, 1, (I * 0 + 1)...>(new Functor{term});
  }
  return new ceres::AutoDiffCostFunction<Functor, 1, (I * 0 + 1)...>(new Functor{term});
}

// One instantiation per path length 1 … kMaxFixedBlocks; picks the one for `blocks`.
template <class Term, int... N>
ceres::CostFunction* FixedDepthCost(bool numeric, const Term& term, int blocks, std::integer_sequence<int, N...>) {
  ceres::CostFunction* cost = nullptr;
  ((N + 1 == blocks ? (cost = FixedDepthCost(numeric, term, std::make_integer_sequence<int, N + 1>{}), 0) : 0), ...);
  return cost;
}

// A cost function for Term(signs, k) over signs.size() 1-parameter blocks.
template <class Term>
ceres::CostFunction* MakeDepthCost(bool numeric, const std::vector<double>& signs, double k) {
  const int blocks = static_cast<int>(signs.size());
  if (blocks >= 1 && blocks <= kMaxFixedBlocks) {
    return FixedDepthCost(numeric, Term(signs, k), blocks, std::make_integer_sequence<int, kMaxFixedBlocks>{});
  }
  ceres::DynamicCostFunction* cost;
  if (numeric) {
    cost = new ceres::DynamicNumericDiffCostFunction<Term, ceres::CENTRAL>(new Term(signs, k));
  } else {
    cost = new ceres::DynamicAutoDiffCostFunction<Term, 8>(new Term(signs, k));
  }
  for (int i = 0; i < blocks; ++i) cost->AddParameterBlock(1);
  cost->SetNumResiduals(1);
  return cost;
}

}  // namespace keysketch::optimization
