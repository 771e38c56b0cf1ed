#pragma once
// Rauch-Tung-Striebel smoothing of the error-state INS filter's forward pass (Rauch, Tung and
// Striebel 1965, AIAA J. 3(8); error-state form as in Groves 2013 sec. 3.4.2). Each forward epoch k
// was corrected to its own nominal x+_k, so its filtered error mean is zero; the prediction of
// epoch k+1 from x+_k is the nominal x-_{k+1}, which the updates of k+1 moved by the correction
// delta_{k+1}. The smoothed error of k+1 relative to x-_{k+1} is therefore delta_{k+1} + e_{k+1}, and
//   P-_{k+1} = Phi P+_k Phi^T + Q_k,   A_k = P+_k Phi^T (P-_{k+1})^-1,
//   e_k = A_k (delta_{k+1} + e_{k+1}),  P_k^s = P+_k + A_k (P_{k+1}^s - P-_{k+1}) A_k^T,
// and the smoothed estimate is x+_k corrected by e_k. States the options keep fixed are left out
// of the recursion (their rows of P- are zero).

#include "trajectory/ins/ins_filter.hpp"

namespace georeg::trajectory {

/// Smooths `solution` in place (nominal states and covariances of every epoch). `options` must be
/// the ones the forward pass ran with (the process noise is recomputed from them).
void smooth_ins(InsSolution& solution, const InsOptions& options);

}  // namespace georeg::trajectory
