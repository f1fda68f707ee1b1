// Folds affine maps of a network's input and output into its first and last
// layers, so a network trained on normalized data can be stored and run in
// raw units with no extra step: the result computes
//   out_scale .* net(in_scale .* x + in_shift) + out_shift.
// Used by learners that normalize internally but export plain networks
// (VINS's value and model).
#ifndef LFD_SDK_NN_AFFINE_FOLD_H_
#define LFD_SDK_NN_AFFINE_FOLD_H_

#include "nn/mlp.h"

namespace lfd::nn {

// in_scale/in_shift: input_dim entries, out_scale/out_shift: output_dim
// entries (empty = identity on that side). Throws LFD_E_DIMENSION on a size
// mismatch and LFD_E_INVALID_ARGUMENT when an output map is asked of a
// network whose last layer is not linear (an activation or layer norm).
Mlp fold_affine(const Mlp& net, const Vector& in_scale, const Vector& in_shift,
                const Vector& out_scale, const Vector& out_shift);

}  // namespace lfd::nn

#endif  // LFD_SDK_NN_AFFINE_FOLD_H_
