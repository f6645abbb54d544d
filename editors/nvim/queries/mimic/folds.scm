; Fold groups, keyframe lists and block comments.
[
  (sequence)
  (parallel)
  (keyframes)
  (parameters)
  (block_comment)
] @fold
